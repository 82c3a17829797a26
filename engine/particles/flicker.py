"""Firelight: a PointLight whose intensity (and a little of its colour) flickers.

``FlickerLight`` sits next to a ``PointLight`` on an entity; ``FlickerSystem`` (a "game"
stage system) rewrites the light every step from the flicker's own clock. The signal is two
octaves of smooth 1D value noise (hashed lattice, engine.assets.noise) plus a slow swell: it
wanders like flames do, never repeats on a short period, and is the same for the same seed
and time on every run. Intensity stays within ``intensity * (1 -+ amount)``; when the fire
dips, the colour leans redder by up to ``redden`` of its green and blue.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.noise import value_noise2
from engine.components.light import PointLight
from engine.systems.base import System
from engine.world import World

# (cycles a second, weight): a slow swell, the flames' licks and a fast crackle
_OCTAVES = ((0.7, 0.3), (3.1, 0.5), (8.3, 0.2))


@dataclass(slots=True)
class FlickerLight:
    """How the PointLight beside it flickers around ``intensity`` and ``color``."""

    intensity: float = 2.5
    color: tuple[float, float, float] = (1.0, 0.62, 0.3)
    amount: float = 0.25  # of intensity, either way
    speed: float = 1.0  # scales the flicker's frequencies
    redden: float = 0.15  # of green and blue lost at the deepest dip
    seed: int = 0
    time: float = 0.0  # seconds this flicker has run

    def __post_init__(self) -> None:
        if not 0.0 <= self.amount <= 1.0:
            raise ValueError(f"flicker amount must be within [0, 1], got {self.amount!r}")
        if self.intensity < 0.0 or self.speed < 0.0 or not 0.0 <= self.redden <= 1.0:
            raise ValueError("flicker intensity and speed must be >= 0, redden within [0, 1]")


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


class FlickerSystem(System):
    """Advances every FlickerLight's clock and rewrites its entity's PointLight."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        pairs = world.get_components(FlickerLight, PointLight)
        if not pairs:
            return
        for _, (flicker, _) in pairs:
            flicker.time += dt
        flickers = [flicker for _, (flicker, _) in pairs]
        signals = flicker_signal(
            np.array([f.time for f in flickers]),
            np.array([f.seed for f in flickers]),
            np.array([f.speed for f in flickers]),
        )
        for (_, (flicker, light)), signal in zip(pairs, signals.tolist(), strict=True):
            flicker_light(flicker, light, signal)
