import numpy as np
import pytest

from engine.assets.mesh import ImageData, Material, MeshData, ModelPart
from engine.assets.normal_maps import decode_normal_map, luminance, normal_map_from_height
from engine.assets.shapes import box, icosphere, plane
from engine.assets.tangents import compute_tangents
from engine.errors import AssetError


@pytest.mark.parametrize("mesh", [box(1, 2, 3), icosphere(1.0, 2), plane(2, 2, 3, 3)])
def test_tangents_are_unit_and_orthogonal_to_normals(mesh):
    t = compute_tangents(mesh)
    assert t.shape == (len(mesh.positions), 4)
    np.testing.assert_allclose(np.linalg.norm(t[:, :3], axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(np.sum(t[:, :3] * mesh.normals, axis=1), 0.0, atol=1e-5)
    assert set(np.unique(t[:, 3])) <= {-1.0, 1.0}


def test_plane_tangent_follows_u_and_handedness_follows_v():
    mesh = plane(2, 2)  # u along +X, v along -Z, normal +Y
    t = compute_tangents(mesh)
    np.testing.assert_allclose(t[:, :3], np.tile([1, 0, 0], (4, 1)), atol=1e-6)
    bitangent = np.cross(mesh.normals, t[:, :3]) * t[:, 3:]
    np.testing.assert_allclose(bitangent, np.tile([0, 0, -1], (4, 1)), atol=1e-6)


def test_mirrored_uvs_flip_handedness():
    mesh = plane(2, 2)
    mesh.uvs[:, 0] = 1.0 - mesh.uvs[:, 0]
    t = compute_tangents(mesh)
    np.testing.assert_allclose(t[:, :3], np.tile([-1, 0, 0], (4, 1)), atol=1e-6)
    bitangent = np.cross(mesh.normals, t[:, :3]) * t[:, 3:]
    np.testing.assert_allclose(bitangent, np.tile([0, 0, -1], (4, 1)), atol=1e-6)


def test_degenerate_uvs_still_give_a_perpendicular_tangent():
    mesh = plane(2, 2)
    mesh.uvs[:] = 0.0
    t = compute_tangents(mesh)
    np.testing.assert_allclose(np.sum(t[:, :3] * mesh.normals, axis=1), 0.0, atol=1e-6)


def test_normal_map_of_a_ramp_tilts_against_the_slope():
    heights = np.tile(np.linspace(0, 1, 16), (16, 1))  # rising towards +U
    normals = decode_normal_map(normal_map_from_height(heights * 16, strength=1.0))
    inner = normals[4:12, 4:12]
    assert (inner[..., 0] < -0.5).all() and np.abs(inner[..., 1]).max() < 0.05
    flat = decode_normal_map(normal_map_from_height(np.zeros((8, 8))))
    np.testing.assert_allclose(flat, np.tile([0, 0, 1], (8, 8, 1)), atol=0.01)


def test_normal_map_wraps_so_tiles_meet():
    x = np.mgrid[0:32, 0:32][1] / 32 * 2 * np.pi
    image = normal_map_from_height(np.sin(x), 4.0)
    left, right = image.pixels[:, 0].astype(int), image.pixels[:, -1].astype(int)
    assert np.abs(left - right).max() <= 30  # neighbours across the seam, not a cliff
    with pytest.raises(ValueError):
        normal_map_from_height(np.zeros(5))


def test_luminance_range():
    white = ImageData(np.full((2, 2, 4), 255, np.uint8))
    assert luminance(white) == pytest.approx(np.ones((2, 2)), abs=1e-3)


def _image(w, h, name="x"):
    return ImageData(np.zeros((h, w, 4), np.uint8), name)


def test_normal_map_of_the_wrong_size_is_an_asset_error_naming_it():
    with pytest.raises(AssetError, match=r"bumps\.png: normal map is 32x32 but material"):
        Material("wall", texture=_image(64, 64), normal_map=_image(32, 32, "bumps.png"))


def test_normal_map_on_a_mesh_without_uvs_is_a_clear_error():
    mesh = MeshData(
        plane(1, 1).positions,
        plane(1, 1).normals,
        np.zeros((4, 2)),
        plane(1, 1).indices,
        name="cube.obj/default",
        has_uvs=False,
    )
    with pytest.raises(
        AssetError, match=r"cube\.obj/default: .* normal map but the mesh has no UVs"
    ):
        ModelPart(mesh, Material(normal_map=_image(8, 8)))


def test_normal_mapped_part_gets_tangents_at_load():
    part = ModelPart(plane(1, 1), Material(normal_map=_image(8, 8)))
    assert part.mesh.tangents is not None and part.mesh.tangents.shape == (4, 4)


@pytest.mark.parametrize(
    "kwargs", [{"specular_channel": "x"}, {"atlas_rows": 0}, {"alpha_cutoff": 1.5}]
)
def test_bad_material_parameters(kwargs):
    with pytest.raises(ValueError):
        Material(**kwargs)


def test_atlas_offsets_count_from_the_top_left_along_rows():
    from engine.render.gpu_mesh import atlas_offsets

    np.testing.assert_array_equal(atlas_offsets([0, 1, 2, 3], 2), [[0, 1], [1, 1], [0, 0], [1, 0]])
    np.testing.assert_array_equal(atlas_offsets([5, 0], 3), [[2, 1], [0, 2]])
    np.testing.assert_array_equal(atlas_offsets([4], 2), [[0, 1]])  # wraps, never out of range
    np.testing.assert_array_equal(atlas_offsets([7], 1), [[0, 0]])
