"""The day/night curves: one time of day gives the sky blend, the sun, the light and the fog.

Everything here is a function of the hour alone (0-24), built from keyframes joined by
smoothstep, so every value is continuous (with a continuous slope) across the whole day and
the midnight wrap. Four palettes, one per cube map (night, dawn, day, dusk), hold the colours;
the fog colour is the blend of their horizon colours with the same weights the sky shader
uses, so distant terrain and the bottom of the sky are the same colour.

Conventions: +Y is up, +X east, -Z north. Palette colours are sRGB like every colour a scene
sets (decoded with ``engine.color.gamma_decode``, a 2.2 power, as ``shaders/color.glsl``);
light, disc and glow colours are linear, as the lighting shader uses them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.color import gamma_decode, gamma_encode

NIGHT, DAWN, DAY, DUSK = range(4)
MAP_NAMES: tuple[str, ...] = ("night", "dawn", "day", "dusk")
HOURS_PER_DAY = 24.0

# (hour, map): the sky shows one map at each key and blends the two around it in between.
MAP_KEYS: tuple[tuple[float, int], ...] = (
    (4.5, NIGHT),
    (6.0, DAWN),
    (7.5, DAY),
    (16.5, DAY),
    (18.0, DUSK),
    (19.5, NIGHT),
)

# The sun's daily circle: latitude tilts it towards the south, declination lifts it so the
# sun is already a few degrees up at 06:00 and still up at 18:00. The moon is opposite.
LATITUDE_DEG = 40.0
DECLINATION_DEG = 10.0
# sin(elevation) over which a body's light fades in above the horizon.
LIGHT_FADE = 0.08


@dataclass(frozen=True, slots=True)
class Palette:
    """The look of one time of day (one cube map)."""

    zenith: tuple[float, float, float]  # sRGB sky straight up
    horizon: tuple[float, float, float]  # sRGB sky at the horizon; the fog colour
    cloud_lit: tuple[float, float, float]  # sRGB thin, lit cloud
    cloud_shade: tuple[float, float, float]  # sRGB thick cloud
    stars: float  # 0-1 star brightness
    light: tuple[float, float, float]  # linear colour of the sun (or moon) light
    ambient: float  # ambient light level
    sun_disc: tuple[float, float, float]  # linear colour of the sun disc
    glow: tuple[float, float, float]  # linear colour of the halo around the sun


PALETTES: tuple[Palette, ...] = (
    Palette(  # night: dark blue, stars, a faint cold moonlight: dark, still readable
        zenith=(0.015, 0.025, 0.075),
        horizon=(0.09, 0.12, 0.22),
        cloud_lit=(0.13, 0.15, 0.23),
        cloud_shade=(0.05, 0.06, 0.11),
        stars=1.0,
        light=(0.10, 0.13, 0.22),
        ambient=0.05,
        sun_disc=(0.0, 0.0, 0.0),
        glow=(0.0, 0.0, 0.0),
    ),
    Palette(  # dawn: a pale blue top over a misty rose horizon, a cool pink-gold light
        zenith=(0.30, 0.42, 0.66),
        horizon=(0.86, 0.70, 0.68),
        cloud_lit=(1.0, 0.80, 0.74),
        cloud_shade=(0.50, 0.46, 0.60),
        stars=0.12,
        light=(1.0, 0.74, 0.60),
        ambient=0.12,
        sun_disc=(3.0, 1.9, 1.1),
        glow=(0.9, 0.45, 0.2),
    ),
    Palette(  # day: deep blue overhead, hazy near the ground, white clouds
        zenith=(0.25, 0.47, 0.84),
        horizon=(0.64, 0.76, 0.88),
        cloud_lit=(1.0, 1.0, 1.0),
        cloud_shade=(0.70, 0.75, 0.82),
        stars=0.0,
        light=(1.0, 0.95, 0.85),
        ambient=0.15,
        sun_disc=(4.0, 3.8, 3.4),
        glow=(0.5, 0.45, 0.35),
    ),
    Palette(  # dusk: orange and red low, violet high
        zenith=(0.19, 0.20, 0.42),
        horizon=(0.96, 0.50, 0.28),
        cloud_lit=(1.0, 0.56, 0.36),
        cloud_shade=(0.42, 0.28, 0.38),
        stars=0.2,
        light=(1.0, 0.50, 0.28),
        ambient=0.11,
        sun_disc=(3.0, 1.4, 0.6),
        glow=(1.0, 0.38, 0.12),
    ),
)
MOON_DISC = (0.80, 0.84, 0.92)  # linear


def smoothstep(edge0: float, edge1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((np.asarray(x, dtype=np.float64) - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def wrap_hours(hours: np.ndarray | float) -> np.ndarray:
    """Hours folded into [0, 24)."""
    return np.mod(np.asarray(hours, dtype=np.float64), HOURS_PER_DAY)


def blend_weights(hours: np.ndarray | float) -> np.ndarray:
    """Weight of each cube map (night, dawn, day, dusk) at ``hours``: shape (..., 4).

    The weights sum to one, at most two are non-zero, and they change smoothly, including
    across midnight.
    """
    h = wrap_hours(hours)
    key_hours = np.array([k[0] for k in MAP_KEYS])
    key_maps = np.array([k[1] for k in MAP_KEYS])
    # Segment i runs from key i to key i+1; the last wraps round to the first key + 24 h.
    ends = np.append(key_hours[1:], key_hours[0] + HOURS_PER_DAY)
    shifted = np.where(h < key_hours[0], h + HOURS_PER_DAY, h)
    segment = np.clip(np.searchsorted(key_hours, shifted, side="right") - 1, 0, len(MAP_KEYS) - 1)
    start, end = key_hours[segment], ends[segment]
    s = smoothstep(0.0, 1.0, (shifted - start) / (end - start))
    here = key_maps[segment].reshape(-1)
    there = key_maps[(segment + 1) % len(MAP_KEYS)].reshape(-1)
    rows = np.arange(here.size)
    weights = np.zeros((here.size, len(MAP_NAMES)))
    # Accumulate, so a hold between two keys of the same map gives that map a weight of 1.
    np.add.at(weights, (rows, here), 1.0 - s.reshape(-1))
    np.add.at(weights, (rows, there), s.reshape(-1))
    return weights.reshape(*h.shape, len(MAP_NAMES))


def _sun_basis() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    lat = math.radians(LATITUDE_DEG)
    east = np.array([1.0, 0.0, 0.0])
    meridian = np.array([0.0, math.cos(lat), math.sin(lat)])  # the equator's highest point
    pole = np.array([0.0, math.sin(lat), -math.cos(lat)])  # the celestial north pole
    return east, meridian, pole


def sun_direction(hours: np.ndarray | float) -> np.ndarray:
    """Unit vector from the ground towards the sun: (..., 3). East at dawn, south at noon."""
    angle = (wrap_hours(hours) - 12.0) / HOURS_PER_DAY * 2.0 * math.pi
    east, meridian, pole = _sun_basis()
    dec = math.radians(DECLINATION_DEG)
    circle = np.cos(angle)[..., None] * meridian - np.sin(angle)[..., None] * east
    return math.cos(dec) * circle + math.sin(dec) * pole


def moon_direction(hours: np.ndarray | float) -> np.ndarray:
    """Unit vector towards the (full) moon, opposite the sun: high in the south at midnight."""
    return -sun_direction(hours)


def _table(name: str) -> np.ndarray:
    return np.array([getattr(p, name) for p in PALETTES], dtype=np.float64)


@dataclass(frozen=True, slots=True)
class SkyState:
    """Everything the time of day decides, for one moment."""

    hours: float
    weights: np.ndarray  # (4,) cube map weights, night/dawn/day/dusk
    sun: np.ndarray  # (3,) towards the sun
    moon: np.ndarray  # (3,) towards the moon
    light_direction: np.ndarray  # (3,) where the light travels (DirectionalLight.direction)
    light_color: np.ndarray  # (3,) linear, already faded by the light's elevation
    ambient: float
    fog_color: tuple[float, float, float]  # sRGB: the blended horizon colour
    sun_disc: np.ndarray  # (3,) linear
    moon_disc: np.ndarray  # (3,) linear
    glow: np.ndarray  # (3,) linear


def light_fade(elevation_sin: np.ndarray | float) -> np.ndarray:
    """0 with the body on the horizon or below, 1 once it is LIGHT_FADE (sin) above."""
    return smoothstep(0.0, LIGHT_FADE, elevation_sin)


def sky_state(hours: float) -> SkyState:
    """Sun, moon, light, ambient, fog and sky blend at ``hours``, all from the same curves.

    The light comes from the sun while it is above the horizon and from the moon otherwise;
    each fades out as it reaches the horizon, so the switch happens at zero light and the
    lighting never jumps.
    """
    h = float(wrap_hours(hours))
    weights = blend_weights(h)
    sun, moon = sun_direction(h), moon_direction(h)
    from_sun = sun[1] >= 0.0
    source = sun if from_sun else moon
    fade = float(light_fade(source[1]))
    horizon = weights @ gamma_decode(_table("horizon"))
    return SkyState(
        hours=h,
        weights=weights,
        sun=sun,
        moon=moon,
        light_direction=-source,
        light_color=(weights @ _table("light")) * fade,
        ambient=float(weights @ _table("ambient")),
        fog_color=tuple(float(c) for c in gamma_encode(horizon)),
        sun_disc=(weights @ _table("sun_disc")) * float(smoothstep(-0.03, 0.02, sun[1])),
        moon_disc=np.array(MOON_DISC) * float(smoothstep(-0.03, 0.02, moon[1])),
        glow=(weights @ _table("glow")) * float(smoothstep(-0.1, 0.05, sun[1])),
    )
