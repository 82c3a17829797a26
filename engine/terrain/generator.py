"""Procedural terrain heights, the way the seed describes them (ThinMatrix-style noise).

1. An integer hash gives every lattice point (i, k) a value in [-1, 1), from the seed alone.
2. Smoothing: each point becomes its corners / 16 + sides / 8 + itself / 4 (weights sum to 1).
3. Between lattice points the smoothed values are blended by cosine interpolation.
4. Octaves: the lattice is stretched by a *frequency* (the number world coordinates are divided
   by; larger is smoother) and octaves are summed by weight. The seed's example, the default,
   is frequency 32 with weight 0.7, 16 with 0.2 and 8 with 0.1.
5. The sum is normalised, so ``amplitude`` is in metres whatever the octaves: it is divided
   by :func:`relief_spread` (2.5 standard deviations of the sum), so about 99 % of the land
   lies within ``base +- amplitude``.

``height = base + amplitude * sum(weight * interpolated(x / (scale * frequency), ...))
/ relief_spread(octaves)``.

What each parameter does to the heights:

- ``base``: the mean level. Over an area several times the largest hills' spacing the heights
  average to ``base``, as much above it as below. A smaller terrain sees only part of one
  hill or valley, so its own heights may lie mostly on one side of ``base``:
  :meth:`HeightGenerator.centred` gives the generator whose heights average to ``base`` over
  a given square (still one function of (x, z), so terrains built from it still meet).
- ``amplitude``: how far the land rises above and falls below ``base``, in metres. About 99 %
  of heights lie within ``base +- amplitude`` and over half within a third of it (the
  standard deviation is ``amplitude / 2.5``); the rarest peaks reach further, never past
  :attr:`HeightGenerator.max_offset`. Heights scale
  linearly with it (twice the amplitude, twice as high; 0 is flat at ``base``; negative
  turns hills into valleys).
- ``scale``: the horizontal stretch, in metres per lattice unit. Hills of an octave of
  frequency ``f`` are about ``scale * f`` metres apart (the default's largest, 32 m at scale
  1); doubling ``scale`` gives the same land twice as wide, not higher.
- ``octaves``: (frequency, weight) pairs. Each octave adds detail ``scale * frequency``
  metres across; the weights share out the amplitude between them (only their ratios count,
  since the sum is normalised): more weight on a high frequency is a rougher land.
- ``seed``: which land; the same seed gives the same heights everywhere, always.

The height is a pure function of (seed, x, z): the same point gives the same value whatever was
asked before it, so neighbouring terrains generated separately meet exactly at their edges.
:meth:`HeightGenerator.grid` evaluates a whole grid at once (each octave hashes only its small
lattice block, then blends along x and along z) and returns bit-for-bit what
:meth:`HeightGenerator.heights` returns point by point.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from engine.assets.noise import hash_floats

# Frequency (lattice stretch) and weight of each octave: the seed's example.
DEFAULT_OCTAVES: tuple[tuple[float, float], ...] = ((32.0, 0.7), (16.0, 0.2), (8.0, 0.1))
# The standard deviation of one octave (smoothed lattice noise, cosine-interpolated) over all
# points (measured: 0.2165 at lattice points, 0.1985 over every point), and how many of them
# ``amplitude`` stands for: 2.5 leaves about 1 % of the land beyond base +- amplitude.
OCTAVE_STD = 0.1985
SPREAD = 2.5
_OCTAVE_SEED_STEP = 10007


def lattice_noise(seed: int, i: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Hash noise in [-1, 1) at integer lattice points (i along x, k along z)."""
    return hash_floats(seed, i, k) * 2.0 - 1.0


def _smooth(n: np.ndarray, c: tuple[slice, slice]) -> np.ndarray:
    """Smoothing of a padded noise block ``n`` at the cells selected by shifting ``c``.

    Corners contribute least (1/16 each), sides more (1/8), the point itself most (1/4).
    """
    (lo_z, mid_z, hi_z), (lo_x, mid_x, hi_x) = c
    corners = (n[lo_z, lo_x] + n[lo_z, hi_x] + n[hi_z, lo_x] + n[hi_z, hi_x]) / 16.0
    sides = (n[mid_z, lo_x] + n[mid_z, hi_x] + n[lo_z, mid_x] + n[hi_z, mid_x]) / 8.0
    return corners + sides + n[mid_z, mid_x] / 4.0


def smooth_noise(seed: int, i: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Smoothed lattice noise at integer points (any shapes that broadcast)."""
    i = np.asarray(i, dtype=np.int64)
    k = np.asarray(k, dtype=np.int64)
    shape = np.broadcast_shapes(i.shape, k.shape)
    i, k = np.broadcast_to(i, shape).reshape(-1), np.broadcast_to(k, shape).reshape(-1)
    d = np.array([-1, 0, 1])
    block = lattice_noise(
        seed, i[None, None, :] + d[None, :, None], k[None, None, :] + d[:, None, None]
    )
    out = _smooth(block, ((0, 1, 2), (0, 1, 2)))
    return out.reshape(shape)


def smooth_block(seed: int, i0: int, k0: int, ni: int, nk: int) -> np.ndarray:
    """Smoothed noise for the lattice block i0..i0+ni-1 by k0..k0+nk-1, as (nk, ni).

    Hashes the (nk + 2) x (ni + 2) points once and smooths with array shifts; the values equal
    :func:`smooth_noise` at the same points exactly.
    """
    kk, ii = np.meshgrid(
        np.arange(k0 - 1, k0 + nk + 1), np.arange(i0 - 1, i0 + ni + 1), indexing="ij"
    )
    block = lattice_noise(seed, ii, kk)
    z = (slice(0, nk), slice(1, nk + 1), slice(2, nk + 2))
    x = (slice(0, ni), slice(1, ni + 1), slice(2, ni + 2))
    return _smooth(block, (z, x))


def cosine_weight(t: np.ndarray) -> np.ndarray:
    """The blend factor of cosine interpolation: 0 at t=0, 1 at t=1, flat at both ends."""
    return (1.0 - np.cos(np.asarray(t) * math.pi)) * 0.5


def cosine_interpolate(a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``a`` at t=0 to ``b`` at t=1 along half a cosine wave."""
    f = cosine_weight(t)
    return a * (1.0 - f) + b * f


def _mix(a: np.ndarray, b: np.ndarray, f: np.ndarray) -> np.ndarray:
    return a * (1.0 - f) + b * f


def _cells(coords: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Lattice indices of ``coords`` for points ``spacing`` apart, and the cosine weight of
    the way to the next one."""
    scaled = coords / spacing
    cell = np.floor(scaled)
    return cell.astype(np.int64), cosine_weight(scaled - cell)


def relief_spread(octaves: Sequence[tuple[float, float]]) -> float:
    """What the raw weighted sum of ``octaves`` spreads over: SPREAD standard deviations of
    it (the octaves are independent, so their deviations add in quadrature). A generator's
    heights are ``base + amplitude * sum / relief_spread(octaves)``."""
    return SPREAD * OCTAVE_STD * math.sqrt(sum(w * w for _, w in octaves))


@dataclass(frozen=True, slots=True)
class HeightGenerator:
    """Deterministic procedural heights for world (x, z); every parameter is configurable.

    ``amplitude`` metres above and below ``base`` hold about 99 % of the land; ``scale`` is
    the world distance of one lattice unit at frequency 1, so hills of an octave
    ``(frequency, weight)`` are about ``scale * frequency`` metres apart; the ``octaves``'
    weights share the amplitude out between them. The module's docstring says what each
    does to the heights. ``HeightGenerator(amplitude=10, scale=2)`` over 160 m: hills 64 m
    apart, within about -10..+10 m of 0.
    """

    seed: int = 0
    octaves: tuple[tuple[float, float], ...] = DEFAULT_OCTAVES
    amplitude: float = 10.0
    scale: float = 1.0
    base: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool):
            raise ValueError(f"seed must be an integer, got {self.seed!r}")
        octaves = tuple((float(f), float(w)) for f, w in _pairs(self.octaves))
        if not octaves:
            raise ValueError("octaves must hold at least one (frequency, weight) pair")
        for frequency, weight in octaves:
            if not (math.isfinite(frequency) and frequency > 0):
                raise ValueError(f"octave frequency must be positive and finite, got {frequency}")
            if not math.isfinite(weight):
                raise ValueError(f"octave weight must be finite, got {weight}")
        if not any(w for _, w in octaves):
            raise ValueError("at least one octave weight must be non-zero")
        object.__setattr__(self, "octaves", octaves)
        for name in ("amplitude", "base"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite, got {getattr(self, name)}")
        if not (math.isfinite(self.scale) and self.scale > 0):
            raise ValueError(f"scale must be positive and finite, got {self.scale}")

    @property
    def gain(self) -> float:
        """Metres per unit of the raw weighted octave sum: ``amplitude / relief_spread``."""
        return self.amplitude / relief_spread(self.octaves)

    @property
    def max_offset(self) -> float:
        """The farthest any height can lie from ``base`` (every lattice value at its extreme:
        2.7 amplitudes for the default octaves; real land stays well inside, within about 1.8).
        """
        return abs(self.gain) * sum(abs(w) for _, w in self.octaves)

    def centred(self, origin: tuple[float, float], size: float) -> HeightGenerator:
        """This generator with ``base`` shifted so that its heights over the ``size`` x
        ``size`` square at ``origin`` (x, z) average to this ``base``: a small terrain's
        relief centred on ``base``, as much land above it as below."""
        if not (math.isfinite(size) and size > 0):
            raise ValueError(f"size must be positive and finite, got {size}")
        samples = np.linspace(0.0, size, 65)
        mean = float(self.grid(origin[0] + samples, origin[1] + samples).mean())
        return dataclasses.replace(self, base=self.base - (mean - self.base))

    def _octave_seed(self, index: int) -> int:
        return int(self.seed) + index * _OCTAVE_SEED_STEP

    def heights(self, x: np.ndarray | float, z: np.ndarray | float) -> np.ndarray:
        """Heights at world points (arrays of any shapes that broadcast)."""
        xs, zs = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(z, np.float64))
        total = np.zeros(xs.shape)
        for index, (frequency, weight) in enumerate(self.octaves):
            (i, fx), (k, fz) = (_cells(c, self.scale * frequency) for c in (xs, zs))
            seed = self._octave_seed(index)
            row0 = _mix(smooth_noise(seed, i, k), smooth_noise(seed, i + 1, k), fx)
            row1 = _mix(smooth_noise(seed, i, k + 1), smooth_noise(seed, i + 1, k + 1), fx)
            total += weight * _mix(row0, row1, fz)
        return self.base + self.gain * total

    def grid(
        self, xs: Sequence[float] | np.ndarray, zs: Sequence[float] | np.ndarray
    ) -> np.ndarray:
        """Heights on the grid of x values ``xs`` by z values ``zs``, as (len(zs), len(xs))."""
        xs, zs = np.asarray(xs, np.float64).reshape(-1), np.asarray(zs, np.float64).reshape(-1)
        total = np.zeros((len(zs), len(xs)))
        if not len(xs) or not len(zs):
            return total
        for index, (frequency, weight) in enumerate(self.octaves):
            (i, fx), (k, fz) = (_cells(c, self.scale * frequency) for c in (xs, zs))
            i0, k0 = int(i.min()), int(k.min())
            table = smooth_block(
                self._octave_seed(index), i0, k0, int(i.max()) - i0 + 2, int(k.max()) - k0 + 2
            )
            ci, ck = i - i0, k - k0
            rows = _mix(table[:, ci], table[:, ci + 1], fx)  # (lattice rows, len(xs))
            total += weight * _mix(rows[ck], rows[ck + 1], fz[:, None])
        return self.base + self.gain * total


def _pairs(octaves: object) -> list[tuple[object, object]]:
    try:
        pairs = [tuple(o) for o in octaves]  # type: ignore[union-attr]
    except TypeError:
        raise ValueError(f"octaves must be (frequency, weight) pairs, got {octaves!r}") from None
    if any(len(p) != 2 for p in pairs):
        raise ValueError(f"octaves must be (frequency, weight) pairs, got {octaves!r}")
    return pairs
