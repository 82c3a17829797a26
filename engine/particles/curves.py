"""Values over a particle's life: a few keys, evaluated for every particle in one pass.

A curve maps the fraction of life lived (0 at birth, 1 at death) to a value of C channels,
linear between keys and held beyond the first and last: size over life is one channel,
colour over life four (RGBA multipliers). ``np.interp`` per channel does all particles at
once, so an emitter of 100k particles pays a handful of numpy calls.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class Curve:
    """``times`` (K,) in [0, 1], increasing; ``values`` (K, C)."""

    times: tuple[float, ...]
    values: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=np.float64)
        values = np.asarray(self.values, dtype=np.float64)
        if times.ndim != 1 or len(times) == 0:
            raise ValueError(f"curve times must be a non-empty list, got {self.times!r}")
        if values.ndim != 2 or len(values) != len(times):
            raise ValueError(f"curve needs one value row per time, got {self.values!r}")
        if not (np.isfinite(times).all() and np.isfinite(values).all()):
            raise ValueError("curve times and values must be finite")
        if times[0] < 0.0 or times[-1] > 1.0 or np.any(np.diff(times) <= 0.0):
            raise ValueError(f"curve times must increase within [0, 1], got {self.times!r}")

    @classmethod
    def keys(cls, *pairs: tuple[float, float | Sequence[float]]) -> Curve:
        """``Curve.keys((0, 1.0), (1, 0.0))`` or with tuples of channels per key."""
        times = tuple(float(t) for t, _ in pairs)
        values = tuple(
            (float(v),) if np.isscalar(v) else tuple(float(c) for c in v) for _, v in pairs
        )
        return cls(times, values)

    @classmethod
    def constant(cls, *value: float) -> Curve:
        return cls((0.0,), (tuple(float(v) for v in value),))

    @property
    def channels(self) -> int:
        return len(self.values[0])

    def at(self, fraction: np.ndarray) -> np.ndarray:
        """Values (N, C) at life fractions (N,)."""
        fraction = np.asarray(fraction, dtype=np.float64)
        times = np.asarray(self.times)
        values = np.asarray(self.values)
        return np.stack([np.interp(fraction, times, values[:, c]) for c in range(self.channels)], 1)
