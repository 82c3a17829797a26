"""Colliders in the world: each entity's Collider placed by its world matrix, as arrays.

Every shape is reduced to what kinematic collision and rays need, in numpy over all
colliders at once: a kind (0 sphere, 1 capsule, 2 box), a world centre, a radius (spheres
and capsules), the capsule's half segment along the entity's up axis, the box's world axes
and half-extents, and the world box (lo, hi) round each shape for the broad phase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.mesh import Model
from engine.components.collider import Collider
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.world import World

SPHERE, CAPSULE, BOX = 0, 1, 2
_KINDS = {"sphere": SPHERE, "capsule": CAPSULE, "box": BOX}


@dataclass(slots=True)
class WorldShapes:
    """Colliders' world shapes, one row each (see the module's notes)."""

    entity: np.ndarray  # (N,) int64
    kind: np.ndarray  # (N,) int8
    trigger: np.ndarray  # (N,) bool
    center: np.ndarray  # (N, 3)
    radius: np.ndarray  # (N,)
    half_segment: np.ndarray  # (N, 3): a capsule's centre to the centre of a cap
    axes: np.ndarray  # (N, 3, 3): a box's unit world axes, as columns
    half: np.ndarray  # (N, 3): a box's half-extents along them
    lo: np.ndarray  # (N, 3) world box round the shape
    hi: np.ndarray  # (N, 3)

    def __len__(self) -> int:
        return len(self.entity)

    def take(self, rows: np.ndarray) -> WorldShapes:
        """The shapes at ``rows`` only."""
        return WorldShapes(*(getattr(self, name)[rows] for name in self.__slots__))


def model_box(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """Model-space (lo, hi) corners of the box round every part, each placed by its matrix."""
    los, his = [], []
    for part in model.parts:
        positions = part.mesh.positions
        if not len(positions):
            continue
        corners = np.array(np.meshgrid(*zip(positions.min(0), positions.max(0), strict=True)))
        corners = corners.reshape(3, -1).T
        placed = corners @ part.matrix[:3, :3].T.astype(np.float64) + part.matrix[:3, 3]
        los.append(placed.min(0))
        his.append(placed.max(0))
    if not los:
        return np.zeros(3), np.zeros(3)
    return np.min(los, axis=0), np.max(his, axis=0)


def _local_shape(c: Collider, model: Model | None) -> tuple[float, ...]:
    """(kind, centre xyz, radius, height, size xyz) of one collider on ``model``."""
    center, size, radius, height = np.zeros(3), np.ones(3), 0.5, 1.0
    if model is not None:
        lo, hi = model_box(model)
        extent = np.maximum(hi - lo, 1e-3)
        center, size, height = (lo + hi) * 0.5, extent, float(extent[1])
        radius = float(extent.max() if c.shape == "sphere" else max(extent[0], extent[2])) * 0.5
    center = c.center if c.center is not None else center
    size = c.size if c.size is not None else size
    radius = c.radius if c.radius is not None else radius
    height = c.height if c.height is not None else height
    return (_KINDS[c.shape], *center, radius, height, *size)


def local_shapes(colliders: list[Collider], renderers: list[MeshRenderer | None]):
    """Model-space (kind, centre, radius, height, size) arrays, the missing dimensions taken
    from each model's box (see :class:`Collider`); worked out once per collider and model
    pair, as a forest shares a few of each."""
    models = [None if r is None else r.model for r in renderers]
    keys = list(zip(map(id, colliders), map(id, models), strict=True))
    unique: dict[tuple[int, int], int] = {}
    rows = []
    for key, c, m in zip(keys, colliders, models, strict=True):
        if key not in unique:
            unique[key] = len(rows)
            rows.append(_local_shape(c, m))
    table = np.array(rows, dtype=np.float64).reshape(-1, 9)
    local = table[[unique[k] for k in keys]] if keys else table
    kind = local[:, 0].astype(np.int8)
    return kind, local[:, 1:4], local[:, 4], local[:, 5], local[:, 6:9]


def world_shapes(world: World, entities: list[int]) -> WorldShapes:
    """The world shapes of ``entities`` (each with a Transform and a Collider), with world
    matrices as of the last TransformSystem step."""
    colliders = world.components_of(entities, Collider)
    drawn = set(world.entities_with(MeshRenderer))
    renderers: list[MeshRenderer | None] = [None] * len(entities)
    with_model = [i for i, e in enumerate(entities) if e in drawn]
    found = world.components_of([entities[i] for i in with_model], MeshRenderer)
    for i, renderer in zip(with_model, found, strict=True):
        renderers[i] = renderer
    kind, center, radius, height, size = local_shapes(colliders, renderers)
    rows = world.transforms.rows_of(entities)
    matrices = world.transforms.world[rows].astype(np.float64)
    basis, translation = matrices[:, :3, :3], matrices[:, :3, 3]
    scales = np.linalg.norm(basis, axis=1)  # (N, 3): each axis's scale
    axes = basis / np.maximum(scales[:, None, :], 1e-12)
    world_center = np.einsum("nij,nj->ni", basis, center) + translation
    up_scale, side_scale = scales[:, 1], np.maximum(scales[:, 0], scales[:, 2])
    world_radius = np.where(kind == SPHERE, radius * scales.max(axis=1), radius * side_scale)
    world_radius = np.where(
        kind == CAPSULE, np.minimum(world_radius, height * up_scale * 0.5), world_radius
    )
    reach = np.maximum(height * up_scale * 0.5 - world_radius, 0.0)
    half_segment = np.where((kind == CAPSULE)[:, None], axes[:, :, 1] * reach[:, None], 0.0)
    half = size * 0.5 * scales
    box_reach = np.einsum("nij,nj->ni", np.abs(axes), half)
    round_reach = np.abs(half_segment) + world_radius[:, None]
    extent = np.where((kind == BOX)[:, None], box_reach, round_reach)
    return WorldShapes(
        entity=np.asarray(entities, dtype=np.int64),
        kind=kind,
        trigger=np.array([c.trigger for c in colliders], dtype=bool),
        center=world_center,
        radius=world_radius,
        half_segment=half_segment,
        axes=axes,
        half=half,
        lo=world_center - extent,
        hi=world_center + extent,
    )


def collider_entities(world: World, exclude: type | None = None) -> list[int]:
    """Entities with a Transform and a Collider, sorted (and without ``exclude``'s)."""
    entities = world.entities_with(Transform, Collider)
    if exclude is not None:
        skip = set(world.entities_with(exclude))
        entities = [e for e in entities if e not in skip]
    return sorted(entities)
