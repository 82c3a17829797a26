"""Painting blend maps from a terrain: fields per blend-map pixel, combined into an image.

A blend map's pixel (row r, column c) covers world ``origin + size * ((c, r) + 0.5) / pixels``
(row 0 at the smallest z, as the terrain reads it). The fields here (height, slope, distance
to a path) are all numpy over the whole map; a scene mixes them with its own noise into red,
green and blue weights and :func:`blend_map_image` packs them.
"""

from __future__ import annotations

import itertools

import numpy as np

from engine.assets.mesh import ImageData
from engine.components.terrain import Terrain
from engine.terrain.grid import compute_normals


def pixel_centres(terrain: Terrain, pixels: int) -> tuple[np.ndarray, np.ndarray]:
    """World x and z (pixels, pixels) of the centre of every blend-map pixel."""
    if int(pixels) != pixels or pixels < 1:
        raise ValueError(f"blend map size must be a positive integer, got {pixels!r}")
    t = (np.arange(pixels) + 0.5) / pixels * terrain.size
    return np.meshgrid(terrain.origin[0] + t, terrain.origin[1] + t)


def sample_vertices(terrain: Terrain, values: np.ndarray, x: np.ndarray, z: np.ndarray):
    """Bilinear interpolation of per-vertex ``values`` (n, n[, k]) at world (x, z), clamped."""
    n = terrain.resolution
    gx = np.clip((np.asarray(x) - terrain.origin[0]) / terrain.spacing, 0.0, n - 1.0)
    gz = np.clip((np.asarray(z) - terrain.origin[1]) / terrain.spacing, 0.0, n - 1.0)
    j = np.minimum(np.floor(gx).astype(np.int64), n - 2)
    i = np.minimum(np.floor(gz).astype(np.int64), n - 2)
    fx, fz = gx - j, gz - i
    if values.ndim == 3:
        fx, fz = fx[..., None], fz[..., None]
    top = values[i, j] * (1 - fx) + values[i, j + 1] * fx
    bottom = values[i + 1, j] * (1 - fx) + values[i + 1, j + 1] * fx
    return top * (1 - fz) + bottom * fz


def _axis_weights(terrain: Terrain, pixels: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For pixel centres along one side: the vertex before, the one after, and the weight."""
    n = terrain.resolution
    g = np.clip((np.arange(pixels) + 0.5) / pixels * (n - 1), 0.0, n - 1.0)
    lo = np.minimum(np.floor(g).astype(np.int64), n - 2)
    return lo, lo + 1, g - lo


def resample_vertices(terrain: Terrain, values: np.ndarray, pixels: int) -> np.ndarray:
    """Per-vertex ``values`` (n, n) at every blend-map pixel centre (pixels, pixels).

    The same bilinear result as :func:`sample_vertices` at :func:`pixel_centres`, done
    separably (along x, then along z), which is several times faster on a whole map.
    """
    if int(pixels) != pixels or pixels < 1:
        raise ValueError(f"blend map size must be a positive integer, got {pixels!r}")
    lo, hi, f = _axis_weights(terrain, pixels)
    v = np.asarray(values, dtype=np.float64)
    rows = v[:, lo] * (1 - f) + v[:, hi] * f
    return rows[lo] * (1 - f)[:, None] + rows[hi] * f[:, None]


def height_field(terrain: Terrain, pixels: int) -> np.ndarray:
    """Terrain height under each blend-map pixel."""
    return resample_vertices(terrain, terrain.heights, pixels)


def slope_field(terrain: Terrain, pixels: int) -> np.ndarray:
    """Slope in degrees under each blend-map pixel, from the smooth vertex normals."""
    normals = terrain.normals
    if normals is None:
        normals = compute_normals(terrain.heights, terrain.spacing)
    ny = resample_vertices(terrain, normals[..., 1], pixels)
    return np.degrees(np.arccos(np.clip(ny, -1.0, 1.0)))


def smooth_path(points: np.ndarray, step: float = 1.0) -> np.ndarray:
    """A Catmull-Rom curve through world (x, z) ``points``, as a polyline about ``step`` apart."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(p) < 2:
        raise ValueError("a path needs at least two points")
    if not step > 0:
        raise ValueError(f"path step must be positive, got {step}")
    padded = np.vstack([2 * p[0] - p[1], p, 2 * p[-1] - p[-2]])
    out = [p[:1]]
    for k in range(1, len(padded) - 2):
        p0, p1, p2, p3 = padded[k - 1 : k + 3]
        count = max(int(np.ceil(np.linalg.norm(p2 - p1) / step)), 1)
        t = (np.arange(1, count + 1) / count)[:, None]
        out.append(
            0.5
            * (
                2 * p1
                + (p2 - p0) * t
                + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t**2
                + (3 * p1 - p0 - 3 * p2 + p3) * t**3
            )
        )
    return np.vstack(out)


def path_distance(terrain: Terrain, pixels: int, polyline: np.ndarray, reach: float) -> np.ndarray:
    """Distance from each blend-map pixel to the polyline, up to ``reach`` (inf beyond).

    Each segment only visits the pixels within ``reach`` of it, so a long path over a large
    map stays cheap.
    """
    line = np.asarray(polyline, dtype=np.float64).reshape(-1, 2)
    dist = np.full((pixels, pixels), np.inf)
    px = terrain.size / pixels
    ox, oz = terrain.origin
    for a, b in itertools.pairwise(line):
        lo = np.floor((np.minimum(a, b) - reach - (ox, oz)) / px - 0.5).astype(int)
        hi = np.ceil((np.maximum(a, b) + reach - (ox, oz)) / px - 0.5).astype(int) + 1
        c0, r0 = np.maximum(lo, 0)
        c1, r1 = np.minimum(hi, pixels)
        if c0 >= c1 or r0 >= r1:
            continue
        x = ox + (np.arange(c0, c1) + 0.5) * px
        z = oz + (np.arange(r0, r1) + 0.5) * px
        ab = b - a
        t = ((x[None, :] - a[0]) * ab[0] + (z[:, None] - a[1]) * ab[1]) / max(ab @ ab, 1e-12)
        t = np.clip(t, 0.0, 1.0)
        d = np.hypot(x[None, :] - (a[0] + t * ab[0]), z[:, None] - (a[1] + t * ab[1]))
        window = dist[r0:r1, c0:c1]
        np.minimum(window, d, out=window)
    return dist


def blend_map_image(
    red: np.ndarray, green: np.ndarray, blue: np.ndarray, source: str = "<blend map>"
) -> ImageData:
    """Pack weights in [0, 1] into an RGBA8 blend map; where they sum past 1 they are scaled
    down together, so the background gets exactly what is left."""
    rgb = np.clip(np.stack([red, green, blue], axis=-1), 0.0, 1.0)
    total = rgb.sum(axis=-1, keepdims=True)
    rgb = np.where(total > 1.0, rgb / np.maximum(total, 1e-9), rgb)
    pixels = np.empty((*rgb.shape[:2], 4), dtype=np.uint8)
    pixels[..., :3] = np.round(rgb * 255.0).astype(np.uint8)
    pixels[..., 3] = 255
    return ImageData(pixels, source)
