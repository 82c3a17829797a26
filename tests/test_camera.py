import numpy as np
import pytest

from engine.components import Camera, FreeFlyController, OrbitController, Transform
from engine.math.matrices import forward_from_yaw_pitch
from engine.resources import Input
from engine.systems.camera import CameraSystem
from engine.systems.transform import TransformSystem
from engine.testing import make_world, tick


def _forward(t: Transform) -> np.ndarray:
    return -t.world_matrix[:3, 2]


def test_free_fly_w_moves_forward_at_speed():
    world = make_world()
    cam = world.create_entity(Transform(), Camera(), FreeFlyController(speed=2.0))
    world.resource(Input).keys_down.add("w")
    tick(world, [CameraSystem(), TransformSystem()], dt=0.5, steps=2)
    np.testing.assert_allclose(world.component(cam, Transform).position, [0, 0, -2], atol=1e-5)


def test_free_fly_strafe_and_rise():
    world = make_world()
    cam = world.create_entity(Transform(), FreeFlyController(speed=1.0, yaw=90))
    world.resource(Input).keys_down.update({"d"})
    tick(world, CameraSystem(), dt=1.0)
    # Right is forward x up, whatever the yaw.
    forward = forward_from_yaw_pitch(90, 0)
    right = np.cross(forward, [0, 1, 0])
    np.testing.assert_allclose(world.component(cam, Transform).position, right, atol=1e-5)
    world.resource(Input).keys_down = {"space"}
    tick(world, CameraSystem(), dt=1.0)
    assert world.component(cam, Transform).position[1] == pytest.approx(1.0)


def test_mouse_look_turns_only_while_button_held():
    world = make_world()
    fly = FreeFlyController(sensitivity=1.0)
    world.create_entity(Transform(), fly)
    inp = world.resource(Input)
    inp.mouse_dx = 30
    tick(world, CameraSystem())
    assert fly.yaw == 0
    inp.mouse_buttons.add("left")
    inp.mouse_dx, inp.mouse_dy = 30, -200  # right and up (screen y counts down)
    tick(world, CameraSystem())
    assert fly.yaw == -30
    assert fly.pitch == pytest.approx(89.0)  # looks up, clamped, never flips over


def test_rotation_matches_yaw_pitch_direction():
    world = make_world()
    cam = world.create_entity(Transform(), FreeFlyController(yaw=40, pitch=-25))
    tick(world, [CameraSystem(), TransformSystem()])
    t = world.component(cam, Transform)
    np.testing.assert_allclose(_forward(t), forward_from_yaw_pitch(40, -25), atol=1e-5)


def test_orbit_follows_target_at_distance():
    world = make_world()
    target = world.create_entity(Transform(position=(5, 0, 5)))
    orbit = OrbitController(target=target, distance=4, height=1, pitch=30, yaw=10)
    cam = world.create_entity(Transform(), Camera(), orbit)
    systems = [CameraSystem(), TransformSystem()]
    tick(world, systems)
    t = world.component(cam, Transform)
    focus = np.array([5, 1, 5])
    assert np.linalg.norm(t.position - focus) == pytest.approx(4, abs=1e-4)
    to_focus = (focus - t.position) / 4
    np.testing.assert_allclose(_forward(t), to_focus, atol=1e-4)
    world.component(target, Transform).position = (9, 0, 5)
    tick(world, systems)
    assert np.linalg.norm(t.position - [9, 1, 5]) == pytest.approx(4, abs=1e-4)


def test_orbit_scroll_zooms_within_limits():
    world = make_world()
    orbit = OrbitController(distance=10, min_distance=2)
    world.create_entity(Transform(), orbit)
    world.resource(Input).scroll = 3
    tick(world, CameraSystem())
    assert orbit.distance < 10
    world.resource(Input).scroll = 500
    tick(world, CameraSystem())
    assert orbit.distance == 2
