"""Skeletons and animation clips of glTF 2.0 files: what ``gltf._Builder`` adds to a Model
whose file has skins or animations.

The skeleton holds every node posing needs to reproduce the file's world transforms: skin
joints, animation targets, the nodes that draw meshes, and all their ancestors, ordered
parents first, each with its rest-pose TRS (a node given as a matrix is decomposed). The
palette has one slot per joint of each skin, in file order (skin k's joint i is slot
``offset[k] + i``), then one slot per drawn node without a skin (identity inverse bind), so
every part is skinned: a skinned mesh's JOINTS_0 are moved by its skin's offset, and a rigid
part (a door, a windmill's sails) gets a copy of its mesh naming its node's slot with weight
1. At rest, a rigid slot's palette matrix is the node's world matrix, which is the part's
``matrix``; a part under no animated node simply never moves.

Animation channels keep glTF's key times as they are (a clip may start after 0); ``weights``
(morph target) channels are skipped. Everything the file gets wrong is an AssetError naming it.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from engine.animation.clip import AnimationClip, Channel
from engine.animation.sampling import INTERPOLATIONS, Track
from engine.animation.skeleton import SkeletonData, local_matrices, parents_first_order
from engine.assets import gltf_accessors as acc
from engine.assets.mesh import MeshData, ModelPart
from engine.errors import AssetError
from engine.math.quaternions import quat_normalize
from engine.math.transforms import decompose

if TYPE_CHECKING:
    from pathlib import Path

    from engine.assets.gltf import _Builder

_FLOAT = 5126
_PATH_WIDTH = {"translation": 3, "rotation": 4, "scale": 3}
# Rotation keys may be normalised integers; translation and scale keys are floats only.
_ROTATION_COMPONENTS = frozenset({_FLOAT, 5120, 5121, 5122, 5123})
_SKIPPED_PATHS = frozenset({"weights", "pointer"})
_TRS_TOLERANCE = 1e-4
_MAX_SLOTS = 65536  # joints are uint16


def normalised_weights(weights: np.ndarray, path: Path, what: str) -> np.ndarray:
    """WEIGHTS_0 (finite, as every float accessor is) rescaled to sum 1 per vertex; negative
    or all-zero weights are refused."""
    weights = np.asarray(weights, dtype=np.float64)
    if (weights < 0.0).any():
        vertex = int(np.flatnonzero((weights < 0.0).any(axis=1))[0])
        raise AssetError(path, f"{what}: vertex {vertex} has a negative weight")
    total = weights.sum(axis=1)
    if (total <= 1e-8).any():
        vertex = int(np.flatnonzero(total <= 1e-8)[0])
        raise AssetError(path, f"{what}: vertex {vertex} has all-zero weights")
    return (weights / total[:, None]).astype(np.float32)


class Rig:
    """Skeleton, palette, clips and re-skinned parts of one load (see the module docstring)."""

    def __init__(self, builder: _Builder, parent: dict[int, int]) -> None:
        self.builder = builder
        self.gltf = builder.gltf
        self.path = builder.path
        self.parent = parent
        self._times: dict[int, np.ndarray] = {}

    def apply(
        self, placed: list[tuple[int, list[ModelPart]]]
    ) -> tuple[SkeletonData | None, list[AnimationClip]]:
        """Build the skeleton and clips and re-skin ``placed`` (drawn node, its parts) in place;
        (None, []) when the file has neither skins nor animations."""
        skins = self.gltf.skins or []
        animations = self.gltf.animations or []
        if not skins and not animations:
            return None, []
        tracks = [self._animation(a, anim) for a, anim in enumerate(animations)]
        events = [self._events(a, anim) for a, anim in enumerate(animations)]
        rigid = [index for index, parts in placed if parts and self._node(index).skin is None]
        wanted = {j for skin in skins for j in skin.joints}
        wanted |= {node for _, channels in tracks for node, _, _ in channels}
        wanted |= set(rigid)
        if not wanted:
            return None, []
        order = self._order(wanted)
        node_at = {node: i for i, node in enumerate(order)}  # file node -> skeleton node
        joint_nodes, binds, offsets = [], [], []
        for k, skin in enumerate(skins):
            offsets.append(len(joint_nodes))
            joint_nodes += [node_at[j] for j in skin.joints]
            binds.append(self._inverse_binds(k, skin))
        rigid_slot = {}
        for index in rigid:
            rigid_slot[index] = len(joint_nodes)
            joint_nodes.append(node_at[index])
        binds.append(np.tile(np.eye(4), (len(rigid), 1, 1)))
        if len(joint_nodes) > _MAX_SLOTS:
            raise AssetError(
                self.path, f"{len(joint_nodes)} palette slots; at most {_MAX_SLOTS} fit JOINTS"
            )
        skeleton = SkeletonData(
            self._names(order),
            [node_at.get(self.parent.get(n, -1), -1) for n in order],
            *self._rest_pose(order),
            joint_nodes=np.array(joint_nodes, dtype=np.int64),
            inverse_binds=np.concatenate(binds),
            source=str(self.path),
        )
        self._reskin(placed, offsets, rigid_slot)
        clips = [self._clip(name, channels, node_at) for name, channels in tracks]
        for clip, marks in zip(clips, events, strict=True):
            clip.events = marks
        return skeleton, clips

    def _node(self, index: int) -> Any:
        return self.gltf.nodes[index]

    # --- hierarchy -----------------------------------------------------------------------

    def _order(self, wanted: set[int]) -> list[int]:
        """``wanted`` and all their ancestors, parents first (file order within a depth)."""
        nodes: set[int] = set()
        for index in wanted:
            while index is not None and index not in nodes:
                nodes.add(index)
                index = self.parent.get(index)
        ordered = sorted(nodes)
        local = {node: i for i, node in enumerate(ordered)}
        parents = [local.get(self.parent.get(node, -1), -1) for node in ordered]
        return [ordered[i] for i in parents_first_order(parents).tolist()]

    def _names(self, order: list[int]) -> list[str]:
        names: list[str] = []
        taken: set[str] = set()
        for index in order:
            name = self._node(index).name
            base = name if isinstance(name, str) and name else f"node{index}"
            name, n = base, 1
            while name in taken:
                n += 1
                name = f"{base}_{n}"
            taken.add(name)
            names.append(name)
        return names

    def _rest_pose(self, order: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        count = len(order)
        translations, scales = np.zeros((count, 3)), np.ones((count, 3))
        rotations = np.tile([0.0, 0.0, 0.0, 1.0], (count, 1))
        numbers = self.builder._numbers
        for i, index in enumerate(order):
            node = self._node(index)
            if node.matrix is not None:
                translations[i], rotations[i], scales[i] = self._decompose(index)
                continue
            if node.translation is not None:
                translations[i] = numbers(node.translation, 3, f"node {index} translation")
            if node.rotation is not None:
                rotation = numbers(node.rotation, 4, f"node {index} rotation")
                rotations[i] = quat_normalize(rotation)
            if node.scale is not None:
                scales[i] = numbers(node.scale, 3, f"node {index} scale")
        return translations, rotations, scales

    def _decompose(self, index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        matrix = self.builder._local_matrix(index)
        t, q, s = decompose(matrix)
        # Recomposed the way posing will compose it, so what we check is what gets drawn.
        error = float(np.abs(local_matrices(t[None], q[None], s[None])[0] - matrix).max())
        if error > _TRS_TOLERANCE * max(1.0, float(np.abs(matrix).max())):
            raise AssetError(
                self.path,
                f"node {index} matrix is not a translation, rotation and scale "
                f"(glTF requires it; off by {error:.3g} after decomposing)",
            )
        return t, q, s

    # --- palette and parts ---------------------------------------------------------------

    def _inverse_binds(self, k: int, skin: Any) -> np.ndarray:
        count = len(skin.joints)
        if skin.inverseBindMatrices is None:
            return np.tile(np.eye(4), (count, 1, 1))
        what = f"skin {k} inverseBindMatrices"
        matrices = self.builder.data.floats(skin.inverseBindMatrices, ("MAT4",), what)
        if len(matrices) < count:
            raise AssetError(
                self.path, f"{what} has fewer matrices than joints ({len(matrices)} < {count})"
            )
        # glTF stores matrices column-major: each row of 16 read row-major is the transpose.
        return matrices[:count].reshape(count, 4, 4).transpose(0, 2, 1).astype(np.float64)

    def _reskin(
        self,
        placed: list[tuple[int, list[ModelPart]]],
        offsets: list[int],
        rigid_slot: dict[int, int],
    ) -> None:
        copies: dict[tuple[int, str, int], MeshData] = {}
        for index, parts in placed:
            skin = self._node(index).skin
            for part in parts:
                mesh = part.mesh
                if skin is None:
                    slot = rigid_slot[index]
                    key = (id(mesh), "rigid", slot)
                    if key not in copies:
                        copies[key] = _rigid_copy(mesh, slot)
                elif mesh.joints is None:
                    raise AssetError(
                        self.path,
                        f"node {index} has skin {skin} but its mesh {mesh.name!r} has no "
                        "JOINTS_0/WEIGHTS_0",
                    )
                else:
                    key = (id(mesh), "skin", offsets[skin])
                    if key not in copies:
                        copies[key] = _offset_copy(mesh, offsets[skin])
                part.mesh = copies[key]

    # --- animations ----------------------------------------------------------------------

    def _animation(self, a: int, animation: Any) -> tuple[str, list[tuple[int, str, Track]]]:
        name = animation.name if isinstance(animation.name, str) and animation.name else None
        name = name or f"animation{a}"
        channels: list[tuple[int, str, Track]] = []
        samplers = animation.samplers or []
        for c, channel in enumerate(animation.channels or []):
            where = f"animation {a} ({name!r}) channel {c}"
            target = channel.target
            if target is None:
                raise AssetError(self.path, f"{where} has no target")
            path = target.path
            if path in _SKIPPED_PATHS:
                continue
            if path not in _PATH_WIDTH:
                raise AssetError(
                    self.path, f"{where} targets path {path!r}, not one of {sorted(_PATH_WIDTH)}"
                )
            if target.node is None:
                raise AssetError(self.path, f"{where} has no target node")
            acc.pick(self.gltf.nodes, target.node, f"{where} target", "node", self.path)
            if channel.sampler is None:
                raise AssetError(self.path, f"{where} has no sampler")
            holder = f"animation {a}"
            sampler = acc.pick(samplers, channel.sampler, where, "sampler", self.path, holder)
            track = self._track(sampler, path, f"{where} ({path}, sampler {channel.sampler})")
            channels.append((target.node, path, track))
        return name, channels

    def _events(self, a: int, animation: Any) -> list[tuple[float, str]]:
        """The animation's markers, ``extras.events``: ``[[time, name], ...]``, times in
        seconds from the clip's start (engine.animation.events). Absent: none."""
        extras = animation.extras if isinstance(animation.extras, dict) else {}
        marks = extras.get("events")
        if marks is None:
            return []
        where = f"animation {a} extras.events"
        if not isinstance(marks, list):
            raise AssetError(self.path, f"{where} is not a list of [time, name] pairs")
        events = []
        for m, mark in enumerate(marks):
            if not (
                isinstance(mark, list)
                and len(mark) == 2
                and isinstance(mark[0], int | float)
                and not isinstance(mark[0], bool)
                and isinstance(mark[1], str)
                and math.isfinite(mark[0])
                and mark[0] >= 0.0
            ):
                raise AssetError(
                    self.path, f"{where}[{m}] is {mark!r}, not [time >= 0 in seconds, name]"
                )
            events.append((float(mark[0]), mark[1]))
        return sorted(events)

    def _track(self, sampler: Any, path: str, where: str) -> Track:
        interpolation = sampler.interpolation or "LINEAR"
        if interpolation not in INTERPOLATIONS:
            raise AssetError(
                self.path,
                f"{where}: interpolation {interpolation!r} is not one of {list(INTERPOLATIONS)}",
            )
        if sampler.input is None or sampler.output is None:
            raise AssetError(self.path, f"{where}: the sampler needs both input and output")
        if sampler.input not in self._times:
            what = f"{where} input"
            self._check_components(sampler.input, frozenset({_FLOAT}), what)
            self._times[sampler.input] = self.builder.data.floats(
                sampler.input, ("SCALAR",), what
            ).reshape(-1)
        times = self._times[sampler.input]
        width = _PATH_WIDTH[path]
        kind = "VEC4" if width == 4 else "VEC3"
        allowed = _ROTATION_COMPONENTS if path == "rotation" else frozenset({_FLOAT})
        self._check_components(sampler.output, allowed, f"{where} output")
        values = self.builder.data.floats(sampler.output, (kind,), f"{where} output")
        keys = len(times)
        expected = 3 * keys if interpolation == "CUBICSPLINE" else keys
        if len(values) != expected:
            how = "3 x " if interpolation == "CUBICSPLINE" else ""
            raise AssetError(
                self.path,
                f"{where}: output has {len(values)} values, {interpolation} with {keys} key "
                f"times needs {how}{keys}",
            )
        try:
            return Track(times, values, interpolation)
        except ValueError as exc:
            raise AssetError(self.path, f"{where}: {exc}") from None

    def _check_components(self, index: Any, allowed: frozenset[int], what: str) -> None:
        accessor = acc.pick(self.gltf.accessors, index, what, "accessor", self.path)
        ctype = accessor.componentType
        if ctype not in allowed:
            raise AssetError(
                self.path, f"{what}: componentType {ctype!r} is not one of {sorted(allowed)}"
            )
        if ctype != _FLOAT and not accessor.normalized:
            raise AssetError(self.path, f"{what}: integer key values must be normalized")

    def _clip(
        self, name: str, channels: list[tuple[int, str, Track]], node_at: dict[int, int]
    ) -> AnimationClip:
        try:
            return AnimationClip(
                name, [Channel(node_at[node], path, track) for node, path, track in channels]
            )
        except ValueError as exc:
            raise AssetError(self.path, f"animation {name!r}: {exc}") from None


def _rigid_copy(mesh: MeshData, slot: int) -> MeshData:
    n = len(mesh.positions)
    joints = np.zeros((n, 4), np.uint16)
    joints[:, 0] = slot
    weights = np.zeros((n, 4), np.float32)
    weights[:, 0] = 1.0
    return replace(mesh, joints=joints, weights=weights)


def _offset_copy(mesh: MeshData, offset: int) -> MeshData:
    if offset == 0:
        return mesh
    return replace(mesh, joints=(mesh.joints.astype(np.int64) + offset).astype(np.uint16))
