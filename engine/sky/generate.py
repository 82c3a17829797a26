"""The project's own sky cube maps: night, dawn, day and dusk, generated from code.

Every texel is a function of its direction only (a gradient by elevation, clouds from fBm on
a cloud plane, stars from a 3D cell grid), so adjacent faces meet without seams by
construction. The noise fields are computed once and coloured four times with the palettes
of :mod:`engine.sky.cycle`, so the four maps share their clouds and stars and blending them
never makes anything pop. The sun and moon discs are not baked in: the sky shader draws
them from the light's direction, so they always sit where the light comes from.

Generating 256-pixel faces takes about half a second, so :func:`sky_cubemaps` keeps them in
a disk cache keyed by the generator version and every parameter.
"""

from __future__ import annotations

import logging
import sys

import numpy as np

import engine.sky.cycle as cycle
from engine.assets import noise
from engine.assets.cache import cached_arrays
from engine.assets.cubemap import CubeMapData
from engine.assets.noise import fbm2, hash_floats
from engine.color import gamma_decode, srgb_encode
from engine.sky.cycle import MAP_NAMES, PALETTES, Palette, smoothstep

log = logging.getLogger("engine")

# Editing these modules invalidates cached skies.
_SOURCES = (noise, cycle, sys.modules[__name__])
DEFAULT_FACE_SIZE = 256
CLOUD_SCALE = 1.5  # noise cells per unit of the cloud plane
CLOUD_OCTAVES = 5
STAR_CELLS = 64.0  # star grid cells per unit of direction
STAR_RADIUS = 0.3  # of a cell; stars stay inside their cell, so none is cut at a cell edge
STAR_DENSITY = 0.16  # chance that a cell holds a star


def face_vector(face: int, sc: np.ndarray, tc: np.ndarray) -> np.ndarray:
    """The (unnormalised) direction at face-plane coordinates ``sc, tc`` (-1..1) of ``face``.

    OpenGL's cube-map convention: s runs along a face's columns and t down its rows.
    Coordinates past +-1 continue the face's plane, onto the neighbouring faces.
    """
    one = np.ones_like(sc)
    axes = (
        (one, -tc, -sc),  # +X right
        (-one, -tc, sc),  # -X left
        (sc, one, tc),  # +Y top
        (sc, -one, -tc),  # -Y bottom
        (sc, -tc, one),  # +Z front
        (-sc, -tc, -one),  # -Z back
    )
    return np.stack(axes[face], axis=-1)


def face_directions(size: int) -> np.ndarray:
    """Unit direction of every texel centre: (6, size, size, 3), faces in FACE_NAMES order."""
    t = (np.arange(size, dtype=np.float64) + 0.5) / size * 2.0 - 1.0
    tc, sc = np.meshgrid(t, t, indexing="ij")  # tc by row, sc by column
    dirs = np.stack([face_vector(face, sc, tc) for face in range(6)])
    return dirs / np.linalg.norm(dirs, axis=-1, keepdims=True)


def direction_to_texel(dirs: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (face, row, column) that OpenGL samples for each direction in (..., 3)."""
    d = np.asarray(dirs, dtype=np.float64)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    major = np.where((ax >= ay) & (ax >= az), 0, np.where(ay >= az, 1, 2))
    face = np.where(
        major == 0, np.where(x > 0, 0, 1), np.where(major == 1, np.where(y > 0, 2, 3), 0)
    )
    face = np.where(major == 2, np.where(z > 0, 4, 5), face)
    sc_tc_ma = {
        0: (-z, -y, ax),
        1: (z, -y, ax),
        2: (x, z, ay),
        3: (x, -z, ay),
        4: (x, -y, az),
        5: (-x, -y, az),
    }
    sc = np.zeros_like(x)
    tc = np.zeros_like(x)
    for index, (s_val, t_val, ma) in sc_tc_ma.items():
        pick = face == index
        sc = np.where(pick, s_val / np.maximum(ma, 1e-12), sc)
        tc = np.where(pick, t_val / np.maximum(ma, 1e-12), tc)
    col = np.clip(((sc + 1.0) / 2.0 * size).astype(np.int64), 0, size - 1)
    row = np.clip(((tc + 1.0) / 2.0 * size).astype(np.int64), 0, size - 1)
    return face, row, col


def cloud_field(dirs: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(coverage, thickness) in 0-1 per direction (N, 3): fBm on a plane above the ground.

    Projecting onto a plane makes clouds shrink towards the horizon, as real ones do; they
    fade out below 5 degrees, where the sky shader's fog band takes over anyway.
    """
    y = dirs[:, 1]
    coverage = np.zeros(len(dirs))
    thickness = np.zeros(len(dirs))
    up = y > 0.0
    plane = dirs[up][:, [0, 2]] / (y[up, None] + 0.12) * CLOUD_SCALE
    noise = fbm2(plane[:, 0], plane[:, 1], octaves=CLOUD_OCTAVES, seed=seed)
    fade = smoothstep(0.0, 0.12, y[up])
    coverage[up] = smoothstep(-0.05, 0.3, noise) * fade
    thickness[up] = smoothstep(0.05, 0.5, noise)
    return coverage, thickness


def star_field(dirs: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(brightness 0-1, warmth 0-1) per direction (N, 3).

    Each grid cell may hold one star, a small ball kept inside the cell; a texel is lit by the
    ball of its own cell, so the field is continuous in direction and across face edges.
    """
    p = dirs * STAR_CELLS
    cell = np.floor(p).astype(np.int64)
    local = p - cell
    cx, cy, cz = cell[:, 0], cell[:, 1], cell[:, 2]
    seeds = [seed * 97 + k for k in range(6)]
    centre = np.stack([hash_floats(s, cx, cy, cz) for s in seeds[:3]], axis=1)
    centre = STAR_RADIUS + (1.0 - 2.0 * STAR_RADIUS) * centre
    present = hash_floats(seeds[3], cx, cy, cz) < STAR_DENSITY
    brightness = hash_floats(seeds[4], cx, cy, cz) ** 3
    dist2 = np.sum((local - centre) ** 2, axis=1) / STAR_RADIUS**2
    kernel = np.clip(1.0 - dist2, 0.0, 1.0) ** 2
    stars = np.where(present, (0.15 + 0.85 * brightness) * kernel, 0.0)
    stars *= smoothstep(0.0, 0.2, dirs[:, 1])
    return stars, hash_floats(seeds[5], cx, cy, cz)


def _linear(color: tuple[float, float, float]) -> np.ndarray:
    return gamma_decode(np.array(color))


def shade(
    palette: Palette,
    y: np.ndarray,
    clouds: tuple[np.ndarray, np.ndarray],
    stars: tuple[np.ndarray, np.ndarray],
) -> np.ndarray:
    """Linear RGB (N, 3) of one time of day from the shared fields."""
    horizon, zenith = _linear(palette.horizon), _linear(palette.zenith)
    rise = np.clip(y, 0.0, 1.0) ** 0.6
    color = horizon + (zenith - horizon) * rise[:, None]
    color *= (1.0 - 0.15 * smoothstep(0.0, 0.3, -y))[:, None]
    coverage, thickness = clouds
    brightness, warmth = stars
    if palette.stars > 0.0:
        tint = np.where(warmth[:, None] > 0.5, (1.0, 0.9, 0.75), (0.78, 0.86, 1.0))
        color += (brightness * palette.stars * (1.0 - coverage))[:, None] * tint
    cloud = (
        _linear(palette.cloud_lit)
        + (_linear(palette.cloud_shade) - _linear(palette.cloud_lit)) * (thickness[:, None])
    )
    alpha = (coverage * 0.92)[:, None]
    return color * (1.0 - alpha) + cloud * alpha


def encode_srgb8(linear: np.ndarray, dither: np.ndarray) -> np.ndarray:
    """Exact sRGB encoding (what the GPU's sRGB sampler decodes) to uint8, dithered."""
    srgb = srgb_encode(np.clip(linear, 0.0, 1.0))
    return np.clip(srgb * 255.0 + dither, 0.0, 255.0).astype(np.uint8)


def generate_sky_maps(size: int = DEFAULT_FACE_SIZE, seed: int = 0) -> tuple[CubeMapData, ...]:
    """The four cube maps (night, dawn, day, dusk) with ``size`` pixel faces."""
    if size < 4:
        raise ValueError(f"cube map faces must be at least 4 pixels, got {size}")
    dirs = face_directions(size).reshape(-1, 3)
    clouds = cloud_field(dirs, seed)
    stars = star_field(dirs, seed + 1)
    index = np.arange(len(dirs))
    dither = (hash_floats(seed + 2, index)[:, None] + hash_floats(seed + 3, index)[:, None]) - 1.0
    maps = []
    for name, palette in zip(MAP_NAMES, PALETTES, strict=True):
        rgb = encode_srgb8(shade(palette, dirs[:, 1], clouds, stars), dither)
        rgba = np.concatenate([rgb, np.full((len(rgb), 1), 255, np.uint8)], axis=1)
        maps.append(CubeMapData.from_array(rgba.reshape(6, size, size, 4), f"<sky:{name}>"))
    return tuple(maps)


def sky_cubemaps(
    size: int = DEFAULT_FACE_SIZE, seed: int = 0, cache: bool = True
) -> tuple[CubeMapData, ...]:
    """The four generated cube maps, read from the asset cache (engine.assets.cache) when an
    identical set is there."""

    def build() -> dict[str, np.ndarray]:
        maps = generate_sky_maps(size, seed)
        return {name: m.to_array() for name, m in zip(MAP_NAMES, maps, strict=True)}

    def valid(arrays: dict[str, np.ndarray]) -> bool:
        shape = (6, size, size, 4)
        return all(
            n in arrays and arrays[n].shape == shape and arrays[n].dtype == np.uint8
            for n in MAP_NAMES
        )

    arrays = cached_arrays(f"sky-{size}-{seed}", (size, seed), build, _SOURCES, valid, cache)
    return tuple(CubeMapData.from_array(arrays[n], f"<sky:{n}>") for n in MAP_NAMES)
