"""Firelight: a PointLight whose intensity (and a little of its colour) flickers.

``FlickerLight`` (a component) sits next to a ``PointLight`` on an entity;
``engine.systems.flicker.FlickerSystem`` (a "game" stage system) rewrites the light every
step from the flicker's own clock, through :func:`flicker_signal` and :func:`flicker_light`.
The signal is two octaves of smooth 1D value noise (hashed lattice, engine.assets.noise)
plus a slow swell: it wanders like flames do, never repeats on a short period, and is the
same for the same seed and time on every run. Intensity stays within
``intensity * (1 -+ amount)``; when the fire dips, the colour leans redder by up to
``redden`` of its green and blue.
"""

from __future__ import annotations

import numpy as np

from engine.assets.noise import value_noise2
from engine.components.light import FlickerLight, PointLight
from engine.deprecation import moved

# (cycles a second, weight): a slow swell, the flames' licks and a fast crackle
_OCTAVES = ((0.7, 0.3), (3.1, 0.5), (8.3, 0.2))


def flicker_signal(
    time: float | np.ndarray, seed: int | np.ndarray = 0, speed: float | np.ndarray = 1.0
) -> np.ndarray:
    """The flicker in [-1, 1] at ``time`` seconds (scalar or array; ``seed`` and ``speed``
    broadcast against it, so many lights' flickers are one noise call: the noise's numpy
    overhead, not its arithmetic, is what a handful of lights costs)."""
    t = np.asarray(time, dtype=np.float64)
    seeds = np.asarray(seed, dtype=np.float64)
    speeds = np.asarray(speed, dtype=np.float64)
    count = len(_OCTAVES)
    frequency = np.array([f for f, _ in _OCTAVES])
    x = t[..., None] * frequency * speeds[..., None]
    row = seeds[..., None] * count + np.arange(count, dtype=np.float64)
    x, row = np.broadcast_arrays(x, row)
    noise = value_noise2(x, row, seed=9173)
    total = np.zeros(noise.shape[:-1])
    for k, (_, weight) in enumerate(_OCTAVES):
        total += weight * noise[..., k]
    return np.clip(total * 1.4, -1.0, 1.0)


def flicker_light(flicker: FlickerLight, light: PointLight, signal: float | None = None) -> None:
    """Set ``light`` from ``flicker`` at its present time (``signal``: its flicker there,
    where the caller worked it out with others')."""
    if signal is None:
        signal = float(flicker_signal(flicker.time, flicker.seed, flicker.speed))
    light.intensity = flicker.intensity * (1.0 + flicker.amount * signal)
    dip = flicker.redden * max(-signal, 0.0)
    r, g, b = flicker.color
    light.color = (r, g * (1.0 - dip), b * max(1.0 - 1.5 * dip, 0.0))


# Old names, for one release (each warns once).
__getattr__ = moved(__name__, {"FlickerSystem": "engine.systems.flicker:FlickerSystem"})
