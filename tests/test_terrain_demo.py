"""The demo's land without GL: deterministic per seed, a dry basin below the lake level, a
blend map with dirt, rock and path where they belong, and everything standing on the ground,
with no trees on steep ground, on the path or in the basin."""

from __future__ import annotations

import json

import numpy as np
import pytest

from engine.cli import run_cli
from engine.components import Camera, ChaseCamera, MeshRenderer, Transform
from engine.components.terrain import Terrain
from engine.systems.transform import TransformSystem
from engine.terrain import blend_weights_at, height_at, slope_at
from engine.testing import FakeApp, tick
from game.scene import CLEARING_RADIUS, Population, build_scene
from game.terrain import PATH_POINTS, build_land


@pytest.fixture(scope="module")
def land():
    return build_land(seed=0, resolution=129)


def test_the_land_is_the_same_for_a_seed_and_differs_across_seeds(land):
    again = build_land(seed=0, resolution=129)
    np.testing.assert_array_equal(land.terrain.heights, again.terrain.heights)
    np.testing.assert_array_equal(land.terrain.blend_map.pixels, again.terrain.blend_map.pixels)
    other = build_land(seed=1, resolution=129)
    assert not np.allclose(other.terrain.heights, land.terrain.heights)


def test_the_basin_dips_below_the_lake_level_with_a_muddy_bed(land):
    t = land.terrain
    cx, cz = land.lake_centre
    assert height_at(t, cx, cz) < land.lake_level - 2.0
    shore = [
        height_at(t, cx + land.lake_radius * 1.5 * c, cz + land.lake_radius * 1.5 * s)
        for c, s in ((1, 0), (0, 1), (-1, 0), (0, -1))
    ]
    assert min(shore) > land.lake_level  # dry shore all round
    assert blend_weights_at(t, cx, cz)[1] > 0.8  # red: the lake bed


def test_the_blend_map_paints_the_path_and_rock_on_steep_ground(land):
    t = land.terrain
    for x, z in PATH_POINTS[1:5]:
        assert blend_weights_at(t, x, z)[3] > 0.5
    rng = np.random.default_rng(0)
    x, z = rng.uniform(-195, 195, (2, 4000))
    slope = slope_at(t, x, z)
    rock = blend_weights_at(t, x, z)[:, 2]
    assert (slope > 32).sum() > 50 and rock[slope > 32].mean() > 0.7
    assert rock[slope < 12].mean() < 0.05


def test_the_scene_stands_on_the_terrain():
    app = FakeApp()
    camera = build_scene(app, seed=0, terrain_size=129)
    world = app.world
    terrain = world.get_component(Terrain)[0][1]
    assert not any(type(s).__name__ == "TerrainFollowSystem" for s in app.systems)  # the App's
    assert world.has_component(camera, ChaseCamera)  # kept above the ground as it follows
    cam_pos = world.component(camera, Transform).position
    assert cam_pos[1] > height_at(terrain, cam_pos[0], cam_pos[2]) + 1.0
    trees, plants = 0, 0
    for _, (tr, renderer) in world.get_components(Transform, MeshRenderer):
        x, y, z = (float(v) for v in tr.position)
        ground = height_at(terrain, x, z)
        assert abs(y - ground) < 0.2, renderer.model.source  # stands on it (a small sink)
        plants += "<procedural" in renderer.model.source and "lamp" not in renderer.model.source
        if "tree" in renderer.model.source:
            trees += 1
            assert slope_at(terrain, x, z) <= 22.0 + 1e-6
            assert np.hypot(x, z) > CLEARING_RADIUS
            assert blend_weights_at(terrain, x, z)[3] < 0.3  # not on the path
            lake = np.hypot(x - (-17.0), z - (-36.0))
            assert lake > 15.0 * 1.25  # not in the basin
    pop = Population()
    assert trees == pop.pines + pop.broadleaves + pop.far_trees
    assert plants >= 5000  # the forest: trees, rocks, bushes and ferns
    tick(world, TransformSystem())
    assert world.get_components(Transform, Camera)


@pytest.mark.parametrize("value", ["1", "5000", "big"])
def test_demo_refuses_a_bad_terrain_size_in_one_line(value, capsys):
    from game.__main__ import main

    assert run_cli(main, "game", ["--headless", "--terrain-size", value]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("game: error:") and "--terrain-size" in err and "\n" not in err


def test_terrain_generation_benchmark_cli(tmp_path, capsys):
    from engine.terrain.bench import main

    out = tmp_path / "terrain.json"
    assert main(["--sizes", "17,33", "--repeats", "1", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())
    assert [r["size"] for r in rows] == [17, 33]
    assert all(r["heights_ms"] > 0 and r["chunks"] >= 1 for r in rows)
    assert "33x33" in capsys.readouterr().out
    assert run_cli(main, "terrain.bench", ["--sizes", "0"]) == 2
