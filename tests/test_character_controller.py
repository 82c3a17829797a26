"""CharacterController on fake worlds: keys and move() walk and turn it, gravity lands it,
and the colliders, ledges and water it meets stop, lift or turn it aside."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.components import Animator, Terrain, Transform, WaterSurface
from engine.components.character import CharacterController, ChaseCamera
from engine.components.collider import Collider
from engine.resources import Input
from engine.systems.character import CharacterSystem
from engine.systems.transform import TransformSystem
from engine.testing import make_world, tick
from game import character

STEP = 1 / 60


def _flat(world, height: float = 0.0) -> None:
    heights = np.full((33, 33), height, dtype=np.float32)
    world.create_entity(Terrain(heights=heights, size=64.0, origin=(-32.0, -32.0)))


def _walker(world, position=(0.0, 0.0, 0.0), **kwargs) -> tuple[int, CharacterController]:
    controller = CharacterController(**kwargs)
    return world.create_entity(Transform(position=position), controller), controller


def _walk(world, controller, direction, seconds: float, systems=None) -> None:
    systems = systems or [CharacterSystem(), TransformSystem()]
    scheduler = [*systems]
    for _ in range(round(seconds / STEP)):
        controller.move(direction)
        tick(world, scheduler, dt=STEP)


def _at(world, entity) -> np.ndarray:
    return world.component(entity, Transform).position.astype(np.float64)


def test_w_walks_the_way_it_faces_a_turns_it_left_and_shift_runs():
    world = make_world()
    _flat(world)
    entity, c = _walker(world, yaw=90.0)  # facing +X
    systems = [CharacterSystem()]
    world.resource(Input).keys_down.add("w")
    tick(world, systems, dt=0.1, steps=10)
    np.testing.assert_allclose(_at(world, entity), [1.4, 0.0, 0.0], atol=1e-4)
    assert c.speed == pytest.approx(1.4, rel=1e-3) and c.grounded
    world.resource(Input).keys_down.clear()
    world.resource(Input).keys_down.update({"a"})
    tick(world, systems, dt=0.25, steps=2)
    assert c.yaw == pytest.approx(90.0 + c.turn_speed * 0.5)  # a positive yaw: a left turn
    rotation = world.component(entity, Transform).rotation
    np.testing.assert_allclose(abs(rotation[1]), math.sin(math.radians(c.yaw) / 2), atol=1e-6)
    world.resource(Input).keys_down.update({"w", "left_shift"})
    world.resource(Input).keys_down.discard("a")
    before = _at(world, entity)
    tick(world, systems, dt=0.1, steps=10)
    yaw = math.radians(c.yaw)
    moved = _at(world, entity) - before
    np.testing.assert_allclose(moved, [3.5 * math.sin(yaw), 0, 3.5 * math.cos(yaw)], atol=1e-4)


def test_move_wins_over_the_keys_faces_its_way_and_lasts_one_step():
    world = make_world()
    _flat(world)
    entity, c = _walker(world)
    world.resource(Input).keys_down.add("w")  # would walk +Z
    c.move((-1.0, 0.0, 0.0))
    tick(world, CharacterSystem(), dt=0.5)
    np.testing.assert_allclose(_at(world, entity), [-0.7, 0.0, 0.0], atol=1e-5)
    assert c.yaw == pytest.approx(270.0) and c.intent is None
    c.keys = False  # the keys switched off and no move(): it stands
    tick(world, CharacterSystem(), dt=0.5)
    np.testing.assert_allclose(_at(world, entity), [-0.7, 0.0, 0.0], atol=1e-5)
    with pytest.raises(ValueError, match="direction"):
        c.move((1.0, float("nan")))


def test_gravity_brings_it_down_onto_the_terrain_and_off_a_terrain_it_keeps_its_height():
    world = make_world()
    _flat(world, 1.0)
    entity, c = _walker(world, position=(0.0, 3.0, 0.0))
    tick(world, CharacterSystem(), dt=STEP, steps=20)
    assert 1.0 < _at(world, entity)[1] < 3.0 and not c.grounded and c.fall_speed > 2.0
    tick(world, CharacterSystem(), dt=STEP, steps=60)
    assert _at(world, entity)[1] == pytest.approx(1.0) and c.grounded and c.fall_speed == 0.0
    away, _ = _walker(world, position=(100.0, 5.0, 0.0))
    tick(world, CharacterSystem(), dt=STEP, steps=30)
    assert _at(world, away)[1] == pytest.approx(5.0)


def test_stopped_at_a_tree_and_the_walk_gives_way_to_idle():
    hiker = character.build_character()
    world = make_world()
    _flat(world)
    tree = Collider("capsule", radius=0.35, height=8.0, center=(0.0, 4.0, 0.0))
    world.create_entity(Transform(position=(0.0, 0.0, 3.0)), tree)
    entity, c = _walker(world)
    world.add_component(entity, Animator(hiker.animations, "idle"))
    _walk(world, c, (0.0, 0.0, 1.0), 1.0)
    assert world.component(entity, Animator).current.name == "walk"
    _walk(world, c, (0.0, 0.0, 1.0), 3.0)
    np.testing.assert_allclose(_at(world, entity), [0.0, 0.0, 3.0 - 0.35 - 0.3], atol=1e-3)
    assert c.speed < 1e-3
    assert world.component(entity, Animator).current.name == "idle"


def test_slides_along_a_box_it_walks_into_at_an_angle():
    world = make_world()
    _flat(world)
    wall = Collider("box", size=(20.0, 2.0, 1.0), center=(0.0, 1.0, 0.0))
    world.create_entity(Transform(position=(0.0, 0.0, 2.0)), wall)  # its face at z = 1.5
    entity, c = _walker(world)
    direction = np.array([1.0, 0.0, 1.0]) / math.sqrt(2.0)
    _walk(world, c, direction, 4.0)
    x, _, z = _at(world, entity)
    assert z == pytest.approx(1.5 - 0.3, abs=1e-3)  # held at the wall
    assert x > 2.5  # and slid along it, not stopped dead
    assert c.speed == pytest.approx(1.4 / math.sqrt(2.0), rel=0.02)


def test_a_turned_box_pushes_out_along_its_own_face():
    world = make_world()
    _flat(world)
    turned = Transform(position=(0.0, 0.0, 3.0))
    turned.rotation = (0.0, math.sin(math.radians(22.5)), 0.0, math.cos(math.radians(22.5)))
    world.create_entity(turned, Collider("box", size=(4.0, 2.0, 1.0), center=(0.0, 1.0, 0.0)))
    entity, c = _walker(world)
    tick(world, TransformSystem())
    _walk(world, c, (0.0, 0.0, 1.0), 4.0)
    local = _at(world, entity) - (0.0, 0.0, 3.0)
    face_normal = np.array([-math.sin(math.radians(45.0)), 0.0, -math.cos(math.radians(45.0))])
    assert local @ face_normal == pytest.approx(0.5 + 0.3, abs=2e-3)  # on the box's face


def test_steps_up_a_small_ledge_but_not_a_high_one():
    world = make_world()
    _flat(world)
    low = Collider("box", size=(4.0, 0.25, 4.0), center=(0.0, 0.125, 0.0))
    world.create_entity(Transform(position=(0.0, 0.0, 4.0)), low)
    high = Collider("box", size=(4.0, 0.8, 4.0), center=(0.0, 0.4, 0.0))
    world.create_entity(Transform(position=(10.0, 0.0, 4.0)), high)
    on_low, c_low = _walker(world)
    at_high, c_high = _walker(world, position=(10.0, 0.0, 0.0))
    systems = [CharacterSystem(), TransformSystem()]
    for _ in range(round(3.0 / STEP)):
        c_low.move((0.0, 0.0, 1.0))
        c_high.move((0.0, 0.0, 1.0))
        tick(world, systems, dt=STEP)
    low_at, high_at = _at(world, on_low), _at(world, at_high)
    assert low_at[1] == pytest.approx(0.25, abs=1e-5) and low_at[2] > 3.0  # up and on it
    assert high_at[1] == pytest.approx(0.0) and high_at[2] == pytest.approx(1.7, abs=1e-3)
    for _ in range(round(4.0 / STEP)):  # walked off the far side: down to the ground again
        c_low.move((0.0, 0.0, 1.0))
        tick(world, systems, dt=STEP)
    assert _at(world, on_low)[1] == pytest.approx(0.0) and c_low.grounded


def test_stops_where_the_water_is_deeper_than_its_limit():
    world = make_world()
    heights = np.zeros((65, 65), dtype=np.float32)
    heights[:, 40:] = -np.linspace(0.0, 3.0, 25)[None, :]  # the bed falls away beyond x = 8
    world.create_entity(Terrain(heights=heights, size=64.0, origin=(-32.0, -32.0)))
    world.create_entity(WaterSurface(size=40.0, height=0.0, centre=(20.0, 0.0)))
    entity, c = _walker(world, max_water_depth=0.5)
    _walk(world, c, (1.0, 0.0, 0.0), 10.0)
    x, y, _ = _at(world, entity)
    depth = -y  # the water's surface is at 0
    assert 8.0 < x < 14.0 and 0.3 < depth <= 0.5 + 1e-6  # waded in, stopped at 0.5 m
    _walk(world, c, (1.0, 0.0, 1.0), 2.0)  # along the shore: it slides along the limit
    assert _at(world, entity)[2] > 1.0


@pytest.mark.parametrize(
    "make, words",
    [
        (lambda: CharacterController(walk_speed=float("nan")), "walk_speed"),
        (lambda: CharacterController(radius=0.0), "radius"),
        (lambda: CharacterController(step_height=-0.1), "step_height"),
        (lambda: CharacterController(yaw=float("inf")), "yaw"),
        (lambda: ChaseCamera(swing_rate=-1.0), "swing_rate"),
        (lambda: ChaseCamera(clearance=float("nan")), "clearance"),
    ],
)
def test_a_controller_or_camera_with_an_impossible_number_is_refused_by_name(make, words):
    with pytest.raises(ValueError, match=words):
        make()
