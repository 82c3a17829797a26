"""Fern cutout textures drawn procedurally: fronds of leaflets with soft alpha edges.

A 2x2 atlas of four variants lets one instanced draw show four kinds of fern.
"""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import ImageData

_ATLAS_CELLS = 2
_EDGE_SOFTNESS = 1.2  # pixels of alpha ramp at a leaflet's edge


def _paint_ellipse(
    canvas: np.ndarray,
    centre: np.ndarray,
    axis: np.ndarray,
    half_length: float,
    half_width: float,
    color: np.ndarray,
) -> None:
    """Alpha-composite a soft ellipse (major axis along unit ``axis``) onto RGBA ``canvas``."""
    size = canvas.shape[0]
    reach = half_length + 2
    x0, x1 = int(max(centre[0] - reach, 0)), int(min(centre[0] + reach + 1, size))
    y0, y1 = int(max(centre[1] - reach, 0)), int(min(centre[1] + reach + 1, size))
    if x0 >= x1 or y0 >= y1:
        return
    ys, xs = np.mgrid[y0:y1, x0:x1].astype(np.float32)
    dx, dy = xs - centre[0], ys - centre[1]
    along = dx * axis[0] + dy * axis[1]
    across = -dx * axis[1] + dy * axis[0]
    r = np.sqrt((along / half_length) ** 2 + (across / half_width) ** 2)
    alpha = np.clip((1.0 - r) * half_width / _EDGE_SOFTNESS, 0.0, 1.0)[..., None]
    region = canvas[y0:y1, x0:x1]
    region[..., :3] = region[..., :3] * (1 - alpha) + color * alpha
    region[..., 3:] = np.maximum(region[..., 3:], alpha)


def _frond(canvas: np.ndarray, rng: np.random.Generator, angle: float, hue: np.ndarray) -> None:
    """One frond: a curved stem from the bottom centre with paired leaflets shrinking to the tip."""
    size = canvas.shape[0]
    base = np.array([size * 0.5, size * 0.97])
    length = size * rng.uniform(0.45, 0.62)
    direction = np.array([np.sin(angle), -np.cos(angle)])
    droop = np.array([np.sign(angle) * 0.2, 0.5]) * length * rng.uniform(0.2, 0.5)
    steps = 48
    t = np.linspace(0.0, 1.0, steps)[:, None]
    stem = base + direction * length * t + droop * t * t
    tangent = np.gradient(stem, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)
    stem_color = hue * 0.55
    for i in range(0, steps, 2):
        _paint_ellipse(canvas, stem[i], tangent[i], 2.0, 1.0, stem_color)
    for i in range(3, steps - 2, 3):
        frac = i / steps
        leaf = size * 0.12 * (1.0 - frac) ** 0.7 + 2.0
        shade = hue * rng.uniform(0.8, 1.15) * (0.75 + 0.35 * frac)
        for side in (-1.0, 1.0):
            axis = normal[i] * side * 0.85 + tangent[i] * 0.5
            axis /= np.linalg.norm(axis)
            centre = stem[i] + axis * leaf * 0.55
            _paint_ellipse(canvas, centre, axis, leaf * 0.55, leaf * 0.2, np.clip(shade, 0, 1))


_HUES = (
    np.array([0.22, 0.45, 0.12]),
    np.array([0.30, 0.50, 0.10]),
    np.array([0.16, 0.38, 0.14]),
    np.array([0.38, 0.45, 0.12]),
)


def fern_texture(size: int = 256, seed: int = 0) -> ImageData:
    """One fern seen from the side, on transparent black; deterministic for ``seed``."""
    rng = np.random.default_rng(seed)
    canvas = np.zeros((size, size, 4), dtype=np.float32)
    hue = _HUES[seed % len(_HUES)]
    fronds = rng.integers(5, 9)
    for angle in np.sort(rng.uniform(-0.95, 0.95, fronds)):
        _frond(canvas, rng, float(angle), hue)
    pixels = np.round(np.clip(canvas, 0.0, 1.0) * 255.0).astype(np.uint8)
    return ImageData(pixels, f"<procedural fern {seed}>")


def fern_atlas(cell_size: int = 256, seed: int = 0) -> ImageData:
    """A 2x2 atlas of four fern variants; atlas index k is cell (k % 2, k // 2), top left = 0."""
    cells = [fern_texture(cell_size, seed * 4 + k).pixels for k in range(_ATLAS_CELLS**2)]
    rows = [
        np.hstack(cells[r * _ATLAS_CELLS : (r + 1) * _ATLAS_CELLS]) for r in range(_ATLAS_CELLS)
    ]
    return ImageData(np.vstack(rows), f"<procedural fern atlas {seed}>")
