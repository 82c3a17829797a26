"""The demo's procedural models: well-formed meshes, modest triangle budgets, feet on the
ground, per-seed variety, shared materials, and a ground that matches ground_height."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.mesh import ImageData, Model
from game import models
from tests.helpers import assert_well_formed

# (factory, triangle budget)
MODELS = {
    "pine_tree": (models.pine_tree, 1500),
    "broadleaf_tree": (models.broadleaf_tree, 1500),
    "rock": (models.rock, 600),
    "bush": (models.bush, 1200),
    "tree_stump": (models.tree_stump, 200),
    "lamp_post": (lambda seed: models.lamp_post(), 200),
}
SEEDS = [0, 1, 7, 123]


def _world_positions(model: Model) -> np.ndarray:
    return np.concatenate(
        [p.mesh.positions @ p.matrix[:3, :3].T + p.matrix[:3, 3] for p in model.parts]
    )


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", MODELS)
def test_model_meshes_are_well_formed_and_within_budget(name, seed):
    make, budget = MODELS[name]
    model = make(seed)
    assert 0 < model.triangle_count < budget
    for part in model.parts:
        assert_well_formed(part.mesh)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", MODELS)
def test_model_stands_on_its_foot_at_the_origin(name, seed):
    pos = _world_positions(MODELS[name][0](seed))
    assert -models.SINK - 1e-4 <= pos[:, 1].min() <= 1e-4
    footprint = pos[pos[:, 1] < pos[:, 1].min() + 0.05]
    assert np.abs(footprint[:, [0, 2]].mean(axis=0)).max() < 0.3, "foot is off the origin"


@pytest.mark.parametrize(
    ("name", "lo", "hi"),
    [
        ("pine_tree", 4.5, 8.0),
        ("broadleaf_tree", 3.5, 8.0),
        ("bush", 0.4, 1.5),
        ("rock", 0.15, 1.0),
    ],
)
def test_model_heights_are_plausible(name, lo, hi):
    for seed in SEEDS:
        assert lo < _world_positions(MODELS[name][0](seed))[:, 1].max() < hi


@pytest.mark.parametrize("name", ["pine_tree", "broadleaf_tree", "rock", "bush", "tree_stump"])
def test_geometry_is_deterministic_per_seed_and_varies_across_seeds(name):
    make = MODELS[name][0]
    np.testing.assert_array_equal(_world_positions(make(3)), _world_positions(make(3)))
    a, b = _world_positions(make(3)), _world_positions(make(4))
    assert a.shape != b.shape or np.abs(a - b).max() > 0.01


def test_pine_tree_is_a_trunk_under_stacked_cones():
    tree = models.pine_tree(2)
    trunk, needles = tree.parts
    assert trunk.material.name == "tree_bark" and needles.material.name == "needles"
    # Trunk and crown bend as one in the wind: the same lean over the same height.
    assert (trunk.material.sway, trunk.material.sway_height) == (
        needles.material.sway,
        needles.material.sway_height,
    )
    assert trunk.material.sway > 0.0
    # Crown is wider than the trunk and sits above it.
    assert np.ptp(needles.mesh.positions[:, 0]) > 5 * np.ptp(trunk.mesh.positions[:, 0])
    assert needles.mesh.positions[:, 1].min() > 0.5


def test_rock_shape_differs_per_seed_and_is_flattened():
    sizes = np.array([np.ptp(_world_positions(models.rock(s)), axis=0) for s in range(6)])
    assert np.all(sizes[:, 1] < sizes[:, 0]), "rocks are lower than they are wide"
    assert np.unique(sizes.round(3), axis=0).shape[0] == 6
    big = np.ptp(_world_positions(models.rock(0, size=3.0)), axis=0)
    np.testing.assert_allclose(big, sizes[0] * 3.0, rtol=1e-4)


def test_trees_share_materials_and_textures():
    a, b = models.pine_tree(0), models.pine_tree(9)
    assert a.parts[0].material is b.parts[0].material
    assert a.parts[0].material.texture is b.parts[0].material.texture
    c = models.broadleaf_tree(4)
    assert c.parts[0].material is a.parts[0].material  # same bark for every tree
    assert models.texture("bark") is a.parts[0].material.texture
    assert models.material("rock", 1) is not models.material("rock", 0)


def test_materials_carry_textures_and_sensible_lighting():
    for name in ("grass", "bark", "leaves", "needles", "bush", "rock", "wood", "dirt"):
        mat = models.material(name)
        assert isinstance(mat.texture, ImageData) and mat.texture.width == 256
        assert mat.shine_damper > 0 and 0.0 <= mat.reflectivity <= 1.0
    rock, leaves = models.material("rock"), models.material("leaves")
    assert rock.reflectivity > 5 * leaves.reflectivity  # wet stone glints, leaves stay matte


def test_lamp_lantern_looks_lit():
    post, lantern = models.lamp_post().parts
    assert post.material.name == "wood"
    r, g, b, _ = lantern.material.base_color
    assert min(r, g) > 0.9 and b > 0.6 and r >= b  # white-yellow
    assert lantern.material.reflectivity >= 0.8
    # The lantern hangs from the arm, clear of the post and above head height.
    centre = lantern.mesh.positions.mean(axis=0)
    assert centre[1] > 1.9 and abs(centre[0]) > 0.3


def test_ground_mesh_matches_ground_height():
    size, seed = 120.0, 5
    mesh = models.ground(size=size, segments=32, seed=seed).parts[0].mesh
    expected = models.ground_height(mesh.positions[:, 0], mesh.positions[:, 2], size, seed)
    np.testing.assert_allclose(mesh.positions[:, 1], expected, atol=1e-4)
    assert mesh.triangle_count == 2 * 32 * 32
    assert_well_formed(mesh)
    assert mesh.normals[:, 1].min() > 0.6, "ground normals point up"


def test_ground_is_gentle_inside_and_rises_at_the_rim():
    size = 200.0
    x, z = np.meshgrid(np.linspace(-45, 45, 91), np.linspace(-45, 45, 91))
    h = models.ground_height(x, z, size)
    assert h.shape == x.shape and 0.2 < np.ptp(h) < 4.0
    slope = np.abs(np.diff(h, axis=1)).max()  # 1 m steps
    assert slope < 0.5
    rim = models.ground_height(np.array([99.0, 0.0, -70.0]), np.array([0.0, -99.0, 70.0]), size)
    assert np.all(rim > h.max())
    assert models.ground_height(3.0, 4.0, size).shape == ()
    assert models.ground_height(0.0, 0.0, size, seed=1) != models.ground_height(0.0, 0.0, size)


def test_ground_uvs_repeat_the_grass_texture_about_40_times():
    mesh = models.ground().parts[0].mesh
    assert np.ptp(mesh.uvs[:, 0]) == pytest.approx(40.0)
    assert np.ptp(mesh.uvs[:, 1]) == pytest.approx(40.0)
    assert models.ground().parts[0].material.texture is models.texture("grass")


@pytest.mark.parametrize("name", ["broadleaf_tree", "pine_tree", "rock", "bush"])
def test_lod_stand_ins_are_coarser_but_the_same_shape(name):
    make = getattr(models, name)
    for model in (make(5), make(5)):  # made, then read back from the asset cache
        parts = [p for p in model.parts if p.lod_mesh is not None]
        assert parts, "the bulky part has a stand-in"
        for part in parts:
            assert_well_formed(part.lod_mesh)
            assert part.lod_mesh.triangle_count <= 0.6 * part.mesh.triangle_count
            (c_full, r_full), (c_lod, r_lod) = part.mesh.bounds(), part.lod_mesh.bounds()
            assert abs(r_lod - r_full) <= 0.1 * r_full
            assert np.linalg.norm(c_lod - c_full) <= 0.1 * r_full
