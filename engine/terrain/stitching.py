"""Stitching terrains laid side by side, so they meet without a crack or a shading seam.

Terrains built from one height function already agree (see :mod:`engine.terrain.build`);
heightmaps drawn separately usually do not. :func:`stitch` lays equal terrains (same size and
resolution, origins on a common grid of that size) into one mosaic, averages the heights of
the vertices they share, and gives each terrain normals computed across its edges from its
neighbours' heights.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from engine.components.terrain import Terrain
from engine.terrain.grid import extend_edges, normals_from_apron


def _tile_index(terrain: Terrain, first: Terrain) -> tuple[int, int]:
    key = []
    for axis in (0, 1):
        steps = (terrain.origin[axis] - first.origin[axis]) / first.size
        whole = round(steps)
        if abs(steps - whole) > 1e-6:
            raise ValueError(
                f"terrain at {terrain.origin} is not on the {first.size}-unit grid of "
                f"the terrain at {first.origin}"
            )
        key.append(int(whole))
    return key[0], key[1]


def stitch(terrains: Sequence[Terrain]) -> None:
    """Make the shared edges of neighbouring terrains identical, and their normals seamless.

    Each terrain gets new ``heights`` and ``normals`` arrays, so renderers rebuild it.
    """
    if not terrains:
        return
    first = terrains[0]
    n = first.resolution
    for t in terrains:
        if t.resolution != n or not np.isclose(t.size, first.size, rtol=1e-9, atol=0.0):
            raise ValueError("stitched terrains need the same resolution and size")
    tiles = {}
    for t in terrains:
        key = _tile_index(t, first)
        if key in tiles:
            raise ValueError(f"two terrains overlap at {t.origin}")
        tiles[key] = t
    min_i = min(k[0] for k in tiles)
    min_k = min(k[1] for k in tiles)
    span_i = max(k[0] for k in tiles) - min_i + 1
    span_k = max(k[1] for k in tiles) - min_k + 1
    cells = n - 1
    shape = (span_k * cells + 3, span_i * cells + 3)  # one apron vertex on every side
    total, count = np.zeros(shape), np.zeros(shape)
    slices = {}
    for (ti, tk), t in tiles.items():
        r0, c0 = (tk - min_k) * cells + 1, (ti - min_i) * cells + 1
        slices[id(t)] = (r0, c0)
        total[r0 : r0 + n, c0 : c0 + n] += t.heights
        count[r0 : r0 + n, c0 : c0 + n] += 1
    with np.errstate(invalid="ignore"):
        mosaic = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    for t in terrains:
        r0, c0 = slices[id(t)]
        heights = mosaic[r0 : r0 + n, c0 : c0 + n]
        apron = mosaic[r0 - 1 : r0 + n + 1, c0 - 1 : c0 + n + 1]
        apron = np.where(np.isnan(apron), extend_edges(heights), apron)
        t.normals = normals_from_apron(apron, t.spacing)
        t.heights = heights.astype(np.float32)
