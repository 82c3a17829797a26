"""The demo's player and hikers on a fake world: keys walk, run and turn the character (the
engine's CharacterController) and pick its clip, the chase camera swings in behind, the
camera switch hands the keys over, the campfire's trigger warms the player, and hikers keep
to their path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.components import (
    Animator,
    Camera,
    CharacterController,
    ChaseCamera,
    FreeFlyController,
    GuiNode,
    TextLabel,
    Transform,
)
from engine.resources import ActiveCamera, Input
from engine.systems.animation import AnimationSystem
from engine.systems.camera import CameraSystem
from engine.systems.character import CharacterSystem
from engine.systems.chase import ChaseCameraSystem
from engine.testing import FakeApp, tick
from game import character
from game.hikers import HikerSystem, add_hikers
from game.player import SWITCH_KEY, CameraSwitch, add_cameras, add_player
from game.warmth import WARM_TEXT, WarmthSystem, add_hearth


@pytest.fixture(scope="module")
def hiker():
    return character.build_character()


def _game(hiker):
    app = FakeApp()
    player = add_player(app, hiker, (0.0, 0.0, 0.0), 180.0, (1.25, 3.0))
    free = app.world.create_entity(Transform(position=(0, 5, 5)), Camera())
    follow = add_cameras(app, player, free, FreeFlyController(), Camera())
    systems = [*app.systems, AnimationSystem(), CameraSystem()]
    return app.world, player, free, follow, systems


def _hold(world, *keys: str) -> None:
    inp = world.resource(Input)
    inp.keys_down.clear()
    inp.keys_down.update(keys)


def test_w_walks_the_way_the_player_faces_and_plays_walk(hiker):
    world, player, _, _, systems = _game(hiker)
    animator = world.component(player, Animator)
    tick(world, systems, dt=0.1, steps=5)
    assert animator.current.name == "idle"
    _hold(world, "w")
    tick(world, systems, dt=0.1, steps=10)  # one second
    position = world.component(player, Transform).position
    np.testing.assert_allclose(position, [0.0, 0.0, -1.25], atol=1e-5)  # yaw 180 faces -Z
    assert animator.current.name == "walk" and animator.speed == 1.0
    _hold(world, "w", "left_shift")
    tick(world, systems, dt=0.1, steps=1)
    assert animator.current.name == "run" and animator.fade_from == 1  # fading from walk
    _hold(world)
    tick(world, systems, dt=0.1, steps=10)
    assert animator.current.name == "idle" and animator.fade_from is None


def test_a_and_d_turn_and_s_walks_back_playing_the_walk_backwards(hiker):
    world, player, _, _, systems = _game(hiker)
    controller = world.component(player, CharacterController)
    _hold(world, "a")
    tick(world, systems, dt=0.25, steps=2)
    assert controller.yaw == pytest.approx(180.0 + controller.turn_speed * 0.5)
    _hold(world, "s")
    before = world.component(player, Transform).position.copy()
    tick(world, systems, dt=0.25, steps=4)
    yaw = math.radians(controller.yaw)
    moved = world.component(player, Transform).position - before
    np.testing.assert_allclose(
        moved, -1.25 * np.array([math.sin(yaw), 0, math.cos(yaw)]), atol=1e-5
    )
    assert world.component(player, Animator).speed == -1.0


def test_the_camera_follows_behind_and_c_switches_to_the_free_camera(hiker):
    world, player, free, follow, systems = _game(hiker)
    assert world.resource(ActiveCamera).entity == follow
    assert not world.has_component(free, FreeFlyController)
    tick(world, systems, dt=0.1, steps=1)
    cam = world.component(follow, Transform).position
    assert cam[2] > 2.0 and cam[1] > 1.0  # behind (+Z) and above a player facing -Z
    _hold(world, "d")
    tick(world, systems, dt=0.1, steps=5)  # turned 70 degrees standing: the camera waits
    orbit = world.component(follow, ChaseCamera)
    assert orbit.yaw == pytest.approx(0.0)
    _hold(world, "w")
    tick(world, systems, dt=0.1, steps=20)
    behind = (world.component(player, CharacterController).yaw + 180.0) % 360.0
    assert abs((orbit.yaw - behind + 180.0) % 360.0 - 180.0) < 5.0  # walking, it swung in behind
    world.resource(Input).keys_pressed.add(SWITCH_KEY)
    _hold(world, "w")
    standing = world.component(player, Transform).position.copy()
    tick(world, systems, dt=0.1, steps=1)
    assert world.resource(ActiveCamera).entity == free
    assert world.has_component(free, FreeFlyController)
    np.testing.assert_allclose(world.component(player, Transform).position, standing)
    world.resource(Input).keys_pressed.clear()
    tick(world, systems, dt=0.1, steps=1)
    assert world.resource(ActiveCamera).entity == free  # one press, one switch
    world.resource(Input).keys_pressed.add(SWITCH_KEY)
    tick(world, [CameraSwitch(), CharacterSystem(), ChaseCameraSystem()], dt=0.1, steps=1)
    assert world.resource(ActiveCamera).entity == follow
    assert not world.has_component(free, FreeFlyController)
    assert world.component(player, CharacterController).keys


def test_the_campfires_trigger_warms_the_player_the_step_it_walks_in(hiker):
    app = FakeApp()
    player = add_player(app, hiker, (0.0, 0.0, 0.0), 90.0, (1.25, 3.0))  # facing +X
    add_hearth(app, (5.0, 0.0, 0.0))
    app.add_system(WarmthSystem())
    world = app.world
    _hold(world, "w")
    tick(world, app.systems, dt=0.1, steps=10)  # 1.25 m: still out in the cold
    assert not [e for e, label in world.get_component(TextLabel) if label.text == WARM_TEXT]
    tick(world, app.systems, dt=0.1, steps=10)  # 2.5 m: within the fire's reach
    ((label, _),) = [(e, t) for e, t in world.get_component(TextLabel) if t.text == WARM_TEXT]
    assert world.component(label, GuiNode).visible
    tick(world, app.systems, dt=0.1, steps=60)  # walked on, past the fire
    assert world.component(player, Transform).position[0] > 8.3
    assert not world.component(label, GuiNode).visible


def test_hikers_walk_their_path_there_and_back(hiker):
    app = FakeApp()
    path = np.array([(0.0, 0.0), (0.0, 10.0)])
    (entity,) = add_hikers(app, hiker, path, [2.0], 1.0, lambda x, z: 0.5)
    world = app.world
    assert world.component(entity, Transform).position[1] == pytest.approx(0.5)
    systems = [HikerSystem(), AnimationSystem()]
    tick(world, systems, dt=0.5, steps=6)  # 3 m on: 5 m along
    t = world.component(entity, Transform)
    assert t.position[2] == pytest.approx(5.0, abs=0.05)
    tick(world, systems, dt=0.5, steps=14)  # past the end and 2 m back
    assert t.position[2] == pytest.approx(8.0, abs=0.05)
    assert abs(t.rotation[1]) == pytest.approx(1.0, abs=1e-3)  # turned about: facing -Z
    assert world.component(entity, Animator).current.name == "walk"
