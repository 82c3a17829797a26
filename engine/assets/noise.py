"""Deterministic, seedable value noise and fBm over numpy arrays.

Lattice values come from an integer hash of (seed, cell) rather than a random generator, so
there is no global state: the same seed gives the same texture or mesh on every run and
machine. Wrapping the lattice coordinates (``period``, in cells) makes seamless textures.
Noise values lie in [-1, 1]; :func:`hash_floats` gives the raw lattice values in [0, 1).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

_PRIMES = (0x8DA6B343, 0xD8163841, 0xCB1AB31F)
_OCTAVE_SEED_STEP = 7919

Period = int | tuple[int, ...] | None


def _mix(h: np.ndarray) -> np.ndarray:
    """Avalanche a uint32 array so neighbouring inputs give unrelated outputs."""
    h = h ^ (h >> np.uint32(16))
    h = h * np.uint32(0x7FEB352D)
    h = h ^ (h >> np.uint32(15))
    h = h * np.uint32(0x846CA68B)
    return h ^ (h >> np.uint32(16))


def hash_floats(seed: int, *coords: np.ndarray) -> np.ndarray:
    """Uniform floats in [0, 1) per integer lattice point; the same inputs give the same outputs."""
    if len(coords) > len(_PRIMES):
        raise ValueError(f"at most {len(_PRIMES)} lattice coordinates, got {len(coords)}")
    shape = np.broadcast_shapes(*(np.shape(c) for c in coords))
    # Work on 1-D arrays: numpy wraps array overflow silently (as hashing wants) but warns
    # on 0-d scalars.
    h = np.full(int(np.prod(shape)), (int(seed) * 0x27D4EB2D + 0x165667B1) & 0xFFFFFFFF)
    h = h.astype(np.uint32)
    for c, prime in zip(coords, _PRIMES[: len(coords)], strict=True):
        lane = np.broadcast_to(np.asarray(c, dtype=np.int64), shape).reshape(-1) & 0xFFFFFFFF
        h = h + lane.astype(np.uint32) * np.uint32(prime)
    return (_mix(h).astype(np.float64) * (1.0 / 2.0**32)).reshape(shape)


def _fade(t: np.ndarray) -> np.ndarray:
    """Quintic smoothstep: zero slope and curvature at cell edges, so no grid creases show."""
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


def _periods(period: Period, dims: int) -> tuple[int, ...] | None:
    if period is None:
        return None
    values = (period,) * dims if isinstance(period, int) else tuple(period)
    if len(values) != dims or min(values) < 1:
        raise ValueError(f"period must be a positive int or {dims} positive ints, got {period!r}")
    return values


def _lattice_noise(
    coords: Sequence[np.ndarray], seed: int, periods: tuple[int, ...] | None
) -> np.ndarray:
    """Blend hashed corner values around each point along each axis in turn (any dimension)."""
    base = [np.floor(c) for c in coords]
    weights = [_fade(c - b) for c, b in zip(coords, base, strict=True)]
    cells = [b.astype(np.int64) for b in base]
    ends = [(c, c + 1) for c in cells]
    if periods is not None:
        ends = [(lo % p, hi % p) for (lo, hi), p in zip(ends, periods, strict=True)]
    corners = [
        hash_floats(seed, *(pair[o] for pair, o in zip(ends, corner, strict=True)))
        for corner in itertools.product((0, 1), repeat=len(coords))
    ]
    for w in reversed(weights):
        corners = [lo + (hi - lo) * w for lo, hi in zip(corners[0::2], corners[1::2], strict=True)]
    return corners[0] * 2.0 - 1.0


def _fbm(
    coords: Sequence[np.ndarray],
    octaves: int,
    seed: int,
    lacunarity: float,
    gain: float,
    periods: tuple[int, ...] | None,
) -> np.ndarray:
    """Sum octaves of lattice noise, each finer and fainter, normalised back to [-1, 1]."""
    if periods is not None and float(lacunarity) != int(lacunarity):
        raise ValueError("tileable fBm needs an integer lacunarity so every octave still wraps")
    total = np.zeros(np.broadcast_shapes(*(np.shape(c) for c in coords)))
    norm = 0.0
    for octave in range(octaves):
        freq = lacunarity**octave
        amp = gain**octave
        scaled = [c * freq for c in coords]
        octave_periods = None if periods is None else tuple(int(p * freq) for p in periods)
        total += amp * _lattice_noise(scaled, seed + octave * _OCTAVE_SEED_STEP, octave_periods)
        norm += amp
    return total / norm


def value_noise2(x: np.ndarray, y: np.ndarray, seed: int = 0, period: Period = None) -> np.ndarray:
    """Smooth 2D value noise at (x, y) in lattice-cell units; wraps every ``period`` cells."""
    xs, ys = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    return _lattice_noise([xs, ys], seed, _periods(period, 2))


def value_noise3(points: np.ndarray, seed: int = 0) -> np.ndarray:
    """Smooth 3D value noise at (N, 3) points, for displacing meshes without UV seams."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return _lattice_noise([pts[:, 0], pts[:, 1], pts[:, 2]], seed, None)


def fbm2(
    x: np.ndarray,
    y: np.ndarray,
    octaves: int = 4,
    seed: int = 0,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    period: Period = None,
) -> np.ndarray:
    """Fractal 2D noise (octaves of value noise); with ``period`` every octave tiles."""
    xs, ys = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    return _fbm([xs, ys], octaves, seed, lacunarity, gain, _periods(period, 2))


def fbm3(
    points: np.ndarray,
    octaves: int = 4,
    seed: int = 0,
    lacunarity: float = 2.0,
    gain: float = 0.5,
) -> np.ndarray:
    """Fractal 3D noise at (N, 3) points: lumpy crowns and rocks from a sphere's vertices."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return _fbm([pts[:, 0], pts[:, 1], pts[:, 2]], octaves, seed, lacunarity, gain, None)


def pixel_coords(size: int, cells: int | tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Pixel-centre coordinates of a square image in lattice cells: (x by column, y by row)."""
    cx, cy = (cells, cells) if isinstance(cells, int) else cells
    t = (np.arange(size, dtype=np.float64) + 0.5) / size
    return np.meshgrid(t * cx, t * cy)


def _axis_blend(size: int, cells: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per pixel along one axis: the two wrapped lattice cells either side and the fade weight."""
    t = (np.arange(size, dtype=np.float64) + 0.5) / size * cells
    lo = np.floor(t)
    return lo.astype(np.int64) % cells, (lo.astype(np.int64) + 1) % cells, _fade(t - lo)


def tileable_fbm(
    size: int,
    cells: int | tuple[int, int],
    octaves: int = 4,
    seed: int = 0,
    gain: float = 0.5,
) -> np.ndarray:
    """A (size, size) fBm image whose opposite edges join seamlessly; ``cells`` sets the scale.

    Equal to :func:`fbm2` at :func:`pixel_coords` with ``period=cells``, but value noise on a
    pixel grid is separable: each octave hashes only its small lattice, then blends it along x
    and along y, instead of hashing four corners per pixel. Fast enough for start-up textures.
    """
    cx, cy = (cells, cells) if isinstance(cells, int) else cells
    total = np.zeros((size, size))
    norm = 0.0
    for octave in range(octaves):
        px, py = cx * 2**octave, cy * 2**octave
        iy, ix = np.meshgrid(np.arange(py), np.arange(px), indexing="ij")
        table = hash_floats(seed + octave * _OCTAVE_SEED_STEP, ix, iy) * 2.0 - 1.0
        amp = gain**octave
        x0, x1, fx = _axis_blend(size, px)
        y0, y1, fy = _axis_blend(size, py)
        rows = table[:, x0] + (table[:, x1] - table[:, x0]) * fx  # (py, size)
        total += amp * (rows[y0] + (rows[y1] - rows[y0]) * fy[:, None])
        norm += amp
    return total / norm
