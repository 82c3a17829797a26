"""Value noise and fBm: deterministic per seed, different across seeds, smooth, bounded, and
tileable variants that wrap exactly at their period."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets import noise


def _grid(n: int = 64, scale: float = 6.0) -> tuple[np.ndarray, np.ndarray]:
    return np.meshgrid(np.linspace(0.0, scale, n), np.linspace(0.0, scale * 0.7, n))


def test_hash_is_deterministic_uniform_and_seeded():
    y, x = np.mgrid[-50:50, -50:50]
    a = noise.hash_floats(3, x, y)
    np.testing.assert_array_equal(a, noise.hash_floats(3, x, y))
    assert a.min() >= 0.0 and a.max() < 1.0
    assert abs(a.mean() - 0.5) < 0.02 and abs(a.std() - 12**-0.5) < 0.02
    assert np.mean(a == noise.hash_floats(4, x, y)) < 0.01
    # Neighbours are unrelated: no correlation between a cell and the next.
    assert abs(np.corrcoef(a[:, :-1].ravel(), a[:, 1:].ravel())[0, 1]) < 0.05


def test_value_noise_hits_the_lattice_values_at_integer_points():
    x, y = np.array([3.0, -2.0, 7.0]), np.array([4.0, 5.0, -1.0])
    expected = noise.hash_floats(9, x.astype(int), y.astype(int)) * 2.0 - 1.0
    np.testing.assert_allclose(noise.value_noise2(x, y, seed=9), expected)


def test_value_noise_is_bounded_and_continuous():
    x, y = _grid(200, 8.0)
    v = noise.value_noise2(x, y, seed=1)
    assert v.min() >= -1.0 and v.max() <= 1.0 and v.std() > 0.1
    step = noise.value_noise2(x + 1e-4, y, seed=1)
    assert np.abs(step - v).max() < 1e-3


@pytest.mark.parametrize(
    "sample",
    [
        lambda seed: noise.fbm2(*_grid(), octaves=5, seed=seed),
        lambda seed: noise.fbm3(np.random.default_rng(0).uniform(-4, 4, (500, 3)), seed=seed),
        lambda seed: noise.tileable_fbm(64, 4, octaves=4, seed=seed),
    ],
    ids=["fbm2", "fbm3", "tileable_fbm"],
)
def test_fbm_is_deterministic_per_seed_and_differs_across_seeds(sample):
    a, b = sample(5), sample(5)
    np.testing.assert_array_equal(a, b)
    other = sample(6)
    assert np.abs(a - other).mean() > 0.05
    assert a.min() >= -1.0 and a.max() <= 1.0 and a.std() > 0.05


def test_fbm3_is_smooth_in_space():
    pts = np.random.default_rng(1).uniform(-3, 3, (200, 3))
    a = noise.fbm3(pts, octaves=4, seed=2)
    b = noise.fbm3(pts + np.array([1e-4, 0.0, 0.0]), octaves=4, seed=2)
    assert a.shape == (200,) and np.abs(a - b).max() < 1e-2
    assert noise.value_noise3(pts, seed=2).shape == (200,)


def test_periodic_noise_wraps_every_period_cells():
    x, y = _grid(50, 5.0)
    base = noise.fbm2(x, y, octaves=4, seed=3, period=(5, 3))
    np.testing.assert_allclose(noise.fbm2(x + 5.0, y, octaves=4, seed=3, period=(5, 3)), base)
    np.testing.assert_allclose(noise.fbm2(x, y - 6.0, octaves=4, seed=3, period=(5, 3)), base)
    plain = noise.fbm2(x + 5.0, y, octaves=4, seed=3)
    assert np.abs(plain - noise.fbm2(x, y, octaves=4, seed=3)).mean() > 0.05


def test_tileable_grid_matches_pointwise_fbm():
    x, y = noise.pixel_coords(64, (4, 2))
    direct = noise.fbm2(x, y, octaves=3, seed=8, period=(4, 2))
    np.testing.assert_allclose(
        noise.tileable_fbm(64, (4, 2), octaves=3, seed=8), direct, atol=1e-12
    )


def test_tileable_grid_continues_across_its_edges():
    size, cells = 64, 4
    img = noise.tileable_fbm(size, cells, octaves=4, seed=11)
    x, y = noise.pixel_coords(size, cells)
    pixel = cells / size
    # One pixel right of the last column is the first column; one row below the last row is
    # the first row.
    right = noise.fbm2(x[:, -1] + pixel, y[:, -1], octaves=4, seed=11, period=cells)
    below = noise.fbm2(x[-1], y[-1] + pixel, octaves=4, seed=11, period=cells)
    np.testing.assert_allclose(right, img[:, 0], atol=1e-12)
    np.testing.assert_allclose(below, img[0], atol=1e-12)
    # And the wrapped step is no larger than an ordinary step between neighbours.
    inner = np.abs(np.diff(img, axis=1)).mean()
    assert np.abs(img[:, 0] - img[:, -1]).mean() < 2.0 * inner


def test_bad_periods_are_rejected():
    with pytest.raises(ValueError, match="period"):
        noise.fbm2(np.zeros(3), np.zeros(3), period=(4, 0))
    with pytest.raises(ValueError, match="lacunarity"):
        noise.fbm2(np.zeros(3), np.zeros(3), lacunarity=2.5, period=4)
