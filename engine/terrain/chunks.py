"""Terrain chunks: the pieces a terrain is drawn in, as plain data for the render queue.

A terrain splits into tiles of ``chunk_cells`` x ``chunk_cells`` cells (smaller along the far
edges when the cells do not divide evenly). Each chunk keeps only its vertices' height and
normal (x, z); the vertex's grid position comes from one buffer shared by all chunks of its
size, and so do the index buffers, one per level of detail (see :mod:`engine.terrain.mesh`).
Chunks are culled against the camera frustum by their bounding boxes before anything reaches
the GPU, and far ones are drawn coarser.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from engine.components.terrain import Terrain
from engine.terrain.grid import compute_normals
from engine.terrain.mesh import chunk_indices, chunk_ranges, chunk_surface, skirt_depth

_chunk_ids = itertools.count(1)
SKIRT_MARGIN = 0.05  # skirts hang this many vertex spacings below the largest gap


@dataclass(eq=False, slots=True)
class TerrainChunk:
    """One tile of a terrain: ``cells`` (x, z) cells from grid vertex ``first`` (column, row)."""

    terrain: Terrain
    first: tuple[int, int]
    cells: tuple[int, int]
    surface: np.ndarray  # (vertices, 3) float32: height, normal x, normal z
    lo: np.ndarray  # bounding box corners in world space
    hi: np.ndarray
    skirt: float = 0.0  # how far its skirts hang below the rim
    id: int = field(default_factory=lambda: next(_chunk_ids))

    def triangle_count(self, lod: int = 0) -> int:
        """Triangles drawn at ``lod``, skirts included."""
        return len(chunk_indices(self.cells[0], self.cells[1], lod)) // 3


@dataclass(slots=True)
class TerrainDraws:
    """The frame's terrain: visible chunks front to back, and the ids of every live chunk.

    ``lods[k]`` is chunk k's level of detail, ``distances[k]`` how far its box is from the
    camera, and ``lights[k]`` indexes the point lights (in ``RenderQueue.lights``) that
    reach it.
    """

    chunks: list[TerrainChunk] = field(default_factory=list)
    lods: list[int] = field(default_factory=list)
    distances: list[float] = field(default_factory=list)
    lights: list[np.ndarray] = field(default_factory=list)
    live: set[int] = field(default_factory=set)
    culled: int = 0

    def lod(self, index: int) -> int:
        """Chunk ``index``'s level of detail (0 when none was chosen)."""
        return self.lods[index] if index < len(self.lods) else 0

    def distance(self, index: int) -> float:
        """How far chunk ``index`` is from the camera (0 when not measured)."""
        return self.distances[index] if index < len(self.distances) else 0.0

    @property
    def triangles(self) -> int:
        return sum(c.triangle_count(self.lod(k)) for k, c in enumerate(self.chunks))

    def edge_skirts(self) -> list[tuple[float, float, float, float]]:
        """Per chunk, how far its skirt hangs along each edge: first column, last column, first
        row, last row. Nothing where the chunk across is drawn at the same level of detail:
        their rims are then the same vertices, with no gap to hide, and on a CPU rasteriser
        a skirt's pixels cost as much as the ground's. The full skirt where the level differs,
        or the chunk across is not drawn (culled, or another terrain's)."""
        lod_at, lod_before_x, lod_before_z = {}, {}, {}
        for k, chunk in enumerate(self.chunks):
            (x, z), (cx, cz), owner = chunk.first, chunk.cells, id(chunk.terrain)
            lod_at[owner, x, z] = lod_before_x[owner, x + cx, z] = self.lod(k)
            lod_before_z[owner, x, z + cz] = self.lod(k)
        skirts = []
        for k, chunk in enumerate(self.chunks):
            (x, z), (cx, cz), owner = chunk.first, chunk.cells, id(chunk.terrain)
            across = (
                lod_before_x.get((owner, x, z)),
                lod_at.get((owner, x + cx, z)),
                lod_before_z.get((owner, x, z)),
                lod_at.get((owner, x, z + cz)),
            )
            lod = self.lod(k)
            left, right, near, far = (0.0 if a == lod else chunk.skirt for a in across)
            skirts.append((left, right, near, far))
        return skirts

    def select(self, keep: list[int]) -> TerrainDraws:
        """The same frame with only chunks ``keep`` (indices, in order) left to draw."""
        return TerrainDraws(
            chunks=[self.chunks[k] for k in keep],
            lods=[self.lod(k) for k in keep],
            distances=[self.distance(k) for k in keep],
            lights=[self.lights[k] for k in keep] if self.lights else [],
            live=self.live,
            culled=self.culled + len(self.chunks) - len(keep),
        )


def build_chunks(terrain: Terrain) -> list[TerrainChunk]:
    """Split a terrain into chunks, computing normals from the heights if it has none."""
    heights = terrain.heights
    normals = terrain.normals
    if normals is None:
        normals = compute_normals(heights, terrain.spacing)
    n, cells = terrain.resolution, int(terrain.chunk_cells)
    ox, oz = terrain.origin
    spacing = terrain.spacing
    chunks = []
    for i0, cz in chunk_ranges(n, cells):
        for j0, cx in chunk_ranges(n, cells):
            block = heights[i0 : i0 + cz + 1, j0 : j0 + cx + 1]
            lo = np.array([ox + j0 * spacing, float(block.min()), oz + i0 * spacing])
            hi = np.array([ox + (j0 + cx) * spacing, float(block.max()), oz + (i0 + cz) * spacing])
            surface = chunk_surface(heights, normals, (j0, i0), (cx, cz))
            skirt = 2.0 * skirt_depth(block, terrain.max_lod) + SKIRT_MARGIN * spacing
            lo[1] -= skirt
            chunks.append(TerrainChunk(terrain, (j0, i0), (cx, cz), surface, lo, hi, skirt))
    return chunks
