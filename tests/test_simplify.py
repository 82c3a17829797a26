"""Automatic LOD stand-ins by vertex clustering, and the BatchSystem giving them out."""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.assets.shapes import box, uv_sphere
from engine.assets.simplify import AUTO_LOD_CELLS, simplified, stand_in_for
from engine.components import MeshRenderer, Transform
from engine.extraction import ExtractionSchedule
from engine.systems.batches import BatchSystem
from engine.testing import extract, make_world


def test_a_dense_sphere_keeps_its_shape_with_far_fewer_triangles():
    sphere = uv_sphere(1.0, 48, 24)
    coarse = simplified(sphere)
    assert coarse is not None and coarse.triangle_count < 0.6 * sphere.triangle_count
    cell = 2.0 / AUTO_LOD_CELLS
    radii = np.linalg.norm(coarse.positions, axis=1)
    assert np.all(np.abs(radii - 1.0) < cell)  # on the sphere, within a cube's size
    np.testing.assert_allclose(np.linalg.norm(coarse.normals, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(coarse.positions.min(axis=0), -1.0, atol=cell)
    assert int(coarse.indices.max()) < len(coarse.positions)


def test_small_cutout_and_skinned_meshes_get_no_stand_in():
    plain = Material()
    assert stand_in_for(box(1, 1, 1), plain) is None  # 12 triangles: not worth one
    dense = uv_sphere(1.0, 48, 24)
    assert stand_in_for(dense, Material(alpha_cutoff=0.5)) is None  # a card's outline
    skinned = MeshData(
        dense.positions,
        dense.normals,
        dense.uvs,
        dense.indices,
        joints=np.zeros((len(dense.positions), 4), np.uint16),
        weights=np.tile([1.0, 0, 0, 0], (len(dense.positions), 1)),
    )
    assert stand_in_for(skinned, plain) is None
    assert stand_in_for(dense, plain) is not None


def test_parts_without_a_stand_in_are_given_one_once():
    world = make_world()
    ball = Model([ModelPart(uv_sphere(1.0, 48, 24), Material())])
    world.create_entity(Transform(position=(0, 0, -10)), MeshRenderer(ball))
    world.create_entity(Transform(position=(0, 0, -12)), MeshRenderer(ball))
    system = BatchSystem()
    schedule = ExtractionSchedule([system])
    extract(world, schedule)
    (batch,) = system._batches.values()
    assert batch.lod_mesh is not None and batch.lod_mesh is not ball.parts[0].mesh
    world.create_entity(Transform(position=(0, 0, -14)), MeshRenderer(ball))
    extract(world, schedule)
    (again,) = system._batches.values()
    assert again.lod_mesh is batch.lod_mesh  # made once per mesh
    off = BatchSystem(auto_lod=False)
    extract(world, ExtractionSchedule([off]))
    assert next(iter(off._batches.values())).lod_mesh is None
