"""Wind: one field over the world that smoke, leaves, grass and trees all read.

The field is a steady wind (``direction``, ``strength``) whose strength is modulated by gusts:
a smooth pattern of sines that travels downwind at the wind's speed, so a gust is seen
crossing a meadow and reaching the trees. :meth:`Wind.at` evaluates it in numpy; the shader
include ``shaders/wind.glsl`` evaluates the same formula from the uniforms
:meth:`Wind.uniforms` gives, so what the CPU moves (particles) and what the GPU bends
(vegetation, grass) agree at the same place and time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Wave numbers (radians per metre, over gust_scale) of the gust pattern's two crossing terms;
# the same numbers are in shaders/wind.glsl. Two sines, not more: on a CPU rasteriser the
# vertex stage runs on the main thread, and every swaying vertex evaluates them.
_ALONG = (1.0, 2.3)
_ACROSS = (0.7, 1.9)
_WEIGHTS = (0.6, 0.4)


@dataclass(slots=True)
class Wind:
    """The world's wind, a resource. ``direction`` is where it blows to, an (x, z) vector
    (normalised on use); ``strength`` is its mean speed in m/s (0: calm, nothing sways);
    ``gustiness`` in [0, 1] is how far gusts raise and drop it about the mean (0: steady,
    1: from calm to twice the mean); ``gust_scale`` is the gusts' size in metres.

    Weather changes it by setting ``strength`` (the weather's multiplier times a base).
    """

    direction: tuple[float, float] = (1.0, 0.3)
    strength: float = 3.0
    gustiness: float = 0.5
    gust_scale: float = 18.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.strength) and self.strength >= 0.0):
            raise ValueError(f"wind strength must be a finite number >= 0, got {self.strength}")
        if not 0.0 <= self.gustiness <= 1.0:
            raise ValueError(f"wind gustiness must be in [0, 1], got {self.gustiness}")
        if not (math.isfinite(self.gust_scale) and self.gust_scale > 0.0):
            raise ValueError(f"wind gust_scale must be > 0, got {self.gust_scale}")
        if math.hypot(*self.direction) == 0.0:
            raise ValueError("wind direction must not be the zero vector")

    @property
    def unit(self) -> tuple[float, float]:
        """``direction`` as a unit (x, z) vector."""
        x, z = (float(v) for v in self.direction)
        length = math.hypot(x, z)
        return (x / length, z / length)

    def gust(self, xz: np.ndarray, time: float) -> np.ndarray:
        """The gust factor at each of ``xz`` (N, 2) at ``time`` seconds: mean 1, in
        [1 - gustiness, 1 + gustiness]; its pattern moves downwind at ``strength`` m/s."""
        xz = np.asarray(xz, dtype=np.float64).reshape(-1, 2)
        dx, dz = self.unit
        along = (xz[:, 0] * dx + xz[:, 1] * dz - self.strength * time) / self.gust_scale
        across = (xz[:, 1] * dx - xz[:, 0] * dz) / self.gust_scale
        wave = _WEIGHTS[0] * np.sin(_ALONG[0] * along + _ACROSS[0] * across)
        wave += _WEIGHTS[1] * np.sin(_ALONG[1] * along - _ACROSS[1] * across)
        return 1.0 + self.gustiness * wave

    def at(self, xz: np.ndarray, time: float) -> np.ndarray:
        """The wind's velocity (N, 2) in m/s, (x, z), at each of ``xz`` (N, 2) at ``time``."""
        speed = self.strength * self.gust(xz, time)
        return np.stack([speed * self.unit[0], speed * self.unit[1]], axis=1)

    def uniforms(self, time: float) -> tuple[tuple[str, tuple[float, ...]], ...]:
        """What ``shaders/wind.glsl`` reads: direction, (strength, gustiness, gust scale),
        and the time the field is at."""
        return (
            ("u_wind_direction", self.unit),
            ("u_wind", (float(self.strength), float(self.gustiness), float(self.gust_scale))),
            ("u_wind_time", (float(time),)),
        )
