"""glTF skeletons and clips from real files (../shared/testdata), posed against an
independent computation: pygltflib and plain numpy, nothing of the engine's animation code."""

from __future__ import annotations

import base64
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pygltflib import GLTF2

from engine.animation.posing import pose_at
from engine.assets.gltf import load_gltf
from tests.conftest import require_testdata
from tests.helpers import rest_pose, skin_vertices

SKINNED = "gltf/skinned"


# --- real files, against an independent computation ----------------------------------------


class _Reference:
    """A glTF file read with pygltflib alone, posed with plain numpy: key lookup, lerp and
    slerp per channel, local matrices from TRS, parents multiplied down the hierarchy."""

    def __init__(self, path: Path) -> None:
        self.gltf = GLTF2.load(str(path))
        self.blob = self.gltf.binary_blob()

    def buffer(self, index: int) -> bytes:
        uri = self.gltf.buffers[index].uri
        if uri is None:
            return self.blob
        return base64.b64decode(uri.split(",", 1)[1])

    def read(self, index: int) -> np.ndarray:
        accessor = self.gltf.accessors[index]
        view = self.gltf.bufferViews[accessor.bufferView]
        dtype = {5126: "<f4", 5123: "<u2", 5121: "<u1"}[accessor.componentType]
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[accessor.type]
        size = np.dtype(dtype).itemsize * width
        stride = view.byteStride or size
        data = self.buffer(view.buffer)
        start = (view.byteOffset or 0) + (accessor.byteOffset or 0)
        rows = [
            np.frombuffer(data, dtype, width, start + i * stride) for i in range(accessor.count)
        ]
        return np.array(rows, np.float64)

    @staticmethod
    def _slerp(a: np.ndarray, b: np.ndarray, u: float) -> np.ndarray:
        a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
        dot = float(a @ b)
        if dot < 0:
            b, dot = -b, -dot
        if dot > 1 - 1e-12:
            return a
        theta = np.arccos(min(dot, 1.0))
        out = (np.sin((1 - u) * theta) * a + np.sin(u * theta) * b) / np.sin(theta)
        return out / np.linalg.norm(out)

    def _sample(self, sampler: Any, path: str, t: float) -> np.ndarray:
        assert sampler.interpolation in (None, "LINEAR")  # what these files use
        times, values = self.read(sampler.input)[:, 0], self.read(sampler.output)
        if t <= times[0]:
            return values[0]
        if t >= times[-1]:
            return values[-1]
        k = int(np.nonzero(times <= t)[0][-1])
        u = (t - times[k]) / (times[k + 1] - times[k])
        if path == "rotation":
            return self._slerp(values[k], values[k + 1], u)
        return values[k] * (1 - u) + values[k + 1] * u

    @staticmethod
    def _matrix(t: Any, r: Any, s: Any) -> np.ndarray:
        x, y, z, w = np.asarray(r, np.float64) / np.linalg.norm(r)
        rotation = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        m = np.eye(4)
        m[:3, :3] = rotation @ np.diag(s)
        m[:3, 3] = t
        return m

    def world(self, animation: int, t: float) -> dict[int, np.ndarray]:
        """Every node's world matrix at time ``t`` of an animation."""
        pose: dict[tuple[int, str], np.ndarray] = {}
        anim = self.gltf.animations[animation]
        for channel in anim.channels:
            target = channel.target
            sampler = anim.samplers[channel.sampler]
            pose[target.node, target.path] = self._sample(sampler, target.path, t)
        local = {}
        for i, node in enumerate(self.gltf.nodes):
            if node.matrix is not None:
                assert not any(n == i for n, _ in pose)  # an animated node has no matrix
                local[i] = np.array(node.matrix, np.float64).reshape(4, 4).T
                continue
            t_ = pose.get((i, "translation"), node.translation or [0, 0, 0])
            r_ = pose.get((i, "rotation"), node.rotation or [0, 0, 0, 1])
            s_ = pose.get((i, "scale"), node.scale or [1, 1, 1])
            local[i] = self._matrix(t_, r_, s_)
        parent = {c: i for i, node in enumerate(self.gltf.nodes) for c in node.children or []}
        world: dict[int, np.ndarray] = {}

        def resolve(i: int) -> np.ndarray:
            if i not in world:
                world[i] = local[i] if i not in parent else resolve(parent[i]) @ local[i]
            return world[i]

        for i in range(len(self.gltf.nodes)):
            resolve(i)
        return world

    def name(self, index: int) -> str:
        return self.gltf.nodes[index].name or f"node{index}"

    def skinned(self, world: dict[int, np.ndarray], vertices: list[int]) -> np.ndarray:
        """Skin some vertices of the first skinned node's first primitive."""
        node = next(n for n in self.gltf.nodes if n.skin is not None)
        skin = self.gltf.skins[node.skin]
        attrs = self.gltf.meshes[node.mesh].primitives[0].attributes
        positions, joints = self.read(attrs.POSITION), self.read(attrs.JOINTS_0).astype(int)
        weights = self.read(attrs.WEIGHTS_0)
        binds = self.read(skin.inverseBindMatrices).reshape(-1, 4, 4).transpose(0, 2, 1)
        out = []
        for v in vertices:
            total = np.zeros(4)
            for j, w in zip(joints[v], weights[v] / weights[v].sum(), strict=True):
                total += w * (world[skin.joints[j]] @ binds[j] @ np.append(positions[v], 1.0))
            out.append(total[:3])
        return np.array(out)


@pytest.mark.parametrize(("name", "time"), [("RiggedSimple.glb", 1.0), ("SimpleSkin.gltf", 2.3)])
def test_real_skin_poses_like_an_independent_computation(name: str, time: float) -> None:
    path = require_testdata() / SKINNED / name
    model = load_gltf(path)
    reference = _Reference(path)
    skeleton = model.skeleton
    assert skeleton is not None and len(model.animations) == 1
    node_world, palette = pose_at(skeleton, model.animations, 0, time)
    expected = reference.world(0, time)
    by_name = {reference.name(i): m for i, m in expected.items()}
    assert set(skeleton.names) <= set(by_name)
    for j, node in enumerate(skeleton.names):
        assert np.allclose(node_world[j][:3, 3], by_name[node][:3, 3], atol=1e-5), node
        assert np.allclose(node_world[j], by_name[node], atol=1e-5), node
    # The clip really moves something: the posed joints are not all at rest.
    rest, _ = rest_pose(model)
    assert np.abs(rest - node_world).max() > 1e-2
    mesh = model.parts[0].mesh
    vertices = np.linspace(0, len(mesh.positions) - 1, 7).astype(int).tolist()
    ours = skin_vertices(model, palette)[vertices]
    assert np.allclose(ours, reference.skinned(expected, vertices), atol=1e-5)


def test_rigged_simple_structure() -> None:
    model = load_gltf(require_testdata() / SKINNED / "RiggedSimple.glb")
    skeleton = model.skeleton
    # Z_UP and Armature, given as matrices, sit above the two bones; Bone is a matrix too.
    assert skeleton.names == ("Z_UP", "Armature", "Bone", "Bone.001")
    assert skeleton.parents.tolist() == [-1, 0, 1, 2]
    assert [skeleton.names[n] for n in skeleton.joint_nodes] == ["Bone", "Bone.001"]
    (clip,) = model.animations
    assert clip.name == "animation0"
    assert clip.channels[0].track.times[0] == pytest.approx(0.0416666, abs=1e-6)  # not 0
    (part,) = model.parts
    _, palette = rest_pose(model)  # the rest pose is the bind pose: palette == part matrix
    assert np.allclose(palette, part.matrix, atol=1e-5)


def test_fox_loads_its_three_clips_and_poses() -> None:
    model = load_gltf(require_testdata() / SKINNED / "Fox.glb")
    skeleton = model.skeleton
    assert [c.name for c in model.animations] == ["Survey", "Walk", "Run"]
    assert skeleton.names[:2] == ("root", "_rootJoint")  # a plain node above the joints
    assert skeleton.node_count == 25 and skeleton.palette_size == 24
    (part,) = model.parts
    assert part.mesh.joints.max() < 24
    _, rest_palette = rest_pose(model)
    rest = skin_vertices(model, rest_palette)
    bind = (part.matrix @ np.c_[part.mesh.positions, np.ones(len(rest))].T).T[:, :3]
    assert np.allclose(rest, bind, atol=1e-3)  # the rest pose is the bind pose
    moved = []
    for clip in model.animations:
        node_world, palette = pose_at(skeleton, model.animations, clip.name, clip.duration / 2)
        assert np.isfinite(node_world).all() and palette.shape == (24, 4, 4)
        skinned = skin_vertices(model, palette)
        moved.append(float(np.abs(skinned - rest).max()))
    assert min(moved) > 1.0  # every clip moves some vertex by more than a unit
