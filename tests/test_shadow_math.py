import numpy as np
import pytest

from engine.frame.queue import CameraView
from engine.math.matrices import look_at, perspective
from engine.systems.shadow import (
    ShadowSettings,
    cascade_splits,
    fit_sphere,
    light_rotation,
    plan_shadows,
)

SUN = np.array([-0.4, -1.0, -0.3])


def _camera(eye, target, aspect=16 / 9) -> CameraView:
    eye = np.asarray(eye, dtype=np.float32)
    return CameraView(
        view=look_at(eye, np.asarray(target, dtype=np.float32)),
        projection=perspective(60.0, aspect, 0.1, 500.0),
        position=eye,
        near=0.1,
        far=500.0,
    )


def _to_clip(matrix, points):
    h = np.hstack([points, np.ones((len(points), 1))]) @ matrix.T.astype(np.float64)
    return h[:, :3] / h[:, 3:]


def test_splits_run_from_near_to_distance_and_grow():
    splits = cascade_splits(0.1, 60.0, 3, 0.7)
    assert splits[0] == pytest.approx(0.1) and splits[-1] == pytest.approx(60.0)
    assert np.all(np.diff(splits) > 0)
    assert np.all(np.diff(np.diff(splits)) > 0)  # log-leaning: each slice deeper than the last
    np.testing.assert_allclose(cascade_splits(1, 9, 2, 0.0), [1, 5, 9])


def _view_points(cam: CameraView, count: int, rng) -> np.ndarray:
    """Random world points inside the camera's frustum, out to 100 m of view depth."""
    ndc = np.column_stack([rng.uniform(-1, 1, (count, 2)), np.ones(count)])
    inverse = np.linalg.inv(cam.view_projection.astype(np.float64))
    far = np.hstack([ndc, np.ones((count, 1))]) @ inverse.T
    far = far[:, :3] / far[:, 3:]
    eye = np.asarray(cam.position, np.float64)
    return eye + (far - eye) * rng.uniform(0.0, 100.0 / cam.far, (count, 1))


@pytest.mark.parametrize("seed", range(20))
def test_each_box_holds_every_point_its_cascade_is_picked_for(seed):
    rng = np.random.default_rng(seed)
    eye = rng.uniform(-50, 50, 3)
    cam = _camera(eye, eye + rng.normal(size=3), aspect=rng.uniform(0.5, 2.5))
    sun = rng.normal(size=3)
    sun[1] = -abs(sun[1]) - 0.1
    frame = plan_shadows(cam, sun, [], ShadowSettings(cascades=3, distance=80.0))
    points = _view_points(cam, 2000, rng)
    distance = np.linalg.norm(points - eye, axis=1)
    lower = 0.0
    for cascade in frame.cascades:  # receivers pick by distance from the eye
        picked = points[(distance > lower) & (distance <= cascade.far)]
        assert np.all(np.abs(_to_clip(cascade.view_projection, picked)) <= 1.0 + 1e-4)
        lower = cascade.far


def test_box_moves_in_whole_texels_as_the_camera_moves():
    rotation = light_rotation(SUN)
    origins = []
    for step in np.linspace(0.0, 3.0, 25):
        eye = np.array([step, 2.0, 0.3 * step])
        matrix, _ = fit_sphere(eye, 20.0, rotation, 1024, 16)
        # Where the world origin lands in the map, in texels: snapping keeps it on the grid.
        origin = _to_clip(matrix, np.zeros((1, 3)))[0, :2] * 512
        origins.append(origin)
    frac = np.abs(np.array(origins) - np.round(np.array(origins)))
    assert frac.max() < 1e-2


def test_turning_the_camera_in_place_keeps_every_box():
    from engine.systems.shadow import ShadowPlanner

    planner, settings = ShadowPlanner(), ShadowSettings(cascades=3)
    first = None
    for yaw in np.linspace(0, 2 * np.pi, 12):
        cam = _camera((0, 2, 0), (np.sin(yaw), 1.8, np.cos(yaw)))
        boxes = [c.view_projection for c in planner.plan(cam, SUN, [], settings).cascades]
        first = first or boxes
        assert all(np.array_equal(a, b) for a, b in zip(first, boxes, strict=True))


def test_plan_gives_one_box_per_cascade_and_none_at_night():
    cam = _camera((0, 2, 0), (0, 1, -10))
    settings = ShadowSettings(cascades=3, distance=50.0)
    frame = plan_shadows(cam, SUN, [], settings)
    assert [round(c.far, 3) for c in frame.cascades][-1] == 50.0
    assert len(frame.cascades) == 3
    assert frame.cascades[0].texel < frame.cascades[-1].texel  # near shadows are sharper
    assert plan_shadows(cam, np.array([0.0, 1.0, 0.0]), [], settings) is None
    assert plan_shadows(cam, SUN, [], ShadowSettings(enabled=False)) is None


@pytest.mark.parametrize(
    "kwargs",
    [
        {"cascades": 0},
        {"cascades": 5},
        {"map_size": 8},
        {"filter_taps": 3},
        {"vertex_distance": -1.0},
    ],
)
def test_bad_settings(kwargs):
    with pytest.raises(ValueError):
        ShadowSettings(**kwargs)


def test_planner_holds_the_sun_until_it_turns_a_texel():
    from engine.systems.shadow import ShadowPlanner

    cam = _camera((0, 2, 0), (0, 1, -10))
    planner, settings = ShadowPlanner(), ShadowSettings(cascades=1)
    first = planner.plan(cam, SUN, [], settings).cascades[0].view_projection
    tiny = SUN + np.array([1e-5, 0, 0])
    assert np.array_equal(planner.plan(cam, tiny, [], settings).cascades[0].view_projection, first)
    turned = SUN + np.array([0.05, 0, 0])
    assert not np.array_equal(
        planner.plan(cam, turned, [], settings).cascades[0].view_projection, first
    )


def test_boxes_are_held_while_the_slice_stays_inside():
    from engine.systems.shadow import ShadowPlanner

    planner, settings = ShadowPlanner(), ShadowSettings(cascades=2)
    changes = [0, 0]
    previous = None
    for step in range(40):
        cam = _camera((step * 0.05, 2, 0), (step * 0.05, 1, -10))  # walking 3 m/s at 60 Hz
        boxes = [c.view_projection for c in planner.plan(cam, SUN, [], settings).cascades]
        if previous is not None:
            for i in range(2):
                changes[i] += not np.array_equal(boxes[i], previous[i])
        previous = boxes
    assert 1 <= changes[0] <= 20  # the near box moves every few frames
    assert changes[1] <= 2  # the far one, with more slack, hardly ever


def test_near_cascade_draws_only_the_instances_near_the_camera():
    from engine.assets.shapes import box
    from engine.batching.instance_culling import InstanceCuller
    from engine.frame.queue import Batch
    from engine.systems.shadow import ShadowPlanner

    mesh = box(1, 1, 1)
    xs = np.arange(0, 200, 4.0)
    matrices = np.tile(np.eye(4, dtype=np.float32), (len(xs), 1, 1))
    matrices[:, 0, 3] = xs
    matrices[:, 2, 3] = -3.0
    batch = Batch(
        mesh, None, np.arange(len(xs)), np.eye(4), matrices=matrices, atlas=np.zeros(len(xs))
    )
    batch.centre, batch.radius, batch.version = np.array([100, 0, -3], np.float32), 101.0, 1
    cam = _camera((0, 2, 0), (0, 1, -10))
    culler = InstanceCuller()

    def cull(index, planes, batches):
        return culler.cull(index, planes, batches, np.zeros(3), 0.0, 0.0)

    frame = ShadowPlanner().plan(cam, SUN, [batch], ShadowSettings(cascades=2), cull)
    near, far = (sum(b.instance_count for b in c.casters) for c in frame.cascades)
    assert 0 < near < far < len(xs)  # each cascade draws what its box holds, not the batch


def test_far_box_ignores_turns_and_is_refitted_once_the_camera_leaves_it():
    from engine.systems.shadow import ShadowPlanner, box_holds

    planner, settings = ShadowPlanner(), ShadowSettings(cascades=2)
    held = planner.plan(_camera((0, 2, 0), (0, 1, -10)), SUN, [], settings).cascades[1]
    turned = planner.plan(_camera((0, 2, 0), (10, 1, 0)), SUN, [], settings).cascades[1]
    assert np.array_equal(turned.view_projection, held.view_projection)  # turning: held
    jumped_eye = np.array([30.0, 2.0, 0.0])
    jumped = planner.plan(_camera(jumped_eye, (30, 1, -10)), SUN, [], settings).cascades[1]
    assert not np.array_equal(jumped.view_projection, held.view_projection)
    assert box_holds(jumped.view_projection, jumped_eye, jumped.far, margin=0.0)
    assert not box_holds(held.view_projection, jumped_eye, jumped.far, margin=0.0)


def test_fade_ramp_runs_over_the_last_part_of_the_distance():
    from engine.render.passes.shadow import fade_ramp

    a, b = fade_ramp(60.0, 0.25)
    assert 45.0 * a + b == pytest.approx(0.0)
    assert 60.0 * a + b == pytest.approx(1.0)


def test_a_turning_sun_redraws_the_coarse_far_cascade_less_often():
    from engine.systems.shadow import ShadowPlanner, sun_step

    planner, settings = ShadowPlanner(), ShadowSettings(cascades=2)
    cam = _camera((0, 2, 0), (0, 1, -10))
    changes, previous = [0, 0], None
    for step in range(60):  # about 1.7 degrees of sun, high in the sky
        angle = np.radians(50.0 + step * 0.03)
        sun = np.array([np.cos(angle), -np.sin(angle), 0.2])
        boxes = [c.view_projection for c in planner.plan(cam, sun, [], settings).cascades]
        if previous is not None:
            for i in range(2):
                changes[i] += not np.array_equal(boxes[i], previous[i])
        previous = boxes
    assert changes[0] >= 2 * max(changes[1], 1)  # 3 cm texels against 13 cm
    high, low = np.array([0.0, -1.0, 0.0]), np.array([0.0, -0.1, 1.0]) / np.sqrt(1.01)
    assert sun_step(0.13, high, 1024) > sun_step(0.03, high, 1024)  # coarser texels: later
    assert sun_step(0.13, low, 1024) == pytest.approx(2.0 / 1024)  # a low sun: the floor


def test_receivers_pick_a_variant_by_distance_or_material():
    from engine.render.passes.shadow import Receivers

    pixel = {"SHADOW_CASCADES": 2, "SHADOW_TAPS": 1}
    vertex = pixel | {"SHADOW_VERTEX": 1}
    shadows = Receivers(pixel, vertex, reach=60.0, vertex_from=30.0)
    assert shadows.defines(-2.0) == shadows.defines(10.0) == pixel  # around and near the eye
    assert shadows.defines(10.0, vertex_shadows=True) == vertex
    assert shadows.defines(31.0) == vertex
    assert shadows.defines(60.0) == shadows.defines(60.0, vertex_shadows=True) == {}
    assert Receivers({}, {}).defines(-5.0) == {}  # no shadows: nothing receives
