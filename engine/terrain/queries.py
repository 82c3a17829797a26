"""Where the ground is: height, normal, slope and blend weights at world (x, z).

All functions take scalars or arrays. The height is interpolated barycentrically on the
triangle of the cell that (x, z) falls in, split the way the mesh is drawn (the diagonal from
(j, i+1) to (j+1, i)), so an entity standing at ``height_at`` stands on the drawn surface.
Points off the terrain give NaN.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from engine.components.terrain import LAYER_NAMES, Terrain


def contains(terrain: Terrain, x: np.ndarray | float, z: np.ndarray | float) -> np.ndarray:
    """True where world (x, z) lies over the terrain (its edges included)."""
    ox, oz = terrain.origin
    x, z = np.asarray(x), np.asarray(z)
    return (x >= ox) & (x <= ox + terrain.size) & (z >= oz) & (z <= oz + terrain.size)


def _cells(terrain: Terrain, x, z):
    """Cell indices, position inside the cell, the four corner heights and an inside mask."""
    x, z = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(z, np.float64))
    n = terrain.resolution
    gx = (x - terrain.origin[0]) / terrain.spacing
    gz = (z - terrain.origin[1]) / terrain.spacing
    inside = (gx >= 0) & (gx <= n - 1) & (gz >= 0) & (gz <= n - 1)
    gx, gz = np.where(inside, gx, 0.0), np.where(inside, gz, 0.0)
    j = np.clip(np.floor(gx), 0, n - 2).astype(np.int64)
    i = np.clip(np.floor(gz), 0, n - 2).astype(np.int64)
    h = terrain.heights
    corners = (
        h[i, j].astype(np.float64),  # (j, i): top left
        h[i, j + 1].astype(np.float64),  # top right
        h[i + 1, j].astype(np.float64),  # bottom left
        h[i + 1, j + 1].astype(np.float64),  # bottom right
    )
    return gx - j, gz - i, corners, inside


def _scalar_or_array(value: np.ndarray, like_x, like_z):
    return float(value) if np.ndim(like_x) == 0 and np.ndim(like_z) == 0 else value


def height_at(terrain: Terrain, x: np.ndarray | float, z: np.ndarray | float):
    """Ground height at world (x, z); NaN off the terrain."""
    fx, fz, (h00, h10, h01, h11), inside = _cells(terrain, x, z)
    first = fx + fz <= 1.0
    # Barycentric weights: triangle (TL, TR, BL) are (1 - fx - fz, fx, fz); triangle
    # (BR, BL, TR) are (fx + fz - 1, 1 - fx, 1 - fz).
    upper = h00 * (1.0 - fx - fz) + h10 * fx + h01 * fz
    lower = h11 * (fx + fz - 1.0) + h01 * (1.0 - fx) + h10 * (1.0 - fz)
    result = np.where(inside, np.where(first, upper, lower), np.nan)
    return _scalar_or_array(result, x, z)


def normal_at(terrain: Terrain, x: np.ndarray | float, z: np.ndarray | float) -> np.ndarray:
    """Unit normal (..., 3) of the triangle under world (x, z); NaN off the terrain."""
    fx, fz, (h00, h10, h01, h11), inside = _cells(terrain, x, z)
    first = fx + fz <= 1.0
    s = terrain.spacing
    dx = np.where(first, h10 - h00, h11 - h01) / s
    dz = np.where(first, h01 - h00, h11 - h10) / s
    normal = np.stack([-dx, np.ones_like(dx), -dz], axis=-1)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    return np.where(inside[..., None], normal, np.nan)


def slope_at(terrain: Terrain, x: np.ndarray | float, z: np.ndarray | float):
    """Slope in degrees from horizontal at world (x, z); NaN off the terrain."""
    ny = normal_at(terrain, x, z)[..., 1]
    result = np.degrees(np.arccos(np.clip(ny, -1.0, 1.0)))
    return _scalar_or_array(result, x, z)


def blend_weights_at(terrain: Terrain, x: np.ndarray | float, z: np.ndarray | float) -> np.ndarray:
    """Weights (..., 4) of the layers (background, red, green, blue) at world (x, z).

    The blend map is sampled bilinearly between pixel centres, as the GPU does; the background
    gets what red, green and blue leave. Without a blend map the background is everywhere.
    """
    x, z = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(z, np.float64))
    weights = np.zeros((*x.shape, len(LAYER_NAMES)))
    if terrain.blend_map is None:
        weights[..., 0] = 1.0
        return weights
    pixels = terrain.blend_map.pixels
    height, width = pixels.shape[:2]
    u = np.clip((x - terrain.origin[0]) / terrain.size * width - 0.5, 0.0, width - 1.0)
    v = np.clip((z - terrain.origin[1]) / terrain.size * height - 0.5, 0.0, height - 1.0)
    c0 = np.minimum(np.floor(u).astype(np.int64), max(width - 2, 0))
    r0 = np.minimum(np.floor(v).astype(np.int64), max(height - 2, 0))
    c1, r1 = np.minimum(c0 + 1, width - 1), np.minimum(r0 + 1, height - 1)
    fu, fv = (u - c0)[..., None], (v - r0)[..., None]

    def texel(r: np.ndarray, c: np.ndarray) -> np.ndarray:
        return pixels[r, c, :3].astype(np.float64) / 255.0

    top = texel(r0, c0) * (1 - fu) + texel(r0, c1) * fu
    bottom = texel(r1, c0) * (1 - fu) + texel(r1, c1) * fu
    rgb = top * (1 - fv) + bottom * fv
    weights[..., 1:] = rgb
    weights[..., 0] = np.clip(1.0 - rgb.sum(axis=-1), 0.0, 1.0)
    return weights


def ground_height(terrains: Iterable[Terrain], x: np.ndarray | float, z: np.ndarray | float):
    """Height at world (x, z) on the first of ``terrains`` that covers it; NaN off all of them."""
    xs, zs = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(z, np.float64))
    result = np.full(xs.shape, np.nan)
    for terrain in terrains:
        todo = np.isnan(result) & contains(terrain, xs, zs)
        if todo.any():
            result[todo] = height_at(terrain, xs[todo], zs[todo])
    return _scalar_or_array(result, x, z)
