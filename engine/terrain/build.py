"""Making Terrain components: from a height function (procedural) or from a heightmap image.

A height function takes the vertex x values and z values and returns the (len(zs), len(xs))
grid, like :meth:`HeightGenerator.grid`; it is asked for one vertex more on every side so the
normals along the edges come from real neighbours, and two terrains side by side built from the
same function match in height and shading along their shared edge.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from engine.assets.heightmap import load_heightmap
from engine.components.terrain import Terrain
from engine.terrain.grid import normals_from_apron, padded_axis

GridFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]
MAX_RESOLUTION = 8193


def check_layout(resolution: int, size: float, origin: tuple[float, float]) -> None:
    """Refuse resolutions, sizes and origins no terrain can have, saying which and why."""
    if isinstance(resolution, bool) or int(resolution) != resolution:
        raise ValueError(f"terrain resolution must be an integer, got {resolution!r}")
    if not 2 <= resolution <= MAX_RESOLUTION:
        raise ValueError(f"terrain resolution must be 2..{MAX_RESOLUTION}, got {resolution}")
    if not (math.isfinite(size) and size > 0):
        raise ValueError(f"terrain size must be positive and finite, got {size}")
    if len(origin) != 2 or not all(math.isfinite(float(v)) for v in origin):
        raise ValueError(f"terrain origin must be finite (x, z), got {origin!r}")


def terrain_from_function(
    heights: GridFunction,
    resolution: int,
    size: float,
    origin: tuple[float, float] = (0.0, 0.0),
    **fields: object,
) -> Terrain:
    """A Terrain of resolution x resolution vertices sampled from ``heights(xs, zs)``.

    ``fields`` go to :class:`Terrain` (blend_map, layers, chunk_cells...).
    """
    check_layout(resolution, size, origin)
    n = int(resolution)
    xs = padded_axis(float(origin[0]), float(size), n)
    zs = padded_axis(float(origin[1]), float(size), n)
    apron = np.asarray(heights(xs, zs), dtype=np.float64)
    if apron.shape != (n + 2, n + 2):
        raise ValueError(f"height function returned {apron.shape}, expected {(n + 2, n + 2)}")
    if not np.isfinite(apron).all():
        raise ValueError("height function returned non-finite heights")
    normals = normals_from_apron(apron, size / (n - 1))
    return Terrain(
        heights=apron[1:-1, 1:-1].astype(np.float32),
        size=float(size),
        origin=(float(origin[0]), float(origin[1])),
        normals=normals,
        **fields,  # type: ignore[arg-type]
    )


def terrain_from_heightmap(
    path: str | Path,
    size: float,
    min_height: float,
    max_height: float,
    origin: tuple[float, float] = (0.0, 0.0),
    resolution: int | None = None,
    resample: bool = True,
    **fields: object,
) -> Terrain:
    """A Terrain from a heightmap image; see :func:`engine.assets.heightmap.load_heightmap`."""
    if resolution is not None:
        check_layout(resolution, size, origin)
    else:
        check_layout(2, size, origin)
    heights = load_heightmap(path, min_height, max_height, resolution, resample)
    return Terrain(heights=heights, size=float(size), origin=origin, **fields)  # type: ignore[arg-type]
