import numpy as np
import pytest

from engine.components import MeshRenderer, Transform
from engine.resources import Input
from engine.testing import make_world
from engine.world import World


def test_worlds_are_isolated():
    a, b = make_world(), make_world()
    ea = a.create_entity(Transform(position=(1, 2, 3)))
    assert a.entity_exists(ea)
    assert not b.get_component(Transform)
    assert len(a.get_component(Transform)) == 1


def test_resources_by_type():
    world = make_world()
    world.resource(Input).keys_down.add("w")
    assert "w" in world.resource(Input).keys_down
    with pytest.raises(KeyError, match="no int resource"):
        World().resource(int)


def test_transform_values_survive_attach_and_detach():
    world = make_world()
    t = Transform(position=(1, 2, 3), scale=2.0)
    e = world.create_entity(t)
    assert t.position.tolist() == [1, 2, 3]
    t.position[0] += 4
    assert world.transforms.position[world.transforms.row_of(e)][0] == 5
    world.remove_component(e, Transform)
    assert t.position.tolist() == [5, 2, 3]
    assert t.scale.tolist() == [2, 2, 2]


def test_generation_counts_adds_and_removes():
    world = make_world()
    e = world.create_entity(Transform())
    g = world.generation(Transform)
    world.add_component(e, Transform())
    assert world.generation(Transform) > g
    world.delete_entity(e)
    assert len(world.transforms) == 0
    assert world.generation(MeshRenderer) == 0


def test_store_grows_and_reuses_rows():
    world = make_world()
    entities = [world.create_entity(Transform(position=(i, 0, 0))) for i in range(200)]
    assert len(world.transforms) == 200
    world.delete_entity(entities[5])
    e = world.create_entity(Transform(position=(-1, 0, 0)))
    world.transforms.update()
    assert world.component(e, Transform).world_position.tolist() == [-1, 0, 0]
    assert world.component(entities[150], Transform).world_position[0] == 150


def test_rows_of_matches_row_of():
    world = make_world()
    es = [world.create_entity(Transform()) for _ in range(5)]
    rows = world.transforms.rows_of(es)
    assert rows.tolist() == [world.transforms.row_of(e) for e in es]
    assert np.unique(rows).size == 5
