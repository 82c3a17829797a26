"""Scattering on a terrain: the same seed gives the same places, and rules keep things off
steep ground, out of low ground and to (or away from) blend-map layers."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.mesh import ImageData, Material, Model
from engine.assets.shapes import box
from engine.components import MeshRenderer, Transform
from engine.components.terrain import Terrain
from engine.terrain import ScatterRule, blend_weights_at, height_at, scatter, scatter_entities
from engine.testing import make_world


def _cliff_and_lake() -> Terrain:
    """Flat west half at 0 m, a 45-degree cliff climbing east, a hollow in the south-west."""
    n, size = 65, 64.0
    xs = np.linspace(0.0, size, n)
    x, z = np.meshgrid(xs, xs)
    h = np.where(x < 32.0, 0.0, x - 32.0)
    h = h - 3.0 * np.exp(-(((x - 12) ** 2 + (z - 50) ** 2) / 30.0))
    pixels = np.zeros((64, 64, 4), dtype=np.uint8)
    pixels[:32, :, 1] = 255  # green in the northern half (small z: image top)
    return Terrain(h, size=size, blend_map=ImageData(pixels))


def test_the_same_seed_gives_the_same_places():
    t = _cliff_and_lake()
    a, b = scatter(t, 50, seed=4), scatter(t, 50, seed=4)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert len(a) == 50
    assert not np.allclose(scatter(t, 50, seed=5).positions, a.positions)


def test_places_stand_on_the_ground():
    t = _cliff_and_lake()
    places = scatter(t, 40, seed=1)
    np.testing.assert_allclose(
        places.positions[:, 1], height_at(t, places.positions[:, 0], places.positions[:, 2])
    )
    assert np.all(places.normals[:, 1] > 0)


def test_slope_and_height_rules():
    t = _cliff_and_lake()
    flat = scatter(t, 200, seed=2, rule=ScatterRule(max_slope=20.0))
    assert len(flat) == 200
    assert np.all(flat.positions[:, 0] <= 32.5)  # nothing on the 45-degree cliff
    steep = scatter(t, 100, seed=2, rule=ScatterRule(min_slope=40.0))
    assert np.all(steep.positions[:, 0] >= 31.5)
    dry = scatter(t, 200, seed=3, rule=ScatterRule(max_slope=20.0, min_height=-0.5))
    assert np.all(dry.positions[:, 1] >= -0.5)  # none in the hollow
    lake = np.hypot(dry.positions[:, 0] - 12, dry.positions[:, 2] - 50)
    assert lake.min() > 2.0


def test_blend_layer_rules():
    t = _cliff_and_lake()
    on_green = scatter(t, 100, seed=6, rule=ScatterRule(on=("green",)))
    assert np.all(
        blend_weights_at(t, on_green.positions[:, 0], on_green.positions[:, 2])[:, 2] >= 0.5
    )
    assert np.all(on_green.positions[:, 2] < 33.0)
    off_green = scatter(t, 100, seed=6, rule=ScatterRule(avoid=("green",)))
    assert np.all(off_green.positions[:, 2] > 31.0)
    where = scatter(t, 30, seed=7, rule=ScatterRule(where=lambda x, z: x < 10.0, margin=2.0))
    assert np.all((where.positions[:, 0] < 10.0) & (where.positions[:, 0] >= 2.0))


def test_an_impossible_rule_returns_fewer_places():
    t = _cliff_and_lake()
    assert len(scatter(t, 20, seed=1, rule=ScatterRule(min_height=1000.0))) == 0


def test_scatter_entities_creates_standing_instances():
    t = _cliff_and_lake()
    world = make_world()
    models = [Model.single(box(1, 1, 1), Material()), Model.single(box(1, 2, 1), Material())]
    entities = scatter_entities(
        world, t, models, 25, seed=3, rule=ScatterRule(max_slope=10), scale=(0.5, 2.0), sink=0.1
    )
    assert len(entities) == 25
    for entity in entities:
        tr = world.component(entity, Transform)
        x, y, z = tr.position
        assert 0.5 <= tr.scale[0] <= 2.0
        assert y == pytest.approx(height_at(t, x, z) - 0.1 * tr.scale[0], abs=1e-4)
        assert world.component(entity, MeshRenderer).model in models


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"max_slope": 95.0}, "slopes"),
        ({"min_slope": 30.0, "max_slope": 20.0}, "slopes"),
        ({"min_height": 5.0, "max_height": 1.0}, "min_height"),
        ({"on": ("purple",)}, "unknown blend layer"),
        ({"min_weight": 2.0}, "weights"),
        ({"margin": -1.0}, "margin"),
    ],
)
def test_bad_rules_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ScatterRule(**kwargs)


def test_bad_scatter_arguments_are_refused():
    t = _cliff_and_lake()
    with pytest.raises(ValueError, match="count"):
        scatter(t, -1)
    with pytest.raises(ValueError, match="margin"):
        scatter(t, 3, rule=ScatterRule(margin=40.0))
    with pytest.raises(ValueError, match="model"):
        scatter_entities(make_world(), t, [], 3)
