"""ng.spawn (#21): a Transform and a MeshRenderer in one call, from a file, a Model or a
MeshData, placed, turned, scaled and parented, sharing one Model per source."""

import numpy as np
import pytest

import engine as ng
from engine.assets.mesh import ImageData
from engine.assets.shapes import box
from engine.math.matrices import quat_from_axis_angle, quat_from_yaw_pitch, quat_multiply
from engine.testing import extract, make_world, tick

OBJ = """v 0 0 0
v 1 0 0
v 0 1 0
vt 0 0
vt 1 0
vt 0 1
f 1/1 2/2 3/3
"""


def _png(path, colour=(200, 40, 40)):
    from PIL import Image

    Image.fromarray(np.full((4, 4, 3), colour, np.uint8)).save(path)
    return path


def test_spawn_places_a_model_with_the_same_components_as_by_hand():
    world = make_world()
    crate = ng.Model.single(box(1, 1, 1))
    post = world.create_entity(ng.Transform(position=(10.0, 0.0, 0.0)))
    turn = ng.rotation(yaw=90)
    entity = ng.spawn(world, crate, position=(1, 2, 3), rotation=turn, scale=(1, 2, 1), parent=post)
    t = world.component(entity, ng.Transform)
    assert world.component(entity, ng.MeshRenderer).model is crate
    np.testing.assert_allclose(t.position, (1, 2, 3))
    np.testing.assert_allclose(t.rotation, quat_from_axis_angle((0, 1, 0), 90), atol=1e-6)
    np.testing.assert_allclose(t.scale, (1, 2, 1))
    assert t.parent == post
    tick(world, ng.TransformSystem())
    np.testing.assert_allclose(t.world_position, (11, 2, 3), atol=1e-6)


def test_a_rotation_is_a_quaternion_and_the_old_degree_forms_warn():
    world = make_world()
    crate = ng.Model.single(box(1, 1, 1))
    q = quat_from_yaw_pitch(30.0, -10.0)
    as_quat = ng.spawn(world, crate, rotation=q)
    with pytest.warns(DeprecationWarning, match=r"ng.rotation\(yaw=40\)"):
        as_euler = ng.spawn(world, crate, rotation=(-10.0, 30.0, 0.0))
    with pytest.warns(DeprecationWarning):
        as_turn = ng.spawn(world, crate, rotation=30.0)
    for entity in (as_quat, as_euler):
        np.testing.assert_allclose(world.component(entity, ng.Transform).rotation, q, atol=1e-6)
    np.testing.assert_allclose(
        world.component(as_turn, ng.Transform).rotation, ng.rotation(yaw=30), atol=1e-6
    )
    with pytest.raises(ValueError, match="rotation must be a quaternion"):
        ng.spawn(world, crate, rotation=(1, 2))
    with pytest.raises(TypeError, match="model file path, a Model or a MeshData"):
        ng.spawn(world, 42)


def test_rotation_from_degrees_turns_roll_then_pitch_then_yaw():
    y, p, r = 40.0, -25.0, 70.0
    expected = quat_multiply(
        quat_multiply(quat_from_axis_angle((0, 1, 0), y), quat_from_axis_angle((1, 0, 0), p)),
        quat_from_axis_angle((0, 0, 1), r),
    )
    np.testing.assert_allclose(ng.rotation(yaw=y, pitch=p, roll=r), expected, atol=1e-6)
    np.testing.assert_allclose(ng.rotation(yaw=y, pitch=p), quat_from_yaw_pitch(y, p), atol=1e-6)
    many = ng.rotation(yaw=np.array([0.0, 90.0, 180.0]), pitch=p)  # broadcast: (3, 4)
    assert many.shape == (3, 4) and many.dtype == np.float32
    np.testing.assert_allclose(many[1], ng.rotation(yaw=90.0, pitch=p), atol=1e-7)
    np.testing.assert_allclose(np.linalg.norm(many, axis=1), 1.0, atol=1e-6)
    with pytest.raises(ValueError, match="finite"):
        ng.rotation(yaw=float("nan"))


def test_a_file_or_a_mesh_becomes_one_model_shared_by_every_spawn(tmp_path):
    (tmp_path / "tri.obj").write_text(OBJ)
    world = make_world()
    first = ng.spawn(world, tmp_path / "tri.obj", texture=_png(tmp_path / "red.png"))
    again = ng.spawn(world, str(tmp_path / "tri.obj"), texture=tmp_path / "red.png")
    a, b = (world.component(e, ng.MeshRenderer).model for e in (first, again))
    assert a is b and a.parts[0].material.texture.pixels[0, 0, 0] == 200
    mesh = box(1, 1, 1)
    ones = {world.component(ng.spawn(world, mesh), ng.MeshRenderer).model for _ in range(3)}
    assert len(ones) == 1
    tick(world, ng.TransformSystem())
    counts = sorted(batch.instance_count for batch in extract(world).batches)
    assert counts == [2, 3]  # one instanced batch per source


def test_a_texture_on_a_given_model_paints_a_copy(tmp_path):
    world = make_world()
    plain = ng.Model.single(box(1, 1, 1))
    image = ImageData(np.full((2, 2, 4), 90, np.uint8))
    entity = ng.spawn(world, plain, texture=image)
    painted = world.component(entity, ng.MeshRenderer).model
    assert painted is not plain and painted.parts[0].material.texture is image
    assert plain.parts[0].material.texture is None
    assert world.component(ng.spawn(world, plain, texture=image), ng.MeshRenderer).model is painted


def test_more_components_ride_along():
    world = make_world()
    entity = ng.spawn(world, box(1, 1, 1), ng.OnTerrain(offset=0.5), cast_shadows=False)
    assert world.component(entity, ng.OnTerrain).offset == 0.5
    assert world.component(entity, ng.MeshRenderer).cast_shadows is False
