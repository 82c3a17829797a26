"""A skeleton as arrays: node hierarchy, rest pose and skin palette, with vectorised posing.

A skeleton's *nodes* are every node an animation can move: the joints of its skins, their
ancestors, and the rigid parts of an animated model. Nodes are ordered parents first, so the
global matrices are one batched matrix product per depth level (a few for a character), for
every character of a group at once. The skin *palette* is what vertices index: slot p is node
``joint_nodes[p]`` times ``inverse_binds[p]``; a rigid part of an animated model is a slot with
an identity inverse bind whose vertices all name it with weight 1.

Matrices are row-major numpy for column vectors (``world = M @ [x, y, z, 1]``), as everywhere.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.errors import AssetError
from engine.transform_store import compose_matrices


def parents_first_order(parents: list[int] | np.ndarray) -> np.ndarray:
    """A permutation putting every node after its parent (breadth first from the roots),
    for loaders whose files list nodes in any order. Raises ValueError on a cycle."""
    parents = np.asarray(parents, dtype=np.int64)
    count = len(parents)
    children: dict[int, list[int]] = {}
    for node, parent in enumerate(parents.tolist()):
        children.setdefault(parent, []).append(node)
    order: list[int] = []
    frontier = children.get(-1, [])
    while frontier:
        order += frontier
        frontier = [c for node in frontier for c in children.get(node, [])]
    if len(order) != count:
        raise ValueError("the node hierarchy has a cycle or a parent out of range")
    return np.array(order, dtype=np.int64)


@dataclass(eq=False, slots=True)
class SkeletonData:
    """What a model's skeleton is, shared by every character of that model (never mutated).

    ``parents[j] < j`` (or -1 for a root); ``translations`` (J, 3), ``rotations`` (J, 4, xyzw)
    and ``scales`` (J, 3) are the rest pose's local transforms; ``joint_nodes`` (P,) and
    ``inverse_binds`` (P, 4, 4) are the skin palette. ``source`` names the file for errors.
    """

    names: tuple[str, ...]
    parents: np.ndarray
    translations: np.ndarray
    rotations: np.ndarray
    scales: np.ndarray
    joint_nodes: np.ndarray
    inverse_binds: np.ndarray
    source: str = "<generated>"
    levels: list[np.ndarray] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.names = tuple(self.names)
        count = len(self.names)
        self.parents = np.asarray(self.parents, dtype=np.int64).reshape(-1)
        self.translations = _rows(self.translations, count, 3, "translations", self.source)
        self.rotations = _rows(self.rotations, count, 4, "rotations", self.source)
        self.scales = _rows(self.scales, count, 3, "scales", self.source)
        self.joint_nodes = np.asarray(self.joint_nodes, dtype=np.int64).reshape(-1)
        binds = np.asarray(self.inverse_binds, dtype=np.float64)
        self.inverse_binds = binds.reshape(len(self.joint_nodes), 4, 4)
        if count == 0:
            raise AssetError(self.source, "a skeleton needs at least one node")
        if len(set(self.names)) != count:
            raise AssetError(self.source, "skeleton node names must be unique")
        if len(self.parents) != count:
            raise AssetError(self.source, f"{len(self.parents)} parents for {count} nodes")
        indices = np.arange(count)
        if np.any((self.parents >= indices) | (self.parents < -1)):
            bad = int(np.flatnonzero((self.parents >= indices) | (self.parents < -1))[0])
            raise AssetError(
                self.source, f"node {self.names[bad]!r} is not after its parent (parents first)"
            )
        if len(self.joint_nodes) and (
            self.joint_nodes.min() < 0 or self.joint_nodes.max() >= count
        ):
            raise AssetError(self.source, f"a skin joint is not one of the {count} nodes")
        if not np.isfinite(self.inverse_binds).all():
            raise AssetError(self.source, "inverse bind matrices must be finite")
        self.levels = _levels(self.parents)

    @property
    def node_count(self) -> int:
        return len(self.names)

    @property
    def palette_size(self) -> int:
        return len(self.joint_nodes)

    def __repr__(self) -> str:
        """Source and sizes; the rest pose and binds are arrays."""
        return f"SkeletonData({self.source!r}, {self.node_count} nodes, {self.palette_size} joints)"

    def index(self, name: str) -> int:
        """The node called ``name``; KeyError lists the names when there is none."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no node {name!r} in the skeleton; it has {list(self.names)}") from None

    def rest_pose(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Copies of the rest pose's (translations, rotations, scales)."""
        return self.translations.copy(), self.rotations.copy(), self.scales.copy()


def _rows(values, count: int, width: int, what: str, source: str) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.shape != (count, width):
        raise AssetError(source, f"skeleton {what} must be ({count}, {width}), got {array.shape}")
    if not np.isfinite(array).all():
        raise AssetError(source, f"skeleton {what} must be finite")
    return array


def _levels(parents: np.ndarray) -> list[np.ndarray]:
    """Node indices grouped by depth: level 0 the roots, level d those whose parent is in
    level d - 1. Nodes of one level are posed in one batched product."""
    depth = np.zeros(len(parents), dtype=np.int64)
    for node, parent in enumerate(parents.tolist()):
        if parent >= 0:
            depth[node] = depth[parent] + 1
    return [np.flatnonzero(depth == d) for d in range(int(depth.max(initial=0)) + 1)]


def local_matrices(
    translations: np.ndarray, rotations: np.ndarray, scales: np.ndarray
) -> np.ndarray:
    """T @ R @ S for poses (..., J, 3/4/3): (..., J, 4, 4), float64."""
    lead = translations.shape[:-1]
    flat = compose_matrices(
        translations.reshape(-1, 3), rotations.reshape(-1, 4), scales.reshape(-1, 3), np.float64
    )
    return flat.reshape(*lead, 4, 4)


def global_matrices(skeleton: SkeletonData, local: np.ndarray) -> np.ndarray:
    """Model-space matrices of every node from local ones (N, J, 4, 4): one product per
    depth level for all N poses, parent @ local."""
    out = np.empty_like(local)
    roots = skeleton.levels[0]
    out[:, roots] = local[:, roots]
    parents = skeleton.parents
    for level in skeleton.levels[1:]:
        out[:, level] = out[:, parents[level]] @ local[:, level]
    return out


def palette_matrices(skeleton: SkeletonData, globals_: np.ndarray) -> np.ndarray:
    """Skin matrices (N, P, 4, 4): each palette slot's node times its inverse bind."""
    return globals_[:, skeleton.joint_nodes] @ skeleton.inverse_binds
