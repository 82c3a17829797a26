import math

import numpy as np

from engine.components import (
    Camera,
    DirectionalLight,
    MeshRenderer,
    PointLight,
    Transform,
)
from engine.extraction import default_extraction
from engine.frame.queue import MAX_POINT_LIGHTS
from engine.resources import ActiveCamera
from engine.systems.batches import BatchSystem
from engine.systems.transform import TransformSystem
from engine.systems.view import ViewSystem
from engine.testing import extract, make_world, tick
from tests.helpers import triangle_model


def _scene(count=10, spacing=2.0):
    world = make_world()
    model = triangle_model()
    entities = [
        world.create_entity(Transform(position=(i * spacing, 0, -10)), MeshRenderer(model))
        for i in range(count)
    ]
    cam = world.create_entity(Transform(position=(0, 0, 0)), Camera(far=1000))
    world.resource(ActiveCamera).entity = cam
    tick(world, TransformSystem())
    return world, model, entities, cam


def test_shared_model_is_one_instanced_batch():
    world, _, _, _ = _scene(10)
    queue = extract(world)
    assert queue.draw_calls == 1
    assert queue.batches[0].instance_count == 10
    assert queue.triangles == 10


def test_static_batch_keeps_its_version_until_a_member_moves():
    world, _, entities, _ = _scene(10)
    system = default_extraction()
    batch = extract(world, system).batches[0]
    version = batch.version
    tick(world, TransformSystem())
    again = extract(world, system).batches[0]
    assert again is batch and again.version == version
    world.component(entities[4], Transform).position[1] = 3.0
    tick(world, TransformSystem())
    moved = extract(world, system).batches[0]
    assert moved is batch and moved.version == version + 1
    assert moved.matrices[4, 1, 3] == 3.0


def test_removing_a_member_rebuilds_the_batch():
    world, _, entities, _ = _scene(10)
    system = default_extraction()
    first = extract(world, system).batches[0]
    world.delete_entity(entities[0])
    tick(world, TransformSystem())
    second = extract(world, system).batches[0]
    assert second is not first
    assert second.instance_count == 9
    assert first.id not in extract(world, system).live_batch_ids


def test_batches_behind_the_camera_are_culled():
    world, model, _, _ = _scene(3)
    world.create_entity(Transform(position=(0, 0, 50)), MeshRenderer(model))  # behind
    tick(world, TransformSystem())
    queue = extract(world, [ViewSystem(), BatchSystem(cell_size=8)])
    assert queue.culled_batches == 1
    assert all(b.centre[2] < 0 for b in queue.batches)


def test_different_models_make_different_batches_and_cells_split_far_groups():
    world, _, _, _ = _scene(4)
    other = triangle_model()
    world.create_entity(Transform(position=(0, 1, -10)), MeshRenderer(other))
    tick(world, TransformSystem())
    assert extract(world).draw_calls == 2
    cells = BatchSystem(cell_size=2.0)
    queue = extract(world, [ViewSystem(), cells])
    assert len(cells._batches) == 5  # culled per cell...
    assert queue.draw_calls == 2  # ...and drawn merged, a draw per model in view
    assert sorted(b.instance_count for b in queue.batches) == [1, 4]


def test_invisible_renderers_are_skipped():
    world, model, entities, _ = _scene(2)
    world.add_component(entities[0], MeshRenderer(model, visible=False))
    assert extract(world).batches[0].instance_count == 1


def test_each_batch_gets_the_nearest_point_lights_that_reach_it():
    from engine.quality import QualitySettings

    world, model, _, _ = _scene(1)  # one triangle at (0, 0, -10)
    world.set_resource(QualitySettings(impostor_distance=math.inf))  # the far one stays a batch
    world.create_entity(Transform(position=(0, 0, -310)), MeshRenderer(model))
    world.create_entity(DirectionalLight(direction=(0, -2, 0), color=(1, 0.5, 0.5)))
    for i in range(6):
        world.create_entity(Transform(position=(i * 3.0, 0, -10)), PointLight(intensity=1))
    tick(world, TransformSystem())
    queue = extract(world, [ViewSystem(), BatchSystem(cell_size=50)])
    np.testing.assert_allclose(queue.lights.sun_direction, [0, -1, 0])
    assert len(queue.lights.point_positions) == 6
    near, far = sorted(queue.batches, key=lambda b: -b.centre[2])
    assert len(near.lights) == MAX_POINT_LIGHTS
    np.testing.assert_allclose(queue.lights.point_positions[near.lights][:, 0], [0, 3, 6, 9])
    assert len(far.lights) == 0  # 300 m away: no lamp reaches it


def test_camera_view_matrix_looks_down_negative_z():
    world, _, _, _cam = _scene(1)
    queue = extract(world)
    point = queue.camera.view_projection @ np.array([0, 0, -10, 1.0])
    assert abs(point[0] / point[3]) < 1e-6 and -1 < point[2] / point[3] < 1
