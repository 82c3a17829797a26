"""Procedural terrain heights: deterministic per seed in any query order, smoothing and cosine
interpolation as the seed describes them (checked against hand-computed values), octaves
summed by weight, and clear errors for bad parameters."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.terrain.generator import (
    DEFAULT_OCTAVES,
    HeightGenerator,
    cosine_interpolate,
    cosine_weight,
    lattice_noise,
    smooth_block,
    smooth_noise,
)


def _grid(gen: HeightGenerator, n: int = 40, extent: float = 300.0):
    xs = np.linspace(-extent / 2, extent / 2 + 17.0, n)
    zs = np.linspace(-extent / 3, extent / 2, n + 3)
    return xs, zs, gen.grid(xs, zs)


def test_same_seed_gives_the_same_heights_in_any_query_order():
    gen = HeightGenerator(seed=7, amplitude=20.0, scale=2.0)
    xs, zs, grid = _grid(gen)
    x, z = np.meshgrid(xs, zs)
    # Point by point equals the whole-grid evaluation, bit for bit.
    np.testing.assert_array_equal(gen.heights(x, z), grid)
    order = np.random.default_rng(3).permutation(x.size)
    shuffled = gen.heights(x.ravel()[order], z.ravel()[order])
    np.testing.assert_array_equal(shuffled, grid.ravel()[order])
    # Asking again, one at a time, after other queries, changes nothing.
    for k in order[:25]:
        assert float(gen.heights(x.ravel()[k], z.ravel()[k])) == grid.ravel()[k]
    np.testing.assert_array_equal(
        HeightGenerator(seed=7, amplitude=20.0, scale=2.0).grid(xs, zs), grid
    )


def test_a_sub_grid_matches_the_full_grid():
    gen = HeightGenerator(seed=2)
    xs, zs, grid = _grid(gen)
    np.testing.assert_array_equal(gen.grid(xs[5:17], zs[9:30]), grid[9:30, 5:17])


def test_different_seeds_give_different_heights():
    a = _grid(HeightGenerator(seed=1))[2]
    b = _grid(HeightGenerator(seed=2))[2]
    assert np.mean(np.isclose(a, b)) < 0.01
    assert abs(np.corrcoef(a.ravel(), b.ravel())[0, 1]) < 0.5


def test_lattice_noise_is_an_integer_hash_in_minus_one_to_one():
    i, k = np.mgrid[-30:30, -30:30]
    values = lattice_noise(5, i, k)
    np.testing.assert_array_equal(values, lattice_noise(5, i, k))
    assert values.min() >= -1.0 and values.max() < 1.0
    assert abs(values.mean()) < 0.05


def test_smoothing_weighs_corners_least_sides_more_and_the_point_most():
    seed = 11
    for i, k in ((0, 0), (3, -2), (-7, 5)):

        def n(di, dk, i=i, k=k):
            return float(lattice_noise(seed, np.array(i + di), np.array(k + dk)))

        corners = (n(-1, -1) + n(1, -1) + n(-1, 1) + n(1, 1)) / 16
        sides = (n(-1, 0) + n(1, 0) + n(0, -1) + n(0, 1)) / 8
        centre = n(0, 0) / 4
        assert float(smooth_noise(seed, i, k)) == pytest.approx(corners + sides + centre, abs=1e-15)


def test_smoothing_a_block_equals_smoothing_each_point():
    block = smooth_block(4, -3, 2, ni=6, nk=5)
    k, i = np.mgrid[2:7, -3:3]
    np.testing.assert_array_equal(block, smooth_noise(4, i, k))


def test_cosine_interpolation_against_hand_values():
    assert cosine_interpolate(2.0, 6.0, 0.0) == 2.0
    assert cosine_interpolate(2.0, 6.0, 1.0) == pytest.approx(6.0)
    assert cosine_interpolate(2.0, 6.0, 0.5) == pytest.approx(4.0)
    # f = (1 - cos(pi / 4)) / 2 = 0.14644660940672627
    assert cosine_interpolate(2.0, 6.0, 0.25) == pytest.approx(2.0 + 4.0 * 0.14644660940672627)
    assert cosine_weight(0.75) == pytest.approx(1.0 - 0.14644660940672627)
    # Flat at both ends: the slope is zero at t = 0 and t = 1.
    assert cosine_weight(1e-4) < 1e-7 and 1.0 - cosine_weight(1.0 - 1e-4) < 1e-7


def test_one_octave_interpolates_the_smoothed_lattice_by_cosine():
    seed, frequency = 9, 4.0
    gen = HeightGenerator(seed=seed, octaves=((frequency, 1.0),), amplitude=1.0)
    # At lattice points (x = i * frequency) the height is the smoothed noise itself (times
    # the generator's gain, amplitude / relief_spread).
    for i, k in ((0, 0), (2, -1), (-3, 4)):
        x, z = i * frequency, k * frequency
        expected = gen.gain * float(smooth_noise(seed, i, k))
        assert float(gen.heights(x, z)) == pytest.approx(expected)
    # Inside the cell (1, 2)-(2, 3), a quarter across x and half across z.
    v1, v2 = (float(smooth_noise(seed, i, 2)) for i in (1, 2))
    v3, v4 = (float(smooth_noise(seed, i, 3)) for i in (1, 2))
    fx = (1 - math.cos(0.25 * math.pi)) / 2
    fz = 0.5
    i1, i2 = v1 * (1 - fx) + v2 * fx, v3 * (1 - fx) + v4 * fx
    expected = i1 * (1 - fz) + i2 * fz
    assert float(gen.heights(1.25 * frequency, 2.5 * frequency)) == pytest.approx(
        gen.gain * expected
    )


def test_octaves_are_summed_by_weight_with_the_seed_example_as_default():
    assert DEFAULT_OCTAVES == ((32.0, 0.7), (16.0, 0.2), (8.0, 0.1))
    gen = HeightGenerator(seed=3, amplitude=12.0, base=5.0)
    assert gen.octaves == DEFAULT_OCTAVES
    xs = np.linspace(-100, 100, 23)
    zs = np.linspace(-60, 90, 19)
    expected = np.zeros((len(zs), len(xs)))
    for index, (frequency, weight) in enumerate(DEFAULT_OCTAVES):
        single = HeightGenerator(seed=gen._octave_seed(index), octaves=((frequency, 1.0),))
        expected += weight * single.grid(xs, zs) / single.gain
    np.testing.assert_allclose(gen.grid(xs, zs), 5.0 + gen.gain * expected, atol=1e-12)
    assert np.abs(gen.grid(xs, zs) - 5.0).max() <= gen.max_offset


def test_low_frequencies_are_smoother_than_high_ones():
    xs = np.linspace(0, 256, 257)
    smooth = HeightGenerator(seed=1, octaves=((32.0, 1.0),)).grid(xs, xs)
    rough = HeightGenerator(seed=1, octaves=((4.0, 1.0),)).grid(xs, xs)
    assert np.abs(np.diff(smooth, axis=1)).mean() < np.abs(np.diff(rough, axis=1)).mean() / 3


def test_scale_stretches_the_land_without_changing_it():
    base = HeightGenerator(seed=4)
    stretched = HeightGenerator(seed=4, scale=2.5)
    xs = np.linspace(-40, 40, 17)
    np.testing.assert_allclose(stretched.grid(xs * 2.5, xs * 2.5), base.grid(xs, xs), atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"octaves": ()}, "at least one"),
        ({"octaves": ((0.0, 1.0),)}, "frequency"),
        ({"octaves": ((-8.0, 1.0),)}, "frequency"),
        ({"octaves": ((8.0, math.nan),)}, "weight"),
        ({"octaves": ((8.0, 1.0, 2.0),)}, "pairs"),
        ({"octaves": 5}, "pairs"),
        ({"octaves": ((8.0, 0.0), (4.0, 0.0))}, "non-zero"),
        ({"amplitude": math.inf}, "amplitude"),
        ({"scale": 0.0}, "scale"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_bad_parameters_are_refused_with_the_reason(kwargs, message):
    with pytest.raises(ValueError, match=message):
        HeightGenerator(**kwargs)


def _wide(gen: HeightGenerator, n: int = 801) -> np.ndarray:
    """Heights over a square ~200 times the largest hills' spacing, off the lattice."""
    xs = np.linspace(0.0, 200.0 * 32.0 * gen.scale * 1.0137, n) + 0.123
    return gen.grid(xs, xs)


@pytest.mark.parametrize("octaves", [DEFAULT_OCTAVES, ((8.0, 1.0),), ((20.0, 0.3), (5.0, 0.9))])
def test_amplitude_is_metres_above_and_below_base_whatever_the_octaves(octaves):
    """About 99 % of the land lies within base +- amplitude, half within a third of it, the
    mean is base, and nothing passes max_offset."""
    gen = HeightGenerator(seed=4, octaves=octaves, amplitude=10.0, base=3.0)
    h = _wide(gen) - 3.0
    assert abs(h.mean()) < 0.15
    assert 0.98 < np.mean(np.abs(h) <= 10.0) < 0.997
    assert 0.5 < np.mean(np.abs(h) <= 10.0 / 3.0) < 0.7
    assert h.std() == pytest.approx(10.0 / 2.5, rel=0.05)
    assert np.abs(h).max() <= gen.max_offset
    # As much land above base as below.
    assert np.quantile(h, 0.99) == pytest.approx(-np.quantile(h, 0.01), rel=0.05)


def test_amplitude_scales_heights_linearly_and_base_shifts_them():
    xs = np.linspace(-50, 50, 21)
    one = HeightGenerator(seed=6, amplitude=1.0).grid(xs, xs)
    np.testing.assert_allclose(HeightGenerator(seed=6, amplitude=7.0).grid(xs, xs), 7.0 * one)
    np.testing.assert_allclose(HeightGenerator(seed=6, amplitude=-2.0).grid(xs, xs), -2.0 * one)
    np.testing.assert_allclose(
        HeightGenerator(seed=6, amplitude=1.0, base=-4.0).grid(xs, xs), one - 4.0
    )
    assert np.all(HeightGenerator(seed=6, amplitude=0.0, base=2.5).grid(xs, xs) == 2.5)


def test_octave_weights_share_the_amplitude_only_by_their_ratio():
    xs = np.linspace(-90, 90, 31)
    a = HeightGenerator(seed=8, octaves=((16.0, 0.6), (4.0, 0.2)), amplitude=5.0)
    b = HeightGenerator(seed=8, octaves=((16.0, 3.0), (4.0, 1.0)), amplitude=5.0)
    np.testing.assert_allclose(a.grid(xs, xs), b.grid(xs, xs), atol=1e-9)


def test_scale_sets_how_far_apart_the_hills_are():
    """A hill's spacing is scale * frequency: heights decorrelate over that distance."""
    for scale in (1.0, 3.0):
        gen = HeightGenerator(seed=2, octaves=((10.0, 1.0),), scale=scale)
        xs = np.arange(0.0, 4000.0 * scale, 0.5 * scale) + 0.37
        h = gen.heights(xs, 0.37 * scale)
        lag = 20  # samples 0.5 * scale apart: one lattice spacing of 10 * scale
        near = np.corrcoef(h[:-2], h[2:])[0, 1]
        apart = np.corrcoef(h[: -2 * lag], h[2 * lag :])[0, 1]
        assert near > 0.95 and abs(apart) < 0.5


def test_centred_puts_a_small_terrains_relief_around_base():
    gen = HeightGenerator(amplitude=10.0, scale=2.0)  # over 160 m: mostly below 0
    xs = np.linspace(-80, 80, 129)
    assert gen.grid(xs, xs).mean() < -2.0
    centred = gen.centred((-80.0, -80.0), 160.0)
    h = centred.grid(xs, xs)
    assert abs(h.mean()) < 0.1 and h.min() < -3.0 and h.max() > 3.0
    assert centred.amplitude == gen.amplitude and centred.seed == gen.seed
