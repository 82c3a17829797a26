"""Procedural, seamless RGBA textures for natural scenes, generated at start-up with numpy.

Each generator is deterministic for its seed and built only from tileable noise (or per-pixel
hashes, which tile trivially), so the images repeat without visible edges under GL_REPEAT.
Colours are blended from a few tones by fBm fields, with speckles and streaks on top, so
surfaces read as grass, soil, stone or wood rather than flat paint.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from engine.assets.mesh import ImageData
from engine.assets.noise import hash_floats, tileable_fbm

Colour = tuple[float, float, float]
Stops = Sequence[tuple[float, Colour]]


def _field(size: int, cells: int | tuple[int, int], seed: int, octaves: int = 4) -> np.ndarray:
    """Tileable fBm stretched to [0, 1], so colour ramps see the full range at any scale."""
    f = tileable_fbm(size, cells, octaves=octaves, seed=seed)
    lo, hi = f.min(), f.max()
    return (f - lo) / max(hi - lo, 1e-9)


def _white(size: int, seed: int) -> np.ndarray:
    """Per-pixel uniform noise in [0, 1) for speckles (a pixel hash always tiles)."""
    y, x = np.mgrid[0:size, 0:size]
    return hash_floats(seed, x, y)


def _ramp(t: np.ndarray, stops: Stops) -> np.ndarray:
    """Map a [0, 1] field through colour stops to an (H, W, 3) float image."""
    at = [s for s, _ in stops]
    colours = np.array([c for _, c in stops])
    return np.stack([np.interp(t, at, colours[:, k]) for k in range(3)], axis=-1)


def _smoothstep(lo: float, hi: float, t: np.ndarray) -> np.ndarray:
    u = np.clip((t - lo) / (hi - lo), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def _blend(rgb: np.ndarray, colour: Colour, amount: np.ndarray) -> np.ndarray:
    """Mix toward ``colour`` by a per-pixel ``amount`` in [0, 1]."""
    return rgb + (np.asarray(colour) - rgb) * amount[..., None]


def _image(rgb: np.ndarray, name: str) -> ImageData:
    pixels = np.empty((*rgb.shape[:2], 4), dtype=np.uint8)
    pixels[..., :3] = np.clip(rgb * 255.0 + 0.5, 0, 255).astype(np.uint8)
    pixels[..., 3] = 255
    return ImageData(pixels, source=f"<procedural {name}>")


def _blade_dashes(size: int, seed: int, length: int = 6) -> np.ndarray:
    """Short vertical dashes in [0, 1): one random value per staggered run of ``length`` rows."""
    y, x = np.mgrid[0:size, 0:size]
    stagger = (hash_floats(seed, x[0]) * length).astype(np.int64)
    runs = (y + stagger[None, :]) // length % max(size // length, 1)
    return hash_floats(seed + 1, x, runs)


def grass_texture(size: int = 256, seed: int = 0) -> ImageData:
    """Meadow grass: patchy greens, short blade strokes, dry patches and flecks.

    The strokes run both ways across the tile (half along each axis), as a meadow seen from
    above does: strokes all one way, seen along the ground, converge on the horizon as
    streaks."""
    patches = _field(size, 4, seed, octaves=5)
    blades = _field(size, 32, seed + 1, octaves=2)
    dashes = 0.5 * (_blade_dashes(size, seed + 2) + _blade_dashes(size, seed + 5).T)
    t = np.clip(0.5 * patches + 0.25 * blades + 0.25 * dashes, 0.0, 1.0)
    rgb = _ramp(
        t,
        [
            (0.0, (0.07, 0.15, 0.04)),
            (0.35, (0.16, 0.29, 0.08)),
            (0.6, (0.26, 0.40, 0.12)),
            (0.85, (0.38, 0.49, 0.17)),
            (1.0, (0.50, 0.55, 0.25)),
        ],
    )
    dry = _smoothstep(0.6, 0.85, _field(size, 3, seed + 3)) * 0.4
    rgb = _blend(rgb, (0.48, 0.46, 0.25), dry)
    fleck = _white(size, seed + 4)
    rgb = _blend(rgb, (0.60, 0.62, 0.32), (fleck > 0.985) * 0.7)
    return _image(_blend(rgb, (0.04, 0.08, 0.02), (fleck < 0.02) * 0.6), "grass")


def dirt_texture(size: int = 256, seed: int = 0) -> ImageData:
    """Bare soil: clumpy browns with small pebbles and dark organic specks."""
    clumps = _field(size, 6, seed, octaves=5)
    fine = _field(size, 48, seed + 1, octaves=2)
    rgb = _ramp(
        np.clip(0.7 * clumps + 0.3 * fine, 0.0, 1.0),
        [
            (0.0, (0.17, 0.11, 0.06)),
            (0.4, (0.30, 0.20, 0.12)),
            (0.7, (0.40, 0.29, 0.18)),
            (1.0, (0.52, 0.41, 0.28)),
        ],
    )
    pebbles = _smoothstep(0.8, 0.86, _field(size, 20, seed + 2, octaves=4))
    rgb = _blend(rgb, (0.55, 0.50, 0.44), pebbles * 0.8)
    speck = _white(size, seed + 3)
    return _image(_blend(rgb, (0.08, 0.05, 0.03), (speck < 0.04) * 0.7), "dirt")


def rock_texture(size: int = 256, seed: int = 0) -> ImageData:
    """Weathered stone: mottled greys with a warm tint, dark cracks, lichen and grain."""
    mottle = _field(size, 4, seed, octaves=6)
    grain = _white(size, seed + 1)
    rgb = _ramp(
        np.clip(0.85 * mottle + 0.15 * grain, 0.0, 1.0),
        [
            (0.0, (0.22, 0.22, 0.23)),
            (0.45, (0.38, 0.37, 0.36)),
            (0.75, (0.50, 0.48, 0.45)),
            (1.0, (0.62, 0.60, 0.57)),
        ],
    )
    ridge = 1.0 - np.abs(tileable_fbm(size, 5, octaves=5, seed=seed + 2))
    strength = _smoothstep(0.35, 0.7, _field(size, 3, seed + 4)) * 0.6
    rgb = _blend(rgb, (0.16, 0.16, 0.16), _smoothstep(0.965, 0.995, ridge) * strength)
    lichen = _smoothstep(0.7, 0.85, _field(size, 8, seed + 3)) * 0.5
    return _image(_blend(rgb, (0.42, 0.46, 0.26), lichen), "rock")


def bark_texture(size: int = 256, seed: int = 0) -> ImageData:
    """Tree bark: wandering vertical furrows between broken, rough plates (v runs up the trunk)."""
    x = (np.arange(size) + 0.5) / size
    wander = tileable_fbm(size, (4, 3), octaves=5, seed=seed)
    ridges = np.abs(np.sin(np.pi * (9.0 * x[None, :] + 1.3 * wander)))
    fine = np.abs(np.sin(np.pi * (23.0 * x[None, :] + 2.0 * wander)))
    breaks = _smoothstep(0.25, 0.6, _field(size, (10, 14), seed + 1, octaves=3))
    plates = _smoothstep(0.0, 0.7, ridges) * (0.55 + 0.45 * breaks) * (0.7 + 0.3 * fine)
    rough = _field(size, (48, 8), seed + 2, octaves=2)
    t = np.clip(0.8 * plates + 0.25 * rough - 0.05, 0.0, 1.0)
    rgb = _ramp(
        t,
        [
            (0.0, (0.07, 0.05, 0.03)),
            (0.3, (0.17, 0.12, 0.08)),
            (0.6, (0.29, 0.22, 0.15)),
            (1.0, (0.42, 0.35, 0.27)),
        ],
    )
    moss = _smoothstep(0.65, 0.9, _field(size, 3, seed + 3)) * (1.0 - plates) * 0.5
    return _image(_blend(rgb, (0.20, 0.27, 0.09), moss), "bark")


def leaves_texture(size: int = 256, seed: int = 0) -> ImageData:
    """Foliage for crowns: clumps of lit leaves split by dark gaps, over broad shadow."""
    shadow = _field(size, 4, seed, octaves=4)
    # Two lattices of unrelated scale hide value noise's axis-aligned blockiness.
    leaf = 0.5 * (_field(size, 19, seed + 1, octaves=2) + _field(size, 29, seed + 2, octaves=2))
    gaps = 1.0 - _smoothstep(0.0, 0.12, np.abs(tileable_fbm(size, 13, octaves=3, seed=seed + 4)))
    gaps *= _smoothstep(0.3, 0.7, _field(size, 6, seed + 5))
    lit = _smoothstep(0.55, 0.8, leaf)
    t = np.clip(0.45 * shadow + 0.35 * leaf + 0.25 * lit - 0.3 * gaps, 0.0, 1.0)
    rgb = _ramp(
        t,
        [
            (0.0, (0.03, 0.09, 0.03)),
            (0.35, (0.09, 0.21, 0.06)),
            (0.65, (0.17, 0.34, 0.09)),
            (1.0, (0.32, 0.47, 0.15)),
        ],
    )
    glint = _white(size, seed + 3)
    return _image(_blend(rgb, (0.45, 0.56, 0.22), (glint > 0.99) * 0.5), "leaves")


def wood_texture(size: int = 256, seed: int = 0) -> ImageData:
    """Sawn wood: wavy vertical grain lines in warm browns with knots of darker tone."""
    x = (np.arange(size) + 0.5) / size
    wobble = tileable_fbm(size, (3, 2), octaves=3, seed=seed)
    lines = 0.5 + 0.5 * np.sin(2.0 * np.pi * (12.0 * x[None, :] + 1.5 * wobble))
    streak = _field(size, (32, 2), seed + 1, octaves=2)
    t = np.clip(0.55 * lines**3 + 0.45 * streak, 0.0, 1.0)
    rgb = _ramp(
        t,
        [
            (0.0, (0.42, 0.27, 0.14)),
            (0.5, (0.34, 0.21, 0.11)),
            (1.0, (0.22, 0.13, 0.07)),
        ],
    )
    knots = _smoothstep(0.85, 0.97, _field(size, 4, seed + 2))
    return _image(_blend(rgb, (0.18, 0.10, 0.05), knots * 0.5), "wood")


def checker_texture(
    size: int = 64,
    cells: int = 8,
    a: Sequence[int] = (255, 255, 255, 255),
    b: Sequence[int] = (0, 0, 0, 255),
) -> ImageData:
    """A hard-edged checkerboard of ``cells`` x ``cells`` squares: a known image for tests."""
    idx = (np.arange(size) * cells) // size
    odd = (idx[:, None] + idx[None, :]) % 2 == 1
    colours = np.array([_rgba(a), _rgba(b)], dtype=np.uint8)
    return ImageData(colours[odd.astype(np.int64)], source="<procedural checker>")


def _rgba(colour: Sequence[int]) -> tuple[int, int, int, int]:
    values = tuple(int(c) for c in colour)
    return values if len(values) == 4 else (*values[:3], 255)


def path_texture(size: int = 256, seed: int = 0) -> ImageData:
    """A trodden path: packed pale earth with scattered gravel, small stones and dark specks."""
    base = _field(size, 5, seed, octaves=5)
    fine = _field(size, 40, seed + 1, octaves=2)
    rgb = _ramp(
        np.clip(0.65 * base + 0.35 * fine, 0.0, 1.0),
        [
            (0.0, (0.33, 0.27, 0.19)),
            (0.45, (0.45, 0.38, 0.28)),
            (0.8, (0.55, 0.48, 0.37)),
            (1.0, (0.62, 0.56, 0.45)),
        ],
    )
    gravel = _white(size, seed + 2)
    shade = _white(size, seed + 3)
    grit = (gravel > 0.9) * (0.35 + 0.4 * shade)
    rgb = _blend(rgb, (0.66, 0.63, 0.58), grit)
    pebbles = _field(size, 24, seed + 4, octaves=3)
    rim = _smoothstep(0.66, 0.7, pebbles) - _smoothstep(0.7, 0.74, pebbles)
    rgb = _blend(rgb, (0.26, 0.22, 0.16), rim * 0.45)
    rgb = _blend(rgb, (0.56, 0.53, 0.47), _smoothstep(0.7, 0.76, pebbles) * 0.55)
    return _image(_blend(rgb, (0.16, 0.12, 0.08), (gravel < 0.03) * 0.6), "path")
