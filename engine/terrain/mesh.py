"""Chunk geometry: which vertices a chunk has, and the triangles that join them at each LOD.

A chunk of cx by cz cells has (cx + 1) * (cz + 1) grid vertices, row by row, then one skirt
vertex under each vertex of its rim (top row, bottom row, left column, right column). Skirts
hang down from the rim, so where a neighbour is drawn at another level of detail the small
gap between their edges is filled. Grid positions and indices depend only on the chunk's size
and level, so one copy of each serves every chunk of that size; a chunk's own data is just the
height and normal of each of its vertices.

Level of detail L keeps every 2**L-th row and column (and always the last), so a distant chunk
draws about 4**-L of the triangles from the same vertex buffer.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

MAX_LOD = 6


def chunk_ranges(n: int, chunk_cells: int) -> list[tuple[int, int]]:
    """(first vertex, cell count) of each chunk along a side of n vertices (n - 1 cells)."""
    cells = n - 1
    return [(start, min(chunk_cells, cells - start)) for start in range(0, cells, chunk_cells)]


def rim(cx: int, cz: int) -> tuple[np.ndarray, np.ndarray]:
    """(column, row) of the rim vertices under which skirts hang: top, bottom, left, right."""
    cols = np.arange(cx + 1)
    rows = np.arange(cz + 1)
    j = np.concatenate([cols, cols, np.zeros_like(rows), np.full_like(rows, cx)])
    i = np.concatenate([np.zeros_like(cols), np.full_like(cols, cz), rows, rows])
    return j, i


def samples(cells: int, lod: int) -> np.ndarray:
    """The vertex indices along a side kept at ``lod``: every 2**lod-th, and the last."""
    step = 1 << lod
    kept = np.arange(0, cells + 1, step)
    return kept if kept[-1] == cells else np.append(kept, cells)


@lru_cache(maxsize=64)
def chunk_grid(cx: int, cz: int) -> np.ndarray:
    """(column, row, skirt) of every chunk vertex as float32: grid first, then skirts (skirt=1)."""
    i, j = np.meshgrid(np.arange(cz + 1), np.arange(cx + 1), indexing="ij")
    rj, ri = rim(cx, cz)
    out = np.zeros(((cx + 1) * (cz + 1) + len(rj), 3), dtype=np.float32)
    out[: i.size, 0], out[: i.size, 1] = j.reshape(-1), i.reshape(-1)
    out[i.size :, 0], out[i.size :, 1], out[i.size :, 2] = rj, ri, 1.0
    out.flags.writeable = False
    return out


def _quads(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Two triangles per quad with corners a (top left), b (top right), c (bottom left), d."""
    return np.stack([a, c, b, b, c, d], axis=-1).reshape(-1)


@lru_cache(maxsize=256)
def surface_bands(
    cx: int, cz: int, lod: int = 0, by_column: bool = False
) -> tuple[tuple[int, ...], int]:
    """The grid rows (or columns) bounding each row (column) of quads at ``lod``, and the
    indices one such band takes: in :func:`chunk_indices` the surface comes band by band, so
    a chunk can be drawn in bands."""
    across, along = (cx, cz) if by_column else (cz, cx)
    return tuple(samples(across, lod).tolist()), (len(samples(along, lod)) - 1) * 6


@lru_cache(maxsize=64)
def chunk_indices(cx: int, cz: int, lod: int = 0, by_column: bool = False) -> np.ndarray:
    """Triangle indices of a chunk of cx by cz cells at ``lod`` (uint32, shared per size).

    Surface triangles are counter-clockwise seen from above, each cell split along the
    diagonal from its bottom-left to its top-right vertex (as the height queries assume);
    they come row by row, or column by column. Skirt quads follow, with both windings, since
    they may be seen from either side.
    """
    if not 0 <= lod <= MAX_LOD:
        raise ValueError(f"lod must be 0..{MAX_LOD}, got {lod}")
    w = cx + 1
    cols, rows = samples(cx, lod), samples(cz, lod)
    r0, c0 = np.meshgrid(rows[:-1], cols[:-1], indexing="ij")
    r1, c1 = np.meshgrid(rows[1:], cols[1:], indexing="ij")
    corners = [r0 * w + c0, r0 * w + c1, r1 * w + c0, r1 * w + c1]
    surface = _quads(*(c.T if by_column else c for c in corners))
    base = (cx + 1) * (cz + 1)
    offsets = np.cumsum([0, cx + 1, cx + 1, cz + 1])  # top, bottom, left, right in the rim
    skirts = []
    for start, ends, along_row, fixed in (
        (offsets[0], cols, True, 0),
        (offsets[1], cols, True, cz),
        (offsets[2], rows, False, 0),
        (offsets[3], rows, False, cx),
    ):
        a, b = ends[:-1], ends[1:]
        top_a = fixed * w + a if along_row else a * w + fixed
        top_b = fixed * w + b if along_row else b * w + fixed
        low_a, low_b = base + start + a, base + start + b
        quad = np.stack([top_a, low_a, top_b, top_b, low_a, low_b], axis=-1)
        skirts.append(quad.reshape(-1))
        skirts.append(quad[:, ::-1].reshape(-1))
    out = np.concatenate([surface, *skirts]).astype(np.uint32)
    out.flags.writeable = False
    return out


def chunk_surface(
    heights: np.ndarray, normals: np.ndarray, first: tuple[int, int], cells: tuple[int, int]
) -> np.ndarray:
    """Per-vertex (height, normal x, normal z) float32 rows of one chunk, skirts included.

    Normals point up, so their y is recovered in the shader: 12 bytes a vertex.
    """
    j0, i0 = first
    cx, cz = cells
    block_h = heights[i0 : i0 + cz + 1, j0 : j0 + cx + 1]
    block_n = normals[i0 : i0 + cz + 1, j0 : j0 + cx + 1]
    rj, ri = rim(cx, cz)
    out = np.empty(((cx + 1) * (cz + 1) + len(rj), 3), dtype=np.float32)
    grid = (cx + 1) * (cz + 1)
    out[:grid, 0] = block_h.reshape(-1)
    out[:grid, 1] = block_n[..., 0].reshape(-1)
    out[:grid, 2] = block_n[..., 2].reshape(-1)
    out[grid:, 0] = block_h[ri, rj]
    out[grid:, 1] = block_n[ri, rj, 0]
    out[grid:, 2] = block_n[ri, rj, 2]
    return out


def skirt_depth(block: np.ndarray, max_lod: int) -> float:
    """How far a chunk's skirts must hang: the largest gap between its rim at full detail and
    its rim at any coarser level up to ``max_lod`` (a neighbour may be drawn at either)."""
    cz, cx = block.shape[0] - 1, block.shape[1] - 1
    edges = [block[0, :], block[-1, :], block[:, 0], block[:, -1]]
    worst = 0.0
    for lod in range(1, max_lod + 1):
        for edge, cells in zip(edges, (cx, cx, cz, cz), strict=True):
            kept = samples(cells, lod)
            coarse = np.interp(np.arange(cells + 1), kept, edge[kept])
            worst = max(worst, float(np.abs(edge - coarse).max()))
    return worst
