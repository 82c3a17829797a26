"""The demo's hiker (game.character): skeleton, skin, clips and their gait, the .glb it writes
and reads back, and the command that writes it. No GL: skinning is done here on the CPU."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from engine.animation.posing import GroupPose, pose_at, pose_matrices
from engine.assets.gltf import load_gltf
from engine.assets.gltf_write import save_glb
from engine.cli import run_cli
from game import character
from game.character import (
    CLIP_NAMES,
    LOD_DETAIL,
    RUN_PERIOD,
    RUN_SPEED,
    WALK_PERIOD,
    WALK_SPEED,
    build_character,
)
from game.character.body import build_mesh
from game.character.texture import uv_rect

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def hiker():
    return build_character()


def _clip(model, name):
    return next(c for c in model.animations if c.name == name)


def _skin(mesh, palette):
    """Linear blend skinning of the mesh's positions by a palette (P, 4, 4)."""
    points = np.c_[mesh.positions.astype(np.float64), np.ones(len(mesh.positions))]
    out = np.zeros((len(points), 3))
    for k in range(4):
        moved = np.einsum("nij,nj->ni", palette[mesh.joints[:, k]], points)[:, :3]
        out += mesh.weights[:, k, None] * moved
    return out


def _node(model, world, name):
    return world[model.skeleton.index(name)][:3, 3]


def _boot_vertices(model, side):
    mesh, foot = model.parts[0].mesh, model.skeleton.index(f"foot.{side}")
    return np.flatnonzero((mesh.joints[:, 0] == foot) & (mesh.weights[:, 0] > 0.5))


def test_skeleton_is_a_humanoid_rig(hiker):
    skeleton = hiker.skeleton
    assert skeleton.node_count >= 12
    for name in ("hips", "spine", "chest", "neck", "head"):
        skeleton.index(name)
    for side in "LR":
        for part in ("upper_arm", "forearm", "hand", "thigh", "shin", "foot"):
            skeleton.index(f"{part}.{side}")
    assert skeleton.parents[skeleton.index("hips")] == -1
    assert skeleton.names[skeleton.parents[skeleton.index("shin.L")]] == "thigh.L"
    assert skeleton.palette_size == skeleton.node_count
    # Inverse binds undo the rest pose's world matrices.
    world, _ = pose_matrices(skeleton, GroupPose.rest(skeleton, 1))
    product = world[0][skeleton.joint_nodes] @ skeleton.inverse_binds
    np.testing.assert_allclose(
        product, np.tile(np.eye(4), (skeleton.palette_size, 1, 1)), atol=1e-12
    )


def test_one_identity_part_with_a_textured_material(hiker):
    assert len(hiker.parts) == 1
    part = hiker.parts[0]
    np.testing.assert_array_equal(part.matrix, np.eye(4))
    texture = part.material.texture
    assert texture is not None and (texture.width, texture.height) == (128, 128)
    assert part.mesh.has_uvs and part.mesh.uvs.min() >= 0.0 and part.mesh.uvs.max() <= 1.0
    assert 1000 <= hiker.triangle_count <= 3000


def test_mesh_stands_on_the_ground_facing_plus_z(hiker):
    mesh = hiker.parts[0].mesh
    low, high = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    assert abs(low[1]) < 0.005
    assert 1.75 <= high[1] - low[1] <= 1.9
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-5)
    feet = mesh.positions[mesh.positions[:, 1] < 0.03]
    assert feet[:, 2].max() > 0.15 and feet[:, 2].min() > -0.1  # toes forward, heels short
    face = mesh.positions[np.abs(mesh.positions[:, 1] - 1.64) < 0.01]
    assert face[:, 2].max() > 0.12 and face[:, 2].min() > -0.12  # the nose points +Z
    # Left is +X: the left hand's vertices are on the +X side.
    hand = mesh.joints[:, 0] == hiker.skeleton.index("hand.L")
    assert mesh.positions[hand, 0].min() > 0.15


def test_weights_are_normalised_and_at_most_four(hiker):
    mesh = hiker.parts[0].mesh
    assert mesh.joints.dtype == np.uint16 and mesh.joints.shape == (len(mesh.positions), 4)
    assert (mesh.weights >= 0.0).all()
    np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-5)
    assert int(mesh.joints.max()) < hiker.skeleton.palette_size
    influences = (mesh.weights > 0.0).sum(axis=1)
    assert influences.max() <= 4
    # Elbows and knees blend: some vertices there are shared by the bones either side.
    for upper, lower in (("upper_arm.L", "forearm.L"), ("thigh.R", "shin.R")):
        a, b = hiker.skeleton.index(upper), hiker.skeleton.index(lower)
        share_a = (mesh.weights * (mesh.joints == a)).sum(axis=1)
        share_b = (mesh.weights * (mesh.joints == b)).sum(axis=1)
        assert ((share_a > 0.3) & (share_b > 0.3)).sum() >= 10


def test_rest_pose_skinning_reproduces_the_mesh(hiker):
    _, palette = pose_matrices(hiker.skeleton, GroupPose.rest(hiker.skeleton, 1))
    mesh = hiker.parts[0].mesh
    np.testing.assert_allclose(_skin(mesh, palette[0]), mesh.positions, atol=1e-5)


def _regions(mesh):
    """Per vertex, the texture region its UV falls in (None where it falls in none)."""
    names = ("head", "hat", "pack", "roll", "torso", "sleeve", "skin", "legs", "boots")
    out = np.full(len(mesh.uvs), None, dtype=object)
    for name in names:
        u0, v0, u1, v1 = uv_rect(name)
        u, v = mesh.uvs.T
        out[(u >= u0 - 1e-6) & (u <= u1 + 1e-6) & (v >= v0 - 1e-6) & (v <= v1 + 1e-6)] = name
    return out


def _box_gap(a, b):
    """The largest difference between the bounding boxes of two point sets (N, 3)."""
    return max(
        np.abs(a.min(axis=0) - b.min(axis=0)).max(), np.abs(a.max(axis=0) - b.max(axis=0)).max()
    )


def _surface_points(points, indices):
    """A mesh's (posed) vertices and its triangles' centres and edge midpoints."""
    tri = points[indices.reshape(-1, 3)]
    middles = [(tri[:, i] + tri[:, (i + 1) % 3]) / 2 for i in range(3)]
    return np.concatenate([points, tri.mean(axis=1), *middles])


def test_lod_is_a_coarser_hiker_on_the_same_skeleton(hiker):
    part = hiker.parts[0]
    full, lod = part.mesh, part.lod_mesh
    assert lod is not None and lod.name != full.name
    assert 500 <= lod.triangle_count < full.triangle_count / 3
    assert lod.joints.dtype == np.uint16 and lod.joints.shape == (len(lod.positions), 4)
    assert (lod.weights >= 0.0).all() and ((lod.weights > 0.0).sum(axis=1) <= 4).all()
    np.testing.assert_allclose(lod.weights.sum(axis=1), 1.0, atol=1e-5)
    assert int(lod.joints.max()) < hiker.skeleton.palette_size
    used = {int(j) for j in np.unique(full.joints[full.weights > 0.0])}
    assert {int(j) for j in np.unique(lod.joints[lod.weights > 0.0])} == used
    np.testing.assert_allclose(np.linalg.norm(lod.normals, axis=1), 1.0, atol=1e-5)
    # The same texture regions, on the same parts of the body.
    regions, lod_regions = _regions(full), _regions(lod)
    assert None not in set(lod_regions) and set(lod_regions) == set(regions)
    assert _box_gap(lod.positions, full.positions) < 0.02
    for name in set(regions):
        assert _box_gap(lod.positions[lod_regions == name], full.positions[regions == name]) < 0.03
    # Mid-walk, the two skinned meshes still agree: every coarse vertex lies on the fine surface.
    for t in (0.25 * WALK_PERIOD, 0.5 * WALK_PERIOD):
        _, palette = pose_at(hiker.skeleton, hiker.animations, "walk", t)
        posed, posed_lod = _skin(full, palette), _skin(lod, palette)
        assert _box_gap(posed_lod, posed) < 0.03
        surface = _surface_points(posed, full.indices)
        gaps = np.sqrt(((posed_lod[:, None] - surface[None]) ** 2).sum(-1).min(axis=1))
        assert gaps.max() < 0.02


def test_full_detail_is_the_default_and_detail_is_checked(hiker):
    full, again = build_mesh(), build_mesh(1.0)
    for field in ("positions", "normals", "uvs", "indices", "joints", "weights"):
        np.testing.assert_array_equal(getattr(again, field), getattr(full, field))
    # Less detail, fewer triangles; the model's far stand-in is the coarse one.
    counts = [build_mesh(d).triangle_count for d in (1.0, 0.6, LOD_DETAIL)]
    assert counts == sorted(counts, reverse=True) and len(set(counts)) == 3
    assert hiker.parts[0].lod_mesh.triangle_count == counts[2]
    for bad in (0.0, 1.5):
        with pytest.raises(ValueError, match="detail"):
            build_mesh(bad)


def test_clips_exist_loop_and_are_linear(hiker):
    assert tuple(c.name for c in hiker.animations) == CLIP_NAMES == ("idle", "walk", "run")
    durations = {c.name: c.duration for c in hiker.animations}
    assert durations["walk"] == pytest.approx(WALK_PERIOD)
    assert 1.0 <= WALK_PERIOD <= 1.1 and 0.6 <= RUN_PERIOD <= 0.8
    assert durations["run"] == pytest.approx(RUN_PERIOD)
    for clip in hiker.animations:
        paths = {(c.node, c.path) for c in clip.channels}
        assert (hiker.skeleton.index("hips"), "translation") in paths
        assert sum(p == "rotation" for _, p in paths) >= 12
        for channel in clip.channels:
            track = channel.track
            assert track.interpolation == "LINEAR"
            assert len(track.times) >= 13
            np.testing.assert_allclose(track.values[-1], track.values[0], atol=1e-12)


def test_clips_pose_without_nan(hiker):
    for clip in hiker.animations:
        for t in np.linspace(0.0, clip.duration, 17):
            world, palette = pose_at(hiker.skeleton, hiker.animations, clip.name, t)
            assert np.isfinite(world).all() and np.isfinite(palette).all()


def test_walk_feet_alternate(hiker):
    for t in (0.0, 0.2, 0.4):
        now, _ = pose_at(hiker.skeleton, hiker.animations, "walk", t)
        later, _ = pose_at(hiker.skeleton, hiker.animations, "walk", t + WALK_PERIOD / 2)
        ahead = _node(hiker, now, "foot.L")[2] - _node(hiker, now, "foot.R")[2]
        ahead_later = _node(hiker, later, "foot.L")[2] - _node(hiker, later, "foot.R")[2]
        assert ahead * ahead_later < 0.0
        assert ahead_later == pytest.approx(-ahead, abs=0.02)  # the two legs are mirrored
    start, _ = pose_at(hiker.skeleton, hiker.animations, "walk", 0.0)
    assert _node(hiker, start, "foot.L")[2] - _node(hiker, start, "foot.R")[2] > 0.4


def test_idle_feet_stay_on_the_ground(hiker):
    mesh = hiker.parts[0].mesh
    rest = {side: mesh.positions[_boot_vertices(hiker, side)] for side in "LR"}
    for t in np.linspace(0.0, _clip(hiker, "idle").duration, 13):
        _, palette = pose_at(hiker.skeleton, hiker.animations, "idle", t)
        skinned = _skin(mesh, palette)
        for side in "LR":
            boot = skinned[_boot_vertices(hiker, side)]
            assert abs(boot[:, 1].min()) < 0.01
            assert np.abs(boot - rest[side]).max() < 0.01


def _planted_speed(model, clip, period, side):
    """Backward speed of a foot while it is flat on the ground (its lowest stretch)."""
    times = np.linspace(0.0, period, 241)[:-1]
    points = np.array(
        [
            _node(model, pose_at(model.skeleton, model.animations, clip, t)[0], f"foot.{side}")
            for t in times
        ]
    )
    planted = points[:, 1] < points[:, 1].min() + 0.002
    assert planted.mean() > 0.08
    frames = np.flatnonzero(planted)
    longest = max(np.split(frames, np.flatnonzero(np.diff(frames) > 1) + 1), key=len)
    slope = np.polyfit(times[longest], points[longest, 2], 1)[0]
    return -slope


@pytest.mark.parametrize(
    ("clip", "period", "speed", "pace"),
    [("walk", WALK_PERIOD, WALK_SPEED, (1.0, 1.6)), ("run", RUN_PERIOD, RUN_SPEED, (2.5, 4.0))],
)
def test_planted_foot_moves_back_at_the_clip_speed(hiker, clip, period, speed, pace):
    """The game moves the hiker at ``speed``: the foot on the ground must go back as fast, or
    it slides; and that pace, measured from the clip, is a person's walk or run (m/s)."""
    for side in "LR":
        measured = _planted_speed(hiker, clip, period, side)
        assert measured == pytest.approx(speed, rel=0.05)
        assert pace[0] <= measured <= pace[1]


def _angle(a, b):
    cos = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def _limb_bend(model, world, top, middle, bottom):
    a, b, c = (_node(model, world, n) for n in (top, middle, bottom))
    return _angle(b - a, c - b)


def test_walk_bends_the_knees_and_bobs_the_hips_twice(hiker):
    bends = [
        _limb_bend(hiker, pose_at(hiker.skeleton, hiker.animations, "walk", t)[0],
                   "thigh.L", "shin.L", "foot.L")
        for t in np.linspace(0.0, WALK_PERIOD, 49)
    ]  # fmt: skip
    assert max(bends) > 35.0  # the swinging leg folds
    assert min(bends) < 20.0  # the planted one is nearly straight
    hips = next(
        c.track.values[:, 1]
        for c in _clip(hiker, "walk").channels
        if c.path == "translation" and c.node == hiker.skeleton.index("hips")
    )
    cyclic = hips[:-1]
    peaks = (cyclic > np.roll(cyclic, 1)) & (cyclic >= np.roll(cyclic, -1))
    assert peaks.sum() == 2
    assert 0.01 < np.ptp(hips) < 0.08


def test_walk_arms_counter_swing(hiker):
    world, _ = pose_at(hiker.skeleton, hiker.animations, "walk", 0.0)  # left heel strikes
    hand = _node(hiker, world, "hand.L")[2] - _node(hiker, world, "upper_arm.L")[2]
    foot = _node(hiker, world, "foot.L")[2]
    assert foot > 0.0 > hand  # left foot forward, left arm back


def test_run_bends_the_elbows_and_leans_forward(hiker):
    for t in np.linspace(0.0, RUN_PERIOD, 9):
        world, _ = pose_at(hiker.skeleton, hiker.animations, "run", t)
        for side in "LR":
            bend = _limb_bend(hiker, world, f"upper_arm.{side}", f"forearm.{side}", f"hand.{side}")
            assert 70.0 < bend < 110.0
        up = _node(hiker, world, "neck") - _node(hiker, world, "hips")
        assert _angle(up, [0.0, 1.0, 0.0]) > 5.0 and up[2] > 0.0
    swings = []
    for clip, period in (("walk", WALK_PERIOD), ("run", RUN_PERIOD)):
        fronts = [
            _node(hiker, pose_at(hiker.skeleton, hiker.animations, clip, t)[0], "shin.L")[2]
            for t in np.linspace(0.0, period, 25)
        ]
        swings.append(np.ptp(fronts))
    assert swings[1] > swings[0]  # bigger strides


def test_a_run_covers_more_ground_a_cycle_than_a_walk(hiker):
    """A cycle (two steps) carries the hiker as far as the planted foot goes back at its
    pace over the clip's length: both measured from the clips, not from their constants."""
    strides = {}
    for clip in ("walk", "run"):
        cycle = _clip(hiker, clip).duration
        pace = np.mean([_planted_speed(hiker, clip, cycle, side) for side in "LR"])
        strides[clip] = pace * cycle
    assert strides["walk"] > 1.0  # metres: a grown walker's two steps
    assert strides["run"] > 1.3 * strides["walk"]


def test_glb_round_trip(hiker, tmp_path):
    path = save_glb(hiker, tmp_path / "hiker.glb")
    loaded = load_gltf(path)
    original, back = hiker.skeleton, loaded.skeleton
    assert back is not None
    assert set(back.names) == set(original.names)

    def parent(skeleton, name):
        p = skeleton.parents[skeleton.index(name)]
        return None if p < 0 else skeleton.names[p]

    for name in original.names:
        assert parent(back, name) == parent(original, name)
    assert [c.name for c in loaded.animations] == list(CLIP_NAMES)
    for clip in hiker.animations:
        assert _clip(loaded, clip.name).duration == pytest.approx(clip.duration, abs=1e-6)
    order = [back.index(n) for n in original.names]
    mesh, mesh_back = hiker.parts[0].mesh, loaded.parts[0].mesh
    np.testing.assert_allclose(mesh_back.positions, mesh.positions, atol=1e-6)
    np.testing.assert_allclose(mesh_back.uvs, mesh.uvs, atol=1e-6)
    np.testing.assert_array_equal(
        loaded.parts[0].material.texture.pixels, hiker.parts[0].material.texture.pixels
    )
    for clip in hiker.animations:
        for t in (0.37 * clip.duration, 0.5 * clip.duration):
            world, palette = pose_at(original, hiker.animations, clip.name, t)
            world_back, palette_back = pose_at(back, loaded.animations, clip.name, t)
            np.testing.assert_allclose(world_back[order][:, :3, 3], world[:, :3, 3], atol=1e-4)
            np.testing.assert_allclose(
                _skin(mesh_back, palette_back), _skin(mesh, palette), atol=1e-4
            )


def test_command_writes_a_glb_that_loads(tmp_path):
    out = tmp_path / "hiker.glb"
    result = subprocess.run(
        [sys.executable, "-m", "game.character", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == str(out)
    model = load_gltf(out)
    assert model.skeleton is not None and len(model.animations) == 3


def test_command_without_a_path_is_a_usage_error(capsys):
    assert run_cli(character.main, "character", []) == 2
    assert "character: error:" in capsys.readouterr().err
