"""Terrain chunks: the pieces a terrain is drawn in, as plain data for the render queue.

A terrain splits into tiles of ``chunk_cells`` x ``chunk_cells`` cells (smaller along the far
edges when the cells do not divide evenly). Each chunk keeps only its vertices' height and
normal (x, z); the vertex's grid position comes from one buffer shared by all chunks of its
size, and so does the index buffer. Chunks are culled against the camera frustum by their
bounding boxes before anything reaches the GPU.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from engine.components.terrain import Terrain
from engine.terrain.grid import chunk_ranges, chunk_surface, compute_normals

_chunk_ids = itertools.count(1)


@dataclass(eq=False, slots=True)
class TerrainChunk:
    """One tile of a terrain: ``cells`` (x, z) cells from grid vertex ``first`` (column, row)."""

    terrain: Terrain
    first: tuple[int, int]
    cells: tuple[int, int]
    surface: np.ndarray  # (vertices, 3) float32: height, normal x, normal z
    lo: np.ndarray  # bounding box corners in world space
    hi: np.ndarray
    id: int = field(default_factory=lambda: next(_chunk_ids))

    @property
    def triangle_count(self) -> int:
        return 2 * self.cells[0] * self.cells[1]


@dataclass(slots=True)
class TerrainDraws:
    """The frame's terrain: visible chunks front to back, and the ids of every live chunk.

    ``lights[k]`` indexes the point lights (in ``RenderQueue.lights``) that reach chunk k.
    """

    chunks: list[TerrainChunk] = field(default_factory=list)
    lights: list[np.ndarray] = field(default_factory=list)
    live: set[int] = field(default_factory=set)
    culled: int = 0

    @property
    def triangles(self) -> int:
        return sum(c.triangle_count for c in self.chunks)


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
            chunks.append(TerrainChunk(terrain, (j0, i0), (cx, cz), surface, lo, hi))
    return chunks
