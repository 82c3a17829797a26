"""The hiker's one 128x128 texture: the region of it each part of the body maps to (face, shirt,
trousers, boots, hat, pack) and the painters that draw each region, with a little per-pixel
grain, from the height and angle around the body a texel stands for.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from engine.assets.mesh import ImageData
from engine.assets.noise import hash_floats
from game.character.skeleton import BOOT_TOP, HEAD_TOP

_TEXTURE_SIZE = 128
# Regions of the texture in pixels: (x, y from the top, width, height).
_REGIONS = {
    "head": (0, 0, 64, 32),
    "hat": (64, 0, 64, 16),
    "pack": (64, 16, 48, 16),
    "roll": (112, 16, 16, 16),
    "torso": (0, 32, 64, 48),
    "sleeve": (64, 32, 32, 48),
    "skin": (96, 32, 16, 16),
    "legs": (0, 80, 64, 48),
    "boots": (64, 80, 48, 32),
}
_SKIN = (0.85, 0.64, 0.5)
_HAIR = (0.27, 0.17, 0.1)
_BEARD = (0.4, 0.25, 0.14)
_TROUSERS = (0.36, 0.33, 0.23)
_LEATHER = (0.36, 0.22, 0.12)
_STRAP = (0.24, 0.18, 0.12)


def uv_rect(region: str) -> tuple[float, float, float, float]:
    """(u0, v0, u1, v1) of a region in OpenGL UVs (v up), inset half a texel."""
    x, y, w, h = _REGIONS[region]
    size = _TEXTURE_SIZE
    return (
        (x + 0.5) / size,
        1.0 - (y + h - 0.5) / size,
        (x + w - 0.5) / size,
        1.0 - (y + 0.5) / size,
    )


@dataclass(frozen=True, slots=True)
class _Canvas:
    """A region's pixel grid: local s (u, 0..1 left to right), t (v, 0..1 bottom to top), the
    angle around a lofted piece (0 at its front) and pixel coordinates for per-pixel noise."""

    s: np.ndarray
    t: np.ndarray
    px: np.ndarray
    py: np.ndarray

    @property
    def angle(self) -> np.ndarray:
        return (self.s - 0.5) * 2.0 * np.pi


def _canvas(region: str) -> _Canvas:
    x, y, w, h = _REGIONS[region]
    py, px = np.mgrid[y : y + h, x : x + w]
    return _Canvas((px - x) / (w - 1.0), 1.0 - (py - y) / (h - 1.0), px, py)


def _fill(colour: Sequence[float], c: _Canvas, grain: float = 0.08, seed: int = 0) -> np.ndarray:
    """A flat colour with a little per-pixel grain, (h, w, 3)."""
    noise = hash_floats(seed, c.px, c.py) - 0.5
    return np.asarray(colour) * (1.0 + grain * noise)[..., None]


def _mix(rgb: np.ndarray, colour: Sequence[float], amount: np.ndarray | float) -> np.ndarray:
    amount = np.broadcast_to(np.asarray(amount, dtype=np.float64), rgb.shape[:2])
    return rgb + (np.asarray(colour) - rgb) * amount[..., None]


def _band(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    return ((x >= lo) & (x <= hi)).astype(np.float64)


def _plaid(c: _Canvas) -> np.ndarray:
    """Red flannel: dark stripes every 8 texels both ways, a thin ochre thread between."""
    rgb = _fill((0.62, 0.16, 0.13), c, 0.1, seed=3)
    across, down = (c.px % 8 < 2).astype(float), (c.py % 8 < 2).astype(float)
    rgb *= (1.0 - 0.32 * across - 0.32 * down + 0.1 * across * down)[..., None]
    thread = ((c.px % 8 == 5) | (c.py % 8 == 5)).astype(float)
    return _mix(rgb, (0.72, 0.55, 0.25), 0.35 * thread)


def _trousers(c: _Canvas) -> np.ndarray:
    return _fill(_TROUSERS, c, 0.12, seed=5)


def _paint_head(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), 1.44 + c.t * (HEAD_TOP - 1.44)
    rgb = _fill(_SKIN, c, 0.05, seed=1)
    cheeks = np.exp(-(((y - 1.64) / 0.015) ** 2) - ((a - 0.55) / 0.2) ** 2)
    rgb = _mix(rgb, (0.88, 0.52, 0.42), 0.35 * cheeks)
    ears = _band(a, np.pi / 2 - 0.18, np.pi / 2 + 0.18) * _band(y, 1.625, 1.685)
    rgb *= (1.0 - 0.12 * ears)[..., None]
    hairline = 1.72 - 0.11 * np.clip((a - 0.9) / 1.0, 0.0, 1.0)
    rgb = _mix(rgb, _HAIR, (y > hairline).astype(float))
    beard_top = 1.625 - 0.05 * np.clip((a - 0.45) / 0.9, 0.0, 1.0)
    beard = (y >= 1.55) * (y < beard_top) * (a < 1.4)
    rgb = _mix(rgb, _BEARD, 0.9 * beard)
    rgb = _mix(rgb, _BEARD, _band(y, 1.612, 1.63) * (a < 0.42))  # moustache
    rgb = _mix(rgb, (0.42, 0.2, 0.17), _band(y, 1.597, 1.607) * (a < 0.2))  # mouth
    rgb = _mix(rgb, (0.1, 0.08, 0.07), _band(y, 1.671, 1.689) * _band(a, 0.27, 0.45))  # eyes
    return _mix(rgb, _HAIR, _band(y, 1.697, 1.708) * _band(a, 0.22, 0.52))  # brows


def _paint_hat(c: _Canvas) -> np.ndarray:
    rgb = _fill((0.44, 0.37, 0.23), c, 0.1, seed=7)
    rgb *= (1.0 - 0.3 * (c.t < 0.25))[..., None]  # under the brim
    return _mix(rgb, (0.22, 0.14, 0.09), _band(c.t, 0.5, 0.62))  # hat band


def _paint_torso(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), 0.80 + c.t * 0.70
    rgb = _plaid(c)
    rgb *= (1.0 - 0.15 * (a < 0.06))[..., None]  # button placket
    buttons = (a < 0.04) & (np.abs((y - 1.08) % 0.07 - 0.035) > 0.028) & (y > 1.06)
    rgb = _mix(rgb, (0.88, 0.84, 0.74), buttons & (y < 1.44))
    rgb *= (1.0 - 0.25 * (y > 1.455))[..., None]  # collar
    straps = _band(np.abs(a - 0.5), 0.0, 0.09) * _band(y, 1.1, 1.5)
    straps += _band(np.abs(a - (np.pi - 0.5)), 0.0, 0.1) * _band(y, 1.3, 1.5)
    straps += _band(a, 0.0, 0.5) * _band(y, 1.325, 1.342)  # chest strap
    rgb = _mix(rgb, _STRAP, np.clip(straps, 0.0, 1.0))
    rgb = np.where((y < 0.995)[..., None], _trousers(c), rgb)
    belt = _band(y, 0.995, 1.04)
    rgb = _mix(rgb, (0.27, 0.16, 0.09), belt)
    return _mix(rgb, (0.78, 0.64, 0.3), belt * (a < 0.13) * _band(y, 1.0, 1.035))  # buckle


def _paint_sleeve(c: _Canvas) -> np.ndarray:
    y = 0.90 + c.t * 0.605
    rgb = _plaid(c)
    return rgb * (1.0 - 0.22 * _band(y, 0.9, 0.955))[..., None]  # cuff


def _paint_legs(c: _Canvas) -> np.ndarray:
    side, y = np.abs(np.abs(c.angle) - np.pi / 2), 0.13 + c.t * 0.87
    rgb = _trousers(c)
    rgb *= (1.0 - 0.2 * (side < 0.07))[..., None]  # outer seam
    pocket = (side < 0.42) & _band(y, 0.6, 0.75).astype(bool)
    edge = pocket & ((side > 0.34) | (y < 0.612) | _band(y, 0.715, 0.725).astype(bool))
    rgb *= (1.0 - 0.07 * pocket - 0.18 * edge)[..., None]
    rgb *= (1.0 + 0.1 * np.exp(-(((y - 0.5) / 0.04) ** 2)) * (np.abs(c.angle) < 0.6))[..., None]
    return rgb * (1.0 - 0.15 * (y < 0.17))[..., None]  # cuff


def _paint_boots(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), c.t * BOOT_TOP
    rgb = _fill(_LEATHER, c, 0.12, seed=9)
    rgb *= (1.0 - 0.15 * ((a < 0.7) & (y < 0.055)))[..., None]  # toe cap
    laces = (a < 0.24) & (y > 0.07) & (((c.px + c.py) % 3 == 0) | ((c.px - c.py) % 3 == 0))
    rgb = _mix(rgb, (0.74, 0.64, 0.45), laces)
    rgb = _mix(rgb, (0.5, 0.36, 0.22), _band(y, 0.013, 0.022))  # welt
    rgb = _mix(rgb, (0.13, 0.11, 0.1), y < 0.013)  # sole
    return rgb * (1.0 - 0.2 * (y > 0.17))[..., None]


def _paint_pack(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), 1.02 + c.t * 0.41
    rgb = _fill((0.72, 0.38, 0.15), c, 0.12, seed=11)
    rgb *= (1.0 - 0.2 * (np.abs(a - np.pi / 2) < 0.1))[..., None]  # side seams
    flap = y > 1.33
    rgb *= (1.0 - 0.2 * flap - 0.2 * _band(y, 1.33, 1.342))[..., None]
    pocket = (a > 2.45) & _band(y, 1.08, 1.25).astype(bool)
    rgb *= (1.0 - 0.1 * pocket - 0.15 * (pocket & ((a < 2.55) | (y > 1.235))))[..., None]
    buckles = _band(np.abs(a - (np.pi - 0.35)), 0.0, 0.12) * _band(y, 1.3, 1.34)
    return _mix(rgb, (0.7, 0.7, 0.66), buckles)


def _paint_roll(c: _Canvas) -> np.ndarray:
    rgb = _fill((0.33, 0.4, 0.52), c, 0.1, seed=13)
    rgb *= (1.0 + 0.2 * (c.py % 4 == 0))[..., None]
    straps = _band(c.t, 0.17, 0.26) + _band(c.t, 0.74, 0.83)
    return _mix(rgb, _STRAP, straps)


def build_texture() -> ImageData:
    painters: dict[str, Callable[[_Canvas], np.ndarray]] = {
        "head": _paint_head,
        "hat": _paint_hat,
        "pack": _paint_pack,
        "roll": _paint_roll,
        "torso": _paint_torso,
        "sleeve": _paint_sleeve,
        "skin": lambda c: _fill(_SKIN, c, 0.05, seed=2),
        "legs": _paint_legs,
        "boots": _paint_boots,
    }
    rgb = np.full((_TEXTURE_SIZE, _TEXTURE_SIZE, 3), 0.3)  # unused texels: no black to bleed
    for region, paint in painters.items():
        x, y, w, h = _REGIONS[region]
        rgb[y : y + h, x : x + w] = paint(_canvas(region))
    pixels = np.empty((_TEXTURE_SIZE, _TEXTURE_SIZE, 4), dtype=np.uint8)
    pixels[..., :3] = np.clip(rgb * 255.0 + 0.5, 0, 255).astype(np.uint8)
    pixels[..., 3] = 255
    return ImageData(pixels, source="<procedural hiker texture>")
