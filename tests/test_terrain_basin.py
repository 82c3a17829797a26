"""Lake basins carved into procedural land (#21): a bowl of the asked depth at the asked
place, a dry shore all round above its water, and a WaterSurface sized to it."""

import numpy as np
import pytest

from engine.components import WaterSurface
from engine.terrain import HeightGenerator, carve_basin, height_at, terrain_from_function


@pytest.fixture
def hills():
    return HeightGenerator(seed=7, amplitude=10.0, scale=2.0)


def test_a_basin_is_a_bowl_of_its_depth_below_a_dry_shore(hills):
    lake = carve_basin(hills.grid, centre=(20.0, -30.0), radius=15.0, depth=4.0)
    land = terrain_from_function(lake, 161, 160.0, origin=(-80.0, -80.0))
    assert height_at(land, 20.0, -30.0) == pytest.approx(lake.shore - 4.0, abs=0.05)
    assert lake.shore == pytest.approx(float(hills.heights(20.0, -30.0)))
    assert lake.water_level == pytest.approx(lake.shore - 4.0 / 6.0)
    angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    for reach in (1.0, 1.1, 1.2):  # out past the water tile's corners (1.16 radii)
        x = 20.0 + reach * 15.0 * np.cos(angles)
        z = -30.0 + reach * 15.0 * np.sin(angles)
        assert np.all(height_at(land, x, z) > lake.water_level), reach
    # Deeper towards the middle, and wet there.
    inner = [height_at(land, 20.0 + r, -30.0) for r in (0.0, 5.0, 10.0)]
    assert inner[0] < inner[1] < inner[2] and inner[1] < lake.water_level
    # Far from the basin the land is the hills, untouched.
    assert height_at(land, -70.0, 70.0) == pytest.approx(float(hills.heights(-70.0, 70.0)))


def test_the_water_surface_is_sized_to_the_basin_and_its_corners_stay_on_dry_shore(hills):
    lake = carve_basin(hills.grid, centre=(-10.0, 5.0), radius=12.0, depth=3.0, freeboard=0.5)
    water = lake.water_surface(tint=(0.1, 0.2, 0.3))
    assert isinstance(water, WaterSurface)
    assert water.centre == (-10.0, 5.0) and water.height == pytest.approx(lake.shore - 0.5)
    assert water.tint == (0.1, 0.2, 0.3)
    assert 12.0 < water.size < 2 * 12.0
    land = terrain_from_function(lake, 129, 64.0, origin=(-42.0, -27.0))
    half = water.size / 2
    corners = [(-10.0 + sx * half, 5.0 + sz * half) for sx in (-1, 1) for sz in (-1, 1)]
    assert all(height_at(land, x, z) > water.height for x, z in corners)
    assert height_at(land, -10.0, 5.0) < water.height - 2.0  # and water over the middle


def test_basins_compose_and_bad_ones_are_refused(hills):
    one = carve_basin(hills.grid, (0.0, 0.0), 8.0, 2.0)
    two = carve_basin(one, (40.0, 0.0), 8.0, 3.0)
    xs = np.array([0.0, 40.0])
    h = two(xs, np.array([0.0]))
    assert h[0, 0] == pytest.approx(one.shore - 2.0) and h[0, 1] == pytest.approx(two.shore - 3.0)
    for kwargs, message in (
        ({"radius": 0.0}, "radius"),
        ({"depth": -1.0}, "depth"),
        ({"freeboard": 5.0}, "freeboard"),
        ({"centre": (np.nan, 0.0)}, "centre"),
    ):
        args = {"centre": (0.0, 0.0), "radius": 5.0, "depth": 2.0, **kwargs}
        with pytest.raises(ValueError, match=message):
            carve_basin(hills.grid, **args)
