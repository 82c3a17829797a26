"""Heightmap images: greyscale or colour PNG (the red channel, as the seed says), 8 or 16 bit.

A pixel's value maps linearly onto [min_height, max_height]: 0 is ``min_height`` and the
format's largest value (255 or 65535) is ``max_height``. Image row 0 becomes grid row 0 (the
terrain's smallest z) and column 0 grid column 0 (smallest x), so the image reads as a map seen
from above with -z up. Pillow keeps 16-bit greyscale; 16-bit *colour* PNGs reach us through
Pillow at 8 bits per channel, so they map at 8-bit precision.

A heightmap whose size differs from the requested resolution is resampled (bilinear, corners
to corners) or, with ``resample=False``, refused; it is never cropped.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from PIL import Image

from engine.assets.image import open_image, read_asset_bytes
from engine.errors import AssetError

_SIXTEEN_BIT = {"I;16": "<u2", "I;16L": "<u2", "I;16B": ">u2", "I;16N": "=u2"}
MIN_RESOLUTION = 2


def load_heightmap(
    path: str | Path,
    min_height: float = 0.0,
    max_height: float = 1.0,
    resolution: int | None = None,
    resample: bool = True,
) -> np.ndarray:
    """Heights (n, n) float32 from an image file; ``resolution`` None keeps the image's size."""
    values = decode_heightmap(read_asset_bytes(path, "heightmap file"), str(path))
    return heights_from_values(values, min_height, max_height, resolution, resample, str(path))


def decode_heightmap(data: bytes, source: str) -> np.ndarray:
    """The image's heights as floats in [0, 1]: grey or red, 8 or 16 bit, validated square."""
    if not data:
        raise AssetError(source, "heightmap file is empty")
    with open_image(data, source) as img:
        img.load()
        values = _unit_values(img)
    check_square(values.shape, source)
    return values


def _unit_values(img: Image.Image) -> np.ndarray:
    width, height = img.size
    if width == 0 or height == 0:
        return np.zeros((height, width))
    if img.mode in _SIXTEEN_BIT:
        raw = np.frombuffer(img.tobytes(), dtype=_SIXTEEN_BIT[img.mode]).reshape(height, width)
        return raw.astype(np.float64) / 65535.0
    if img.mode == "I":  # 32-bit ints: how Pillow may hand over 16-bit greyscale PNGs
        raw = np.asarray(img, dtype=np.int64)
        return np.clip(raw, 0, 65535).astype(np.float64) / 65535.0
    if img.mode == "F":
        return np.clip(np.asarray(img, dtype=np.float64), 0.0, 1.0)
    if img.mode in ("L", "LA", "1"):
        return np.asarray(img.convert("L"), dtype=np.float64) / 255.0
    return np.asarray(img.convert("RGB"), dtype=np.float64)[..., 0] / 255.0


def check_square(shape: tuple[int, ...], source: str) -> None:
    """Refuse empty, tiny or non-square grids with the reason."""
    height, width = shape[:2]
    if width == 0 or height == 0:
        raise AssetError(source, f"heightmap is empty ({width}x{height} pixels)")
    if width != height:
        raise AssetError(source, f"heightmap is {width}x{height} pixels; it must be square")
    if width < MIN_RESOLUTION:
        raise AssetError(source, f"heightmap is {width}x{height}; it needs at least 2x2 pixels")


def heights_from_values(
    values: np.ndarray,
    min_height: float,
    max_height: float,
    resolution: int | None = None,
    resample: bool = True,
    source: str = "<heightmap>",
) -> np.ndarray:
    """Map unit values onto [min_height, max_height], resampled to ``resolution`` if asked."""
    for name, value in (("min_height", min_height), ("max_height", max_height)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value}")
    if max_height < min_height:
        raise ValueError(f"max_height {max_height} is below min_height {min_height}")
    n = values.shape[0]
    if resolution is not None:
        if isinstance(resolution, bool) or int(resolution) != resolution:
            raise ValueError(f"resolution must be an integer, got {resolution!r}")
        if resolution < MIN_RESOLUTION:
            raise ValueError(f"resolution must be at least {MIN_RESOLUTION}, got {resolution}")
        if resolution != n:
            if not resample:
                raise AssetError(
                    source,
                    f"heightmap is {n}x{n} but the terrain wants {resolution}x{resolution}; "
                    "pass resample=True or a matching image",
                )
            values = resample_grid(values, int(resolution))
    heights = min_height + values * (max_height - min_height)
    return np.ascontiguousarray(heights, dtype=np.float32)


def resample_grid(values: np.ndarray, resolution: int) -> np.ndarray:
    """Bilinear resampling of a square grid; its corner samples stay the corners."""
    n = values.shape[0]
    t = np.linspace(0.0, n - 1.0, resolution)
    lo = np.minimum(np.floor(t).astype(np.int64), n - 2)
    f = t - lo
    rows = values[lo] * (1.0 - f)[:, None] + values[lo + 1] * f[:, None]
    return rows[:, lo] * (1.0 - f)[None, :] + rows[:, lo + 1] * f[None, :]
