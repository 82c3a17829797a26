"""Helpers shared by test modules (models, skeletons and clips, fake worlds, fonts): one
home, so no test module imports another's private helpers."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from engine.animation.clip import AnimationClip, Channel
from engine.animation.posing import GroupPose, pose_matrices
from engine.animation.sampling import Track
from engine.animation.skeleton import SkeletonData
from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.assets.shapes import box, triangle
from engine.components import Camera, MeshRenderer, Transform
from engine.quality import QualitySettings
from engine.resources import ActiveCamera
from engine.systems.transform import TransformSystem
from engine.testing import make_world, tick
from engine.world import World


def quat_z(degrees: float) -> list[float]:
    half = math.radians(degrees) / 2
    return [0.0, 0.0, math.sin(half), math.cos(half)]


def chain(joints: int = 3, length: float = 1.0) -> SkeletonData:
    """A straight chain up +Y, ``length`` between joints, bind pose = rest pose."""
    binds = []
    for j in range(joints):
        bind = np.eye(4)
        bind[1, 3] = -j * length
        binds.append(bind)
    return SkeletonData(
        tuple(f"j{j}" for j in range(joints)),
        [j - 1 for j in range(joints)],
        [[0.0, 0.0 if j == 0 else length, 0.0] for j in range(joints)],
        [[0, 0, 0, 1]] * joints,
        [[1, 1, 1]] * joints,
        list(range(joints)),
        binds,
    )


def bend_clip(name: str = "bend", degrees: float = 90.0, duration: float = 1.0) -> AnimationClip:
    """Every joint but the root turns from 0 to ``degrees`` about Z over ``duration``."""
    return AnimationClip(
        name,
        [
            Channel(j, "rotation", Track([0.0, duration], [quat_z(0), quat_z(degrees)]))
            for j in (1, 2)
        ],
    )


def lift_clip(name: str = "lift") -> AnimationClip:
    """The root rises 0 -> 2 m over 2 s."""
    return AnimationClip(
        name, [Channel(0, "translation", Track([0.0, 2.0], [[0, 0, 0], [0, 2.0, 0]]))]
    )


def bar_model() -> Model:
    """A 2-joint bar: the lower half follows j0, the upper half j1."""
    shape = box(0.2, 2.0, 0.2)
    positions = shape.positions + np.array([0.0, 1.0, 0.0], np.float32)
    joints = np.zeros((len(positions), 4), np.uint16)
    joints[:, 0] = positions[:, 1] > 1.0
    weights = np.zeros((len(positions), 4), np.float32)
    weights[:, 0] = 1.0
    mesh = MeshData(positions, shape.normals, shape.uvs, shape.indices, "bar", joints, weights)
    skeleton = chain(3)
    return Model([ModelPart(mesh, Material())], "bar", skeleton, [bend_clip()])


def triangle_model() -> Model:
    return Model.single(triangle())


def face_normals(mesh: MeshData) -> np.ndarray:
    tri = mesh.indices.reshape(-1, 3)
    p = mesh.positions.astype(np.float64)
    return np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])


def assert_well_formed(mesh: MeshData) -> None:
    """Indices in range, unit normals, no degenerate triangles, winding agrees with normals."""
    assert mesh.triangle_count > 0
    assert int(mesh.indices.max()) < len(mesh.positions)
    assert np.all(np.isfinite(mesh.positions)) and np.all(np.isfinite(mesh.uvs))
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-5)
    faces = face_normals(mesh)
    assert np.linalg.norm(faces, axis=1).min() > 1e-9, "degenerate triangle"
    corner_normals = mesh.normals[mesh.indices.reshape(-1, 3)]
    agreement = np.einsum("fj,fkj->fk", faces, corner_normals)
    assert agreement.min() > 0, "a triangle winds against its vertex normals"


def tree_model() -> Model:
    """A stand-in tree: one box part with a coarse stand-in (another box) for distance."""
    fine, coarse = box(1.0, 1.0, 1.0), box(1.0, 1.0, 1.0)
    return Model([ModelPart(fine, Material(name="tree"), lod_mesh=coarse)])


def row_of_trees(depths, quality: QualitySettings | None = None, far: float = 500.0) -> World:
    """A camera at the origin looking down -Z at trees (``tree_model``) at ``depths``,
    with ``quality`` (none: the defaults)."""
    tree = tree_model()
    world = make_world()
    if quality is not None:
        world.set_resource(quality)
    camera = world.create_entity(Transform(position=(0.0, 1.0, 0.0)), Camera(far=far))
    world.resource(ActiveCamera).entity = camera
    for z in depths:
        world.create_entity(Transform(position=(0.0, 0.0, -z)), MeshRenderer(tree))
    tick(world, TransformSystem())
    return world


DEJAVU = Path("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")


def dejavu_font() -> Path:
    if not DEJAVU.is_file():
        pytest.skip(f"no TrueType font to generate from at {DEJAVU}")
    return DEJAVU


def translate(x, y, z):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def skinned(mesh, slots, weights=None):
    """``mesh`` with every vertex on palette ``slots`` (by ``weights``, default all on the
    first)."""
    n = len(mesh.positions)
    joints = np.zeros((n, 4), np.uint16)
    joints[:, : len(slots)] = slots
    w = np.zeros((n, 4), np.float32)
    w[:, : len(slots)] = [1.0] if weights is None else weights
    return MeshData(
        mesh.positions, mesh.normals, mesh.uvs, mesh.indices, mesh.name, joints=joints, weights=w
    )


def arm_model() -> Model:
    """An animated two-node arm (the glTF writer's and the events' tests): a root and an arm
    node; palette: the root's skin slot, the arm's skin slot, and the arm again as a rigid
    slot (identity inverse bind), so slots 1 and 2 share a node."""
    skeleton = SkeletonData(
        ("root", "arm"),
        [-1, 0],
        [[0.0, 1.0, 0.0], [0.5, 0.0, 0.0]],
        [[0.0, 0.0, 0.0, 1.0]] * 2,
        [[1.0, 1.0, 1.0]] * 2,
        [0, 1, 1],
        [np.linalg.inv(translate(0, 1, 0)), np.linalg.inv(translate(0.5, 1, 0)), np.eye(4)],
    )
    cube = box(0.2, 0.2, 0.2)
    moved = lambda m, at: MeshData(m.positions + at, m.normals, m.uvs, m.indices, m.name)  # noqa: E731
    parts = [
        ModelPart(skinned(moved(cube, [0.0, 1.0, 0.0]), [0]), Material("body")),
        ModelPart(skinned(cube, [2]), Material("rigid")),
        ModelPart(skinned(moved(cube, [0.5, 1.0, 0.0]), [0, 1], [0.25, 0.75]), Material("blend")),
    ]
    times = np.array([0.0, 0.5, 1.0])
    turn = np.array(
        [[0, 0, 0, 1], [0, 0, np.sin(0.3), np.cos(0.3)], [0, 0, np.sin(0.6), np.cos(0.6)]]
    )
    cubic = np.zeros((3, 3, 3))
    cubic[:, 1] = [[0.5, 0.0, 0.0], [0.6, 0.1, 0.0], [0.5, 0.0, 0.0]]
    cubic[1, 0] = cubic[1, 2] = [0.2, 0.0, 0.0]
    clips = [
        AnimationClip("swing", [Channel(1, "rotation", Track(times, turn))]),
        AnimationClip(
            "mixed",
            [
                Channel(1, "translation", Track(times, cubic, "CUBICSPLINE")),
                Channel(0, "scale", Track(times[:2], [[1, 1, 1], [1, 2, 1]], "STEP")),
            ],
        ),
    ]
    return Model(parts, skeleton=skeleton, animations=clips)


def skin_vertices(model: Model, palette: np.ndarray, part: int = 0) -> np.ndarray:
    """Linear blend skinning on the CPU with our palette, as the vertex shader does it."""
    mesh = model.parts[part].mesh
    homogeneous = np.c_[mesh.positions.astype(np.float64), np.ones(len(mesh.positions))]
    blended = np.einsum("vk,vkij->vij", mesh.weights, palette[mesh.joints.astype(np.int64)])
    return np.einsum("vij,vj->vi", blended, homogeneous)[:, :3]


def rest_pose(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """A skinned model's rest pose: (world matrices, palette)."""
    world, palette = pose_matrices(model.skeleton, GroupPose.rest(model.skeleton, 1))
    return world[0], palette[0]


def run_example_headless(script: Path, out_flag: str, cwd: Path) -> None:
    """Run an example script headless for three frames, its picture written with
    ``out_flag``: it exits 0, warns of nothing, and draws something (not one flat colour)."""
    import subprocess
    import sys

    from PIL import Image

    out = cwd / f"{script.stem}.png"
    result = subprocess.run(
        [sys.executable, str(script), "--headless", "--frames", "3", out_flag, str(out)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert "warning" not in result.stderr.lower(), result.stderr[-2000:]
    pixels = np.asarray(Image.open(out).convert("RGB"), dtype=float)
    assert pixels.reshape(-1, 3).std(axis=0).mean() > 10
