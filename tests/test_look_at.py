"""Transform.look_at (#21.4): a rotation that faces a point, which the camera's view follows
and a free-fly controller flies on from."""

import numpy as np
import pytest

import engine as ng
from engine.math.matrices import (
    forward_from_yaw_pitch,
    look_at,
    quat_from_matrix,
    quat_from_yaw_pitch,
    yaw_pitch_from_quat,
)
from engine.systems.view import camera_view
from engine.testing import make_world, tick


def _forward(rotation) -> np.ndarray:
    x, y, z, w = (float(v) for v in rotation)
    return -np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


@pytest.mark.parametrize("target", [(0, 0, 0), (5, -2, 1), (-3, 10, -4), (0.0, 1.0, 20.0)])
def test_look_at_points_minus_z_at_the_target_with_up_above(target):
    t = ng.Transform(position=(2.0, 3.0, 4.0))
    rotation = t.look_at(target)
    direction = np.subtract(target, (2.0, 3.0, 4.0))
    np.testing.assert_allclose(_forward(rotation), direction / np.linalg.norm(direction), atol=1e-5)
    assert np.linalg.norm(rotation) == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_array_equal(t.rotation, rotation)
    x, y, z, w = (float(v) for v in rotation)
    up = np.array([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)])
    assert up[1] > 0  # no roll: the entity's up leans to world up


def test_looking_straight_down_or_at_itself():
    t = ng.Transform(position=(0.0, 10.0, 0.0))
    np.testing.assert_allclose(_forward(t.look_at((0.0, 0.0, 0.0))), (0, -1, 0), atol=1e-6)
    with pytest.raises(ValueError, match="same place"):
        t.look_at((0.0, 10.0, 0.0))
    with pytest.raises(ValueError, match="up"):
        t.look_at((1.0, 0.0, 0.0), up=(0.0, 0.0, 0.0))


def test_the_cameras_view_is_the_look_at_view():
    world = make_world()
    eye, target = (4.0, 6.0, 9.0), (-1.0, 0.5, -2.0)
    cam = world.create_entity(ng.Transform(position=eye), ng.Camera())
    world.component(cam, ng.Transform).look_at(target)
    tick(world, ng.TransformSystem())
    np.testing.assert_allclose(camera_view(world).view, look_at(eye, target), atol=1e-5)


def test_a_free_fly_camera_flies_on_from_where_it_was_aimed():
    world = make_world()
    fly = ng.FreeFlyController(mouse_button=None)
    cam = world.create_entity(ng.Transform(position=(0.0, 5.0, 10.0)), ng.Camera(), fly)
    t = world.component(cam, ng.Transform)
    t.look_at((10.0, 5.0, 10.0))  # +X: yaw -90
    tick(world, ng.CameraSystem())
    assert fly.yaw == pytest.approx(-90.0, abs=1e-3) and fly.pitch == pytest.approx(0.0, abs=1e-3)
    assert _forward(t.rotation) == pytest.approx((1.0, 0.0, 0.0), abs=1e-5)
    # Aimed again mid-flight, the controller follows; walking forward goes that way.
    t.look_at((0.0, 0.0, 10.0))  # straight down
    world.resource(ng.Input).keys_down.add("w")
    tick(world, ng.CameraSystem(), dt=0.5)
    assert fly.pitch == pytest.approx(-89.0) and t.position[1] < 5.0 - 3.0
    # An unturned Transform leaves a controller's own angles alone.
    own = ng.FreeFlyController(yaw=30.0, pitch=-8.0)
    other = world.create_entity(ng.Transform(), ng.Camera(), own)
    world.resource(ng.Input).keys_down.clear()
    tick(world, ng.CameraSystem())
    assert (own.yaw, own.pitch) == (30.0, -8.0)
    np.testing.assert_allclose(
        world.component(other, ng.Transform).rotation, quat_from_yaw_pitch(30.0, -8.0), atol=1e-6
    )


@pytest.mark.parametrize(("yaw", "pitch"), [(0, 0), (45, -20), (-170, 60), (90, 5)])
def test_yaw_pitch_round_trip_through_a_quaternion(yaw, pitch):
    q = quat_from_yaw_pitch(yaw, pitch)
    back = yaw_pitch_from_quat(q)
    np.testing.assert_allclose(
        forward_from_yaw_pitch(*back), forward_from_yaw_pitch(yaw, pitch), atol=1e-5
    )


def test_a_rotation_matrix_gives_back_its_quaternion():
    rng = np.random.default_rng(5)
    for q in [*rng.normal(size=(40, 4)), (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0)]:
        q = np.asarray(q, float) / np.linalg.norm(q)
        x, y, z, w = q
        m = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
            ]
        )
        back = quat_from_matrix(m)
        assert abs(float(np.dot(back, q))) == pytest.approx(1.0, abs=1e-5)
