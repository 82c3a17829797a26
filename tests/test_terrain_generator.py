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
    # At lattice points (x = i * frequency) the height is the smoothed noise itself.
    for i, k in ((0, 0), (2, -1), (-3, 4)):
        x, z = i * frequency, k * frequency
        assert float(gen.heights(x, z)) == pytest.approx(float(smooth_noise(seed, i, k)))
    # Inside the cell (1, 2)-(2, 3), a quarter across x and half across z.
    v1, v2 = (float(smooth_noise(seed, i, 2)) for i in (1, 2))
    v3, v4 = (float(smooth_noise(seed, i, 3)) for i in (1, 2))
    fx = (1 - math.cos(0.25 * math.pi)) / 2
    fz = 0.5
    i1, i2 = v1 * (1 - fx) + v2 * fx, v3 * (1 - fx) + v4 * fx
    expected = i1 * (1 - fz) + i2 * fz
    assert float(gen.heights(1.25 * frequency, 2.5 * frequency)) == pytest.approx(expected)


def test_octaves_are_summed_by_weight_with_the_seed_example_as_default():
    assert DEFAULT_OCTAVES == ((32.0, 0.7), (16.0, 0.2), (8.0, 0.1))
    gen = HeightGenerator(seed=3, amplitude=12.0, base=5.0)
    assert gen.octaves == DEFAULT_OCTAVES
    xs = np.linspace(-100, 100, 23)
    zs = np.linspace(-60, 90, 19)
    expected = np.zeros((len(zs), len(xs)))
    for index, (frequency, weight) in enumerate(DEFAULT_OCTAVES):
        single = HeightGenerator(seed=gen._octave_seed(index), octaves=((frequency, 1.0),))
        expected += weight * single.grid(xs, zs) / single.amplitude
    np.testing.assert_allclose(gen.grid(xs, zs), 5.0 + 12.0 * expected, atol=1e-12)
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
        ({"amplitude": math.inf}, "amplitude"),
        ({"scale": 0.0}, "scale"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_bad_parameters_are_refused_with_the_reason(kwargs, message):
    with pytest.raises(ValueError, match=message):
        HeightGenerator(**kwargs)
