import math

import numpy as np
import pytest

from engine.components import Transform
from engine.math.matrices import quat_from_axis_angle
from engine.math.transforms import compose_matrices
from engine.systems.transform import TransformSystem
from engine.testing import make_world, tick


def test_compose_matches_hand_built_matrix():
    q = quat_from_axis_angle((0, 1, 0), 90)
    m = compose_matrices(np.array([[1.0, 2, 3]]), q[None], np.array([[2.0, 2, 2]]))[0]
    # +X rotated 90 degrees about Y points to -Z; scale 2, then translate.
    np.testing.assert_allclose(m @ [1, 0, 0, 1], [1, 2, 1, 1], atol=1e-6)
    np.testing.assert_allclose(m @ [0, 0, 1, 1], [3, 2, 3, 1], atol=1e-6)


def test_parent_child_world_matrix():
    world = make_world()
    parent = world.create_entity(
        Transform(position=(10, 0, 0), rotation=quat_from_axis_angle((0, 1, 0), 90))
    )
    child = world.create_entity(Transform(position=(1, 0, 0), parent=parent))
    grandchild = world.create_entity(Transform(position=(0, 1, 0), parent=child))
    tick(world, TransformSystem())
    np.testing.assert_allclose(
        world.component(child, Transform).world_position, [10, 0, -1], atol=1e-6
    )
    np.testing.assert_allclose(
        world.component(grandchild, Transform).world_position, [10, 1, -1], atol=1e-6
    )


def test_only_changed_rows_and_their_children_recompute():
    world = make_world()
    system = TransformSystem()
    roots = [world.create_entity(Transform(position=(i, 0, 0))) for i in range(100)]
    child = world.create_entity(Transform(position=(0, 1, 0), parent=roots[3]))
    tick(world, system)
    assert system.last_updated == 101
    tick(world, system)
    assert system.last_updated == 0
    world.component(roots[3], Transform).position[2] = 5.0
    tick(world, system)
    assert system.last_updated == 2
    np.testing.assert_allclose(world.component(child, Transform).world_position, [3, 1, 5])


def test_reparenting_moves_child():
    world = make_world()
    a = world.create_entity(Transform(position=(5, 0, 0)))
    b = world.create_entity(Transform(position=(0, 0, 7)))
    c = world.create_entity(Transform(position=(1, 0, 0), parent=a))
    tick(world, TransformSystem())
    world.component(c, Transform).parent = b
    tick(world, TransformSystem())
    np.testing.assert_allclose(world.component(c, Transform).world_position, [1, 0, 7])


def test_parent_cycle_is_refused():
    world = make_world()
    a = world.create_entity(Transform())
    b = world.create_entity(Transform(parent=a))
    world.component(a, Transform).parent = b
    with pytest.raises(ValueError, match="cycle"):
        tick(world, TransformSystem())


def test_changed_tick_marks_moved_rows():
    world = make_world()
    es = [world.create_entity(Transform()) for _ in range(3)]
    tick(world, TransformSystem())
    store = world.transforms
    before = store.changed_tick.copy()
    world.component(es[1], Transform).rotation = quat_from_axis_angle((1, 0, 0), 30)
    tick(world, TransformSystem())
    rows = store.rows_of(es)
    assert store.changed_tick[rows[1]] > before[rows[1]]
    assert store.changed_tick[rows[0]] == before[rows[0]]
    angle = math.degrees(math.acos(world.component(es[1], Transform).world_matrix[1, 1]))
    assert angle == pytest.approx(30, abs=1e-3)


def test_making_deleting_or_reparenting_one_entity_recomputes_only_what_it_moves():
    """A one-shot (a footstep's sound) made and deleted must not mark a forest as moved:
    every batch would rebuild its instances and every shadow cascade redraw."""
    world = make_world()
    system = TransformSystem()
    trees = [world.create_entity(Transform(position=(i, 0, 0))) for i in range(50)]
    a = world.create_entity(Transform(position=(5, 0, 0)))
    b = world.create_entity(Transform(position=(0, 0, 7)))
    child = world.create_entity(Transform(position=(1, 0, 0), parent=a))
    grandchild = world.create_entity(Transform(position=(0, 1, 0), parent=child))
    tick(world, system)
    store = world.transforms
    still = store.changed_tick[store.rows_of(trees)].copy()
    one_shot = world.create_entity(Transform(position=(3, 0, 3)))
    tick(world, system)
    assert system.last_updated == 1
    world.delete_entity(one_shot)
    tick(world, system)
    assert system.last_updated == 0
    world.component(child, Transform).parent = b
    tick(world, system)
    assert system.last_updated == 2  # the child and its own child
    np.testing.assert_allclose(world.component(grandchild, Transform).world_position, [1, 1, 7])
    np.testing.assert_array_equal(store.changed_tick[store.rows_of(trees)], still)
    world.delete_entity(b)  # the child's parent gone: it stands at its local place again
    tick(world, system)
    np.testing.assert_allclose(world.component(grandchild, Transform).world_position, [1, 1, 0])
