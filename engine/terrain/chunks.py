"""Terrain chunks: the pieces a terrain is drawn in, built once and drawn from the render queue.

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
