"""Procedural primitives: outward unit normals, CCW winding that agrees with them, sane UVs,
and merge/transform helpers that bake matrices correctly."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets import shapes
from tests.helpers import assert_well_formed, face_normals

PRIMITIVES = {
    "plane": lambda: shapes.plane(2.0, 3.0, 4, 5),
    "box": lambda: shapes.box(1.0, 2.0, 3.0),
    "uv_sphere": lambda: shapes.uv_sphere(1.5, 8, 16),
    "icosphere": lambda: shapes.icosphere(1.5, 2),
    "cylinder": lambda: shapes.cylinder(1.0, 0.5, 2.0, 12),
    "cone": lambda: shapes.cylinder(1.0, 0.0, 2.0, 12),
    "open_cylinder": lambda: shapes.cylinder(0.5, 0.5, 1.0, 6, caps=False),
    "disk": lambda: shapes.disk(1.0, 10),
}


@pytest.mark.parametrize("name", PRIMITIVES)
def test_primitives_are_well_formed(name):
    assert_well_formed(PRIMITIVES[name]())


@pytest.mark.parametrize("name", ["box", "uv_sphere", "icosphere", "cylinder", "cone"])
def test_closed_shapes_have_outward_normals_and_faces(name):
    mesh = PRIMITIVES[name]()
    lo, hi = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    centre = (lo + hi) / 2
    assert np.einsum("ij,ij->i", mesh.normals, mesh.positions - centre).min() > 0
    tri = mesh.indices.reshape(-1, 3)
    centroids = mesh.positions[tri].mean(axis=1)
    assert np.einsum("ij,ij->i", face_normals(mesh), centroids - centre).min() > 0


@pytest.mark.parametrize("name", PRIMITIVES)
def test_uvs_stay_in_the_unit_square(name):
    uvs = PRIMITIVES[name]().uvs
    assert uvs[:, 1].min() >= 0.0 and uvs[:, 1].max() <= 1.0
    # The icosphere's seam triangles continue past u = 1 rather than wrapping back.
    assert uvs[:, 0].min() >= 0.0 and uvs[:, 0].max() <= (1.5 if name == "icosphere" else 1.0)


def test_plane_faces_up_spans_its_size_and_repeats_uvs():
    mesh = shapes.plane(4.0, 6.0, 3, 2, uv_repeat=5.0)
    assert len(mesh.positions) == 4 * 3 and mesh.triangle_count == 12
    np.testing.assert_allclose(mesh.positions.min(axis=0), [-2.0, 0.0, -3.0])
    np.testing.assert_allclose(mesh.positions.max(axis=0), [2.0, 0.0, 3.0])
    assert np.all(face_normals(mesh)[:, 1] > 0)
    np.testing.assert_allclose(mesh.uvs.max(axis=0), [5.0, 5.0])
    # u grows with +x and v with -z, so the image is upright seen from above.
    i_far_right = np.argmax(mesh.positions[:, 0] - mesh.positions[:, 2])
    np.testing.assert_allclose(mesh.uvs[i_far_right], [5.0, 5.0])


def test_box_has_24_vertices_flat_normals_and_its_extent():
    mesh = shapes.box(1.0, 2.0, 3.0)
    assert len(mesh.positions) == 24 and mesh.triangle_count == 12
    np.testing.assert_allclose(np.abs(mesh.positions), np.broadcast_to([0.5, 1.0, 1.5], (24, 3)))
    axis_aligned = np.sort(np.abs(mesh.normals), axis=1)
    np.testing.assert_allclose(axis_aligned, np.tile([0.0, 0.0, 1.0], (24, 1)))


@pytest.mark.parametrize("mesh", [shapes.uv_sphere(2.0, 10, 20), shapes.icosphere(2.0, 3)])
def test_sphere_vertices_lie_on_the_radius_with_radial_normals(mesh):
    np.testing.assert_allclose(np.linalg.norm(mesh.positions, axis=1), 2.0, rtol=1e-5)
    np.testing.assert_allclose(mesh.normals, mesh.positions / 2.0, atol=1e-5)


def test_icosphere_triangle_count_and_no_uv_smear_across_the_seam():
    mesh = shapes.icosphere(1.0, 2)
    assert mesh.triangle_count == 20 * 4**2
    u = mesh.uvs[mesh.indices.reshape(-1, 3), 0]
    assert (u.max(axis=1) - u.min(axis=1)).max() < 0.5


def test_cone_ends_in_a_single_apex_and_sits_on_the_ground():
    mesh = shapes.cylinder(1.0, 0.0, 2.0, 12)
    top = mesh.positions[mesh.positions[:, 1] > 1.0]
    np.testing.assert_allclose(top, np.tile([0.0, 2.0, 0.0], (len(top), 1)), atol=1e-6)
    assert mesh.positions[:, 1].min() == pytest.approx(0.0)
    assert mesh.triangle_count == 12 + 12  # side fan + bottom cap, no collapsed quads


def test_transform_matrix_scales_then_rotates_then_translates():
    m = shapes.transform_matrix((1.0, 2.0, 3.0), rotate_y=np.pi / 2, scale=(2.0, 1.0, 1.0))
    assert m.shape == (4, 4) and m.dtype == np.float32
    # +X scaled to 2, turned a right-handed quarter about +Y to -Z, then moved.
    np.testing.assert_allclose(m @ [1.0, 0.0, 0.0, 1.0], [1.0, 2.0, 1.0, 1.0], atol=1e-6)
    np.testing.assert_allclose(shapes.transform_matrix(scale=3.0)[:3, :3], np.eye(3) * 3.0)


def test_merge_bakes_transforms_and_offsets_indices():
    a, b = shapes.box(1, 1, 1), shapes.icosphere(1.0, 1)
    merged = shapes.merge(
        [(a, shapes.transform_matrix((5.0, 0.0, 0.0))), (b, shapes.transform_matrix(scale=2.0))]
    )
    assert merged.triangle_count == a.triangle_count + b.triangle_count
    assert len(merged.positions) == len(a.positions) + len(b.positions)
    np.testing.assert_allclose(
        merged.positions[: len(a.positions)].mean(axis=0), [5, 0, 0], atol=1e-6
    )
    np.testing.assert_allclose(
        np.linalg.norm(merged.positions[len(a.positions) :], axis=1), 2.0, rtol=1e-5
    )
    assert_well_formed(merged)


def test_merge_rotates_normals_with_the_mesh():
    box = shapes.box(1, 1, 1)
    turned = shapes.merge([(box, shapes.transform_matrix(rotate_y=np.pi / 2))])
    plus_x = np.argmax(box.normals[:, 0])
    np.testing.assert_allclose(turned.normals[plus_x], [0.0, 0.0, -1.0], atol=1e-6)


def test_merge_uses_inverse_transpose_for_non_uniform_scale():
    sphere = shapes.icosphere(1.0, 2)
    axes = np.array([3.0, 1.0, 0.5])
    squashed = shapes.merge([(sphere, shapes.transform_matrix(scale=tuple(axes)))])
    expected = squashed.positions / axes**2  # gradient of the ellipsoid's implicit function
    expected /= np.linalg.norm(expected, axis=1, keepdims=True)
    np.testing.assert_allclose(squashed.normals, expected, atol=1e-5)
    assert_well_formed(squashed)


def test_merge_keeps_front_faces_ccw_under_a_mirror():
    mirrored = shapes.merge(
        [(shapes.box(1, 2, 3), shapes.transform_matrix(scale=(-1.0, 1.0, 1.0)))]
    )
    assert_well_formed(mirrored)


def test_merge_of_nothing_is_an_empty_mesh():
    assert shapes.merge([]).triangle_count == 0


def test_displace_moves_along_normals_and_welds_the_uv_seam():
    sphere = shapes.icosphere(1.0, 2)
    pushed = shapes.displace(sphere, np.full(len(sphere.positions), 0.5))
    np.testing.assert_allclose(np.linalg.norm(pushed.positions, axis=1), 1.5, rtol=1e-5)
    assert_well_formed(pushed)
    # Seam duplicates share a position, so after welding they share a normal too.
    _, first, inverse = np.unique(pushed.positions, axis=0, return_index=True, return_inverse=True)
    np.testing.assert_allclose(
        pushed.normals, pushed.normals[first[inverse.reshape(-1)]], atol=1e-6
    )
