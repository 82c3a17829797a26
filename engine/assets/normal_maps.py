"""Tangent-space normal maps from height fields, so generated surfaces get matching relief."""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import ImageData


def luminance(image: ImageData) -> np.ndarray:
    """Brightness in [0, 1]: a colour texture's own detail used as its height (dark = low)."""
    rgb = image.pixels[..., :3].astype(np.float32) / 255.0
    return rgb @ np.array([0.299, 0.587, 0.114], dtype=np.float32)


def normal_map_from_height(
    height: np.ndarray, strength: float = 2.0, source: str = ""
) -> ImageData:
    """Encode the slopes of ``height`` (rows top to bottom, wrapping) as an RGB normal map.

    +X follows increasing U (image right), +Y increasing V (image up, since rows run top to
    bottom), +Z leaves the surface; ``strength`` scales slopes measured in height per texel.
    """
    h = np.asarray(height, dtype=np.float32)
    if h.ndim != 2 or min(h.shape) < 2:
        raise ValueError("height field must be a 2D array at least 2x2")
    du = (np.roll(h, -1, axis=1) - np.roll(h, 1, axis=1)) * 0.5
    dv = (np.roll(h, 1, axis=0) - np.roll(h, -1, axis=0)) * 0.5  # row above is +V
    normal = np.stack([-du * strength, -dv * strength, np.ones_like(h)], axis=-1)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    pixels = np.empty((*h.shape, 4), dtype=np.uint8)
    pixels[..., :3] = np.round((normal * 0.5 + 0.5) * 255.0).astype(np.uint8)
    pixels[..., 3] = 255
    return ImageData(pixels, source or "<normal map>")


def decode_normal_map(image: ImageData) -> np.ndarray:
    """(H, W, 3) unit vectors back from a normal map, as the shader reads them."""
    n = image.pixels[..., :3].astype(np.float32) / 255.0 * 2.0 - 1.0
    return n / np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-6)
