"""The water's wave maps: a tileable DuDv map and the normal map that matches it.

Both come from one tileable height field of little waves: the DuDv map stores the field's
slope (how far a ray is bent, per axis), the normal map the same slopes as surface normals,
so the highlights of the sun sit where the distortion does. Data maps: upload with
``srgb=False``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from engine.assets.image import load_image
from engine.assets.mesh import ImageData
from engine.assets.noise import tileable_fbm
from engine.assets.normal_maps import normal_map_from_height
from engine.errors import AssetError

MAP_SIZE = 128
WAVE_CELLS = 6  # lattice cells of the coarsest octave across the map
NORMAL_STRENGTH = 1.3  # slope scale of the normal map at 32 texels per map; scaled with size


@dataclass(frozen=True, slots=True)
class WaterMaps:
    """A DuDv map and its matching normal map, the same size."""

    dudv: ImageData
    normal: ImageData


def wave_heights(size: int = MAP_SIZE, seed: int = 0, cells: int = WAVE_CELLS) -> np.ndarray:
    """(size, size) heights in [-1, 1] whose opposite edges join: crests of little waves."""
    if size < 8:
        raise ValueError(f"wave map size must be at least 8, got {size}")
    base = tileable_fbm(size, cells, octaves=4, seed=seed, gain=0.55)
    # Folding the noise (1 - |n|) turns smooth blobs into sharp-crested ripples.
    ridges = 1.0 - 2.0 * np.abs(tileable_fbm(size, cells * 2, octaves=3, seed=seed + 1))
    field = 0.6 * base + 0.4 * ridges
    field -= field.mean()
    return field / max(float(np.abs(field).max()), 1e-9)


def slopes(height: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Central differences along U (columns) and V (rows upwards), wrapping at the edges,
    the same way :func:`normal_map_from_height` measures them."""
    h = np.asarray(height, dtype=np.float64)
    du = (np.roll(h, -1, axis=1) - np.roll(h, 1, axis=1)) * 0.5
    dv = (np.roll(h, 1, axis=0) - np.roll(h, -1, axis=0)) * 0.5
    return du, dv


def dudv_from_height(height: np.ndarray, source: str = "") -> ImageData:
    """The slopes of ``height`` as a DuDv map: red = dU, green = dV, 0.5 meaning none.

    Slopes are scaled so the steepest fills the 0-255 range; the shader scales distortion.
    """
    du, dv = slopes(height)
    peak = max(float(np.abs(du).max()), float(np.abs(dv).max()), 1e-9)
    pixels = np.empty((*du.shape, 4), dtype=np.uint8)
    pixels[..., 0] = np.round((du / peak * 0.5 + 0.5) * 255.0)
    pixels[..., 1] = np.round((dv / peak * 0.5 + 0.5) * 255.0)
    pixels[..., 2] = 128
    pixels[..., 3] = 255
    return ImageData(pixels, source or "<water dudv map>")


@lru_cache(maxsize=4)
def water_maps(size: int = MAP_SIZE, seed: int = 0) -> WaterMaps:
    """The engine's wave maps for ``seed`` (made once, then shared by every water tile)."""
    height = wave_heights(size, seed)
    scale = size / 32.0  # a ripple's slope in height per texel shrinks as the map grows
    return WaterMaps(
        dudv=dudv_from_height(height, f"<water dudv map {seed}>"),
        normal=normal_map_from_height(
            height, NORMAL_STRENGTH * scale, source=f"<water normal map {seed}>"
        ),
    )


def load_water_maps(dudv_path: str | Path, normal_path: str | Path) -> WaterMaps:
    """Read a DuDv map and a normal map from image files; AssetError names the bad one."""
    dudv, normal = load_image(dudv_path), load_image(normal_path)
    if (dudv.width, dudv.height) != (normal.width, normal.height):
        raise AssetError(
            normal_path,
            f"normal map is {normal.width}x{normal.height} but the DuDv map {dudv_path} is "
            f"{dudv.width}x{dudv.height}: they must match",
        )
    return WaterMaps(dudv, normal)
