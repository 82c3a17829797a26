"""The terrain grid: vertex positions and normals from the heights.

A terrain of n x n heights covers a square of ``size`` world units from ``origin`` (the world
x, z of ``heights[0, 0]``); row i runs along +z, column j along +x. Every cell is split along the
diagonal from (j, i+1) to (j+1, i), the way :mod:`engine.terrain.queries` interpolates, so
what you stand on is what is drawn.

Vertex coordinates are ``origin + size * (index / (n - 1))``: the last vertex lands exactly on
``origin + size``, which is the next terrain's origin, so side-by-side terrains share their edge
vertices bit for bit.
"""

from __future__ import annotations

import numpy as np


def axis(origin: float, size: float, n: int) -> np.ndarray:
    """The n world coordinates of the vertices along one side."""
    return origin + size * (np.arange(n, dtype=np.float64) / (n - 1))


def padded_axis(origin: float, size: float, n: int) -> np.ndarray:
    """:func:`axis` with one more vertex before and after, for normals across the edges."""
    return origin + size * (np.arange(-1, n + 1, dtype=np.float64) / (n - 1))


def extend_edges(heights: np.ndarray) -> np.ndarray:
    """Heights with a one-vertex apron extrapolated linearly (one-sided slopes at the edges)."""
    h = np.asarray(heights, dtype=np.float64)
    out = np.empty((h.shape[0] + 2, h.shape[1] + 2))
    out[1:-1, 1:-1] = h
    out[1:-1, 0] = 2 * h[:, 0] - h[:, 1]
    out[1:-1, -1] = 2 * h[:, -1] - h[:, -2]
    out[0, :] = 2 * out[1, :] - out[2, :]
    out[-1, :] = 2 * out[-2, :] - out[-3, :]
    return out


def normals_from_apron(apron: np.ndarray, spacing: float) -> np.ndarray:
    """Unit normals (n, n, 3) by central differences over an (n+2, n+2) padded height grid.

    The surface y = h(x, z) has normal (-dh/dx, 1, -dh/dz), each slope from the two neighbours.
    """
    a = np.asarray(apron, dtype=np.float64)
    dx = (a[1:-1, 2:] - a[1:-1, :-2]) / (2.0 * spacing)
    dz = (a[2:, 1:-1] - a[:-2, 1:-1]) / (2.0 * spacing)
    inv = 1.0 / np.sqrt(dx * dx + dz * dz + 1.0)
    out = np.empty((*dx.shape, 3), dtype=np.float32)
    out[..., 0] = -dx * inv
    out[..., 1] = inv
    out[..., 2] = -dz * inv
    return out


def compute_normals(heights: np.ndarray, spacing: float) -> np.ndarray:
    """Normals of a lone height grid; edges use one-sided slopes."""
    return normals_from_apron(extend_edges(heights), spacing)
