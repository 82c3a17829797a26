"""Ground queries: heights barycentric on the drawn triangle, normals and slopes, blend
weights, several terrains, and normals from central differences."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.mesh import ImageData
from engine.components.terrain import Terrain
from engine.terrain import (
    blend_weights_at,
    ground_height,
    height_at,
    normal_at,
    slope_at,
    terrain_from_function,
)
from engine.terrain.grid import compute_normals


def _tiny() -> Terrain:
    # 3 x 3 vertices 2 m apart from (10, 20): heights[i, j] at x = 10 + 2j, z = 20 + 2i.
    heights = np.array([[0.0, 1.0, 2.0], [4.0, 8.0, 3.0], [1.0, 5.0, 9.0]])
    return Terrain(heights, size=4.0, origin=(10.0, 20.0))


def test_height_at_the_vertices_is_the_grid():
    t = _tiny()
    for i in range(3):
        for j in range(3):
            assert height_at(t, 10.0 + 2 * j, 20.0 + 2 * i) == pytest.approx(t.heights[i, j])


def test_height_inside_a_triangle_is_barycentric():
    t = _tiny()
    # Cell (0, 0): corners TL (10,20)=0, TR (12,20)=1, BL (10,22)=4, BR (12,22)=8, split along
    # BL-TR. The point a quarter across x and a quarter across z lies in the TL triangle.
    assert height_at(t, 10.5, 20.5) == pytest.approx(0.5 * 0 + 0.25 * 1 + 0.25 * 4)
    # Centroid of the far triangle (TR, BL, BR): the mean of its corners.
    assert height_at(t, 10 + 4 / 3, 20 + 4 / 3) == pytest.approx((1 + 4 + 8) / 3)
    # On the diagonal both triangles agree: halfway from BL to TR.
    assert height_at(t, 11.0, 21.0) == pytest.approx((4 + 1) / 2)
    # The far corner of the whole terrain, and its edges.
    assert height_at(t, 14.0, 24.0) == pytest.approx(9.0)
    assert height_at(t, 13.0, 24.0) == pytest.approx(7.0)


def test_points_off_the_terrain_are_nan_and_arrays_broadcast():
    t = _tiny()
    assert np.isnan(height_at(t, 9.9, 21.0)) and np.isnan(height_at(t, 11.0, 24.1))
    out = height_at(t, np.array([10.0, 12.0, 99.0]), 20.0)
    assert out.shape == (3,)
    np.testing.assert_allclose(out[:2], [0.0, 1.0])
    assert np.isnan(out[2])
    assert isinstance(height_at(t, 11.0, 21.0), float)
    assert np.isnan(normal_at(t, 0.0, 0.0)).all()


def test_normal_and_slope_of_a_tilted_plane():
    # h = 0.5 x + 0.25 z: normal (-0.5, 1, -0.25) normalised, everywhere.
    xs = np.linspace(0.0, 8.0, 9)
    x, z = np.meshgrid(xs, xs)
    t = Terrain(0.5 * x + 0.25 * z, size=8.0)
    expected = np.array([-0.5, 1.0, -0.25]) / np.linalg.norm([-0.5, 1.0, -0.25])
    pts = np.random.default_rng(2).uniform(0.0, 8.0, (50, 2))
    np.testing.assert_allclose(normal_at(t, pts[:, 0], pts[:, 1]), np.tile(expected, (50, 1)))
    np.testing.assert_allclose(height_at(t, pts[:, 0], pts[:, 1]), pts @ [0.5, 0.25], atol=1e-5)
    assert slope_at(t, 3.3, 4.4) == pytest.approx(np.degrees(np.arccos(expected[1])))
    # Central differences give the same plane normal at every vertex, edges included.
    np.testing.assert_allclose(compute_normals(t.heights, t.spacing).reshape(-1, 3)[7], expected)


def test_normal_follows_the_triangle_it_is_in():
    t = _tiny()
    upper = normal_at(t, 10.5, 20.5)  # plane through (0,0,0), (2,1,0), (0,4,2) locally
    expected = np.cross([0, 4, 2], [2, 1, 0])
    np.testing.assert_allclose(upper, expected / np.linalg.norm(expected))
    assert normal_at(t, 11.6, 21.6)[1] > 0


def test_blend_weights_follow_the_map_and_the_background_gets_the_rest():
    pixels = np.zeros((2, 2, 4), dtype=np.uint8)
    pixels[0, 0, :3] = (255, 0, 0)  # top-left pixel (smallest x and z) is red
    pixels[1, 1, :3] = (0, 0, 255)
    pixels[0, 1, :3] = (0, 128, 0)
    t = Terrain(np.zeros((3, 3)), size=4.0, blend_map=ImageData(pixels))
    w = blend_weights_at(t, np.array([1.0, 3.0, 3.0, 1.0]), np.array([1.0, 3.0, 1.0, 3.0]))
    np.testing.assert_allclose(w[0], [0, 1, 0, 0])
    np.testing.assert_allclose(w[1], [0, 0, 0, 1])
    np.testing.assert_allclose(w[2], [1 - 128 / 255, 0, 128 / 255, 0])
    np.testing.assert_allclose(w[3], [1, 0, 0, 0])
    np.testing.assert_allclose(blend_weights_at(t, 2.0, 2.0).sum(), 1.0)
    plain = Terrain(np.zeros((3, 3)), size=4.0)
    np.testing.assert_allclose(blend_weights_at(plain, 1.0, 1.0), [1, 0, 0, 0])


def test_ground_height_picks_the_terrain_under_each_point():
    a = Terrain(np.zeros((3, 3)), size=10.0, origin=(0.0, 0.0))
    b = Terrain(np.full((3, 3), 5.0), size=10.0, origin=(10.0, 0.0))
    h = ground_height([a, b], np.array([5.0, 15.0, 25.0]), np.array([5.0, 5.0, 5.0]))
    np.testing.assert_allclose(h[:2], [0.0, 5.0])
    assert np.isnan(h[2])


def test_terrains_from_one_function_meet_exactly_at_their_edge():
    def heights(xs, zs):
        return np.sin(xs[None, :] * 0.3) * 4 + np.cos(zs[:, None] * 0.2) * 3

    west = terrain_from_function(heights, 17, 32.0, (-32.0, 0.0))
    east = terrain_from_function(heights, 17, 32.0, (0.0, 0.0))
    np.testing.assert_array_equal(west.heights[:, -1], east.heights[:, 0])
    np.testing.assert_array_equal(west.normals[:, -1], east.normals[:, 0])
    # Normals at the edge come from the neighbours beyond it, not a one-sided slope.
    lone = compute_normals(west.heights, west.spacing)
    assert not np.allclose(lone[:, -1], west.normals[:, -1])


def test_bad_terrain_data_is_refused():
    with pytest.raises(ValueError, match="square"):
        Terrain(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="2x2"):
        Terrain(np.zeros((1, 1)))
    with pytest.raises(ValueError, match="finite"):
        Terrain(np.array([[0.0, np.nan], [0.0, 0.0]]))
    with pytest.raises(ValueError, match="size"):
        Terrain(np.zeros((2, 2)), size=0.0)
    with pytest.raises(ValueError, match="chunk_cells"):
        Terrain(np.zeros((2, 2)), chunk_cells=0)
    with pytest.raises(ValueError, match="resolution"):
        terrain_from_function(lambda xs, zs: np.zeros((len(zs), len(xs))), 1, 10.0)
    with pytest.raises(ValueError, match="returned"):
        terrain_from_function(lambda xs, zs: np.zeros((3, 3)), 8, 10.0)
