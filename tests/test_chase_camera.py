"""ChaseCamera on fake worlds: it swings in behind a walking character, waits while it stands,
and keeps out of the ground; and the collision benchmark's naive side does the same walk."""

from __future__ import annotations

import numpy as np
import pytest

from engine.components import Terrain, Transform
from engine.components.character import CharacterController, ChaseCamera
from engine.resources import Input
from engine.systems.character import CharacterSystem
from engine.systems.chase import ChaseCameraSystem
from engine.terrain import height_at
from engine.testing import make_world, tick


def _scene(heights: np.ndarray):
    world = make_world()
    terrain = Terrain(heights=heights, size=64.0, origin=(-32.0, -32.0))
    world.create_entity(terrain)
    controller = CharacterController(yaw=180.0)  # facing -Z
    walker = world.create_entity(Transform(), controller)
    chase = ChaseCamera(target=walker, distance=6.0, pitch=10.0, height=1.5)
    camera = world.create_entity(Transform(), chase)
    return world, terrain, controller, chase, camera


def test_it_swings_in_behind_a_walking_character_and_waits_while_it_stands():
    world, _, controller, chase, camera = _scene(np.zeros((33, 33), np.float32))
    systems = [CharacterSystem(), ChaseCameraSystem()]
    tick(world, systems, dt=0.1)
    position = world.component(camera, Transform).position
    assert position[2] > 5.0 and position[1] > 1.5  # behind (+Z) a character facing -Z
    keys = world.resource(Input).keys_down
    keys.add("d")  # turning on the spot: the camera waits
    tick(world, systems, dt=0.1, steps=5)
    assert chase.yaw == pytest.approx(0.0)
    keys.clear()
    keys.add("w")
    tick(world, systems, dt=0.1, steps=30)
    behind = (controller.yaw + 180.0) % 360.0
    assert abs((chase.yaw - behind + 180.0) % 360.0 - 180.0) < 2.0


def test_a_default_chase_camera_starts_behind_its_character_whichever_way_it_faces():
    for facing in (0.0, 90.0, 180.0):
        world = make_world()
        walker = world.create_entity(Transform(), CharacterController(yaw=facing))
        chase = ChaseCamera(target=walker, distance=6.0, pitch=10.0, height=1.5)
        camera = world.create_entity(Transform(), chase)
        tick(world, ChaseCameraSystem(), dt=0.1)
        x, _, z = world.component(camera, Transform).position
        heading = np.radians(facing)  # a character faces (sin yaw, 0, cos yaw)
        assert x * np.sin(heading) + z * np.cos(heading) < -5.0, facing  # at its back
        chase.yaw += 40.0  # the player looks round: the first step's placing is not redone
        tick(world, ChaseCameraSystem(), dt=0.1)
        assert chase.yaw == pytest.approx((facing + 180.0) % 360.0 + 40.0)


def test_it_never_goes_under_the_ground_between_it_and_the_character():
    heights = np.zeros((33, 33), np.float32)
    heights[18:21, :] = 4.0  # a ridge along x behind the character (z about 4 to 8)
    world, terrain, _, chase, camera = _scene(heights)
    tick(world, [CharacterSystem(), ChaseCameraSystem()], dt=0.1)
    x, y, z = world.component(camera, Transform).position
    assert z < 4.0  # pulled in, in front of the ridge
    assert y >= float(height_at(terrain, x, z)) + chase.clearance - 1e-5
    chase.pitch = -30.0  # looking up from below: the camera would be under the ground
    tick(world, ChaseCameraSystem(), dt=0.1)
    x, y, z = world.component(camera, Transform).position
    assert y >= float(height_at(terrain, x, z)) + chase.clearance - 1e-5


def test_the_collision_benchmarks_naive_side_walks_the_same_characters():
    from engine.bench.collision_ticks import NaiveCollision, engine_collision

    world, scheduler = engine_collision(300, field=60.0)  # crowded: they bump into things
    naive, free = NaiveCollision(300, field=60.0), NaiveCollision(300, field=60.0)
    free.statics = []  # the same walk through an empty field
    try:
        for _ in range(90):
            scheduler.step(world, 1 / 60)
            naive.tick(1 / 60)
            free.tick(1 / 60)
        walkers = sorted(world.get_component(CharacterController))
        fast = np.array([world.component(e, Transform).position[[0, 2]] for e, _ in walkers])
    finally:
        world.close()
    slow = np.array([m[:2] for m in naive.movers])
    assert len(fast) == 100
    np.testing.assert_allclose(fast, slow, atol=0.02)
    blocked = np.linalg.norm(slow - np.array([m[:2] for m in free.movers]), axis=1) > 0.05
    assert blocked.sum() >= 5  # some met a collider on the way
