"""Where a ray meets the entities: their world boxes first, all at once, then triangles.

Broad phase: every entity with a Transform and a visible MeshRenderer gets the world box of
its model (the model-space box of all its parts, turned by the entity's world matrix: centre
moved, half-extents through ``|R|``), and one vectorised slab test over all of them gives
where the ray enters each box. Narrow phase: nearest box first, the ray is taken into that
entity's model space and tested against the triangles of its parts (Moller-Trumbore over all
of a mesh's triangles at once); the first triangle hit nearer than every box still ahead
wins. So a click through the gap between a tree's branches reaches what is behind it, and the
normal is the surface's. A box the ray starts inside is passed through (a ray cast from an
entity does not hit the entity itself). Skinned meshes are tested in their rest pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.mesh import Model
from engine.collision.shapes import model_box
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.world import World

_EPSILON = 1e-9


@dataclass(frozen=True, slots=True)
class BodyHit:
    """A ray's hit on an entity: how far along the ray, where, and the surface's normal."""

    entity: int
    distance: float
    point: np.ndarray
    normal: np.ndarray


def world_boxes(
    world: World, entities: np.ndarray, renderers: list[MeshRenderer]
) -> tuple[np.ndarray, np.ndarray]:
    """World (lo, hi) boxes (N, 3) of ``entities``' models under their world matrices."""
    boxes: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    lo_local = np.empty((len(entities), 3))
    hi_local = np.empty((len(entities), 3))
    for i, renderer in enumerate(renderers):
        key = id(renderer.model)
        if key not in boxes:
            boxes[key] = model_box(renderer.model)
        lo_local[i], hi_local[i] = boxes[key]
    matrices = world.transforms.world[world.transforms.rows_of(entities)].astype(np.float64)
    rotation, translation = matrices[:, :3, :3], matrices[:, :3, 3]
    centre = np.einsum("nij,nj->ni", rotation, (lo_local + hi_local) * 0.5) + translation
    half = np.einsum("nij,nj->ni", np.abs(rotation), (hi_local - lo_local) * 0.5)
    return centre - half, centre + half


def slab_distances(
    origin: np.ndarray, direction: np.ndarray, lo: np.ndarray, hi: np.ndarray, far: float
) -> np.ndarray:
    """Where the ray enters each box (N,), inf where it misses it within ``far`` or starts
    inside it."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = 1.0 / direction
        t1, t2 = (lo - origin) * inverse, (hi - origin) * inverse
    flat = direction == 0.0
    inside_slab = (origin >= lo) & (origin <= hi)
    near = np.where(flat, np.where(inside_slab, -np.inf, np.inf), np.minimum(t1, t2))
    away = np.where(flat, np.where(inside_slab, np.inf, -np.inf), np.maximum(t1, t2))
    enter, leave = near.max(axis=1), away.min(axis=1)
    hit = (enter <= leave) & (enter >= 0.0) & (enter <= far)
    return np.where(hit, enter, np.inf)


def ray_triangles(
    origin: np.ndarray, direction: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> tuple[float, int]:
    """Nearest positive hit distance of the ray on triangles (a, b, c) (each (M, 3)), both
    sides counted, and that triangle's index; (inf, -1) on a miss."""
    e1, e2 = b - a, c - a
    p = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > _EPSILON
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origin - a
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ direction) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    good = ok & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & (t > _EPSILON)
    if not good.any():
        return np.inf, -1
    index = int(np.argmin(np.where(good, t, np.inf)))
    return float(t[index]), index


def hit_model(
    model: Model, matrix: np.ndarray, origin: np.ndarray, direction: np.ndarray
) -> tuple[float, np.ndarray] | None:
    """(world distance, world normal facing the ray) of the ray's first hit on ``model``'s
    triangles placed by world ``matrix``, or None."""
    best: tuple[float, np.ndarray] | None = None
    for part in model.parts:
        mesh = part.mesh
        if not len(mesh.indices):
            continue
        placed = matrix @ part.matrix.astype(np.float64)
        try:
            inverse = np.linalg.inv(placed)
        except np.linalg.LinAlgError:  # a zero scale: nothing to hit
            continue
        local_origin = inverse[:3, :3] @ origin + inverse[:3, 3]
        local_dir = inverse[:3, :3] @ direction  # not normalised: t stays the world distance
        tri = mesh.positions[mesh.indices.reshape(-1, 3)].astype(np.float64)
        t, index = ray_triangles(local_origin, local_dir, tri[:, 0], tri[:, 1], tri[:, 2])
        if index < 0 or (best is not None and t >= best[0]):
            continue
        a, b, c = tri[index]
        normal = inverse[:3, :3].T @ np.cross(b - a, c - a)  # the inverse transpose
        normal /= max(np.linalg.norm(normal), _EPSILON)
        best = (t, -normal if normal @ direction > 0 else normal)
    return best


def hit_bodies(
    world: World, origin: np.ndarray, direction: np.ndarray, far: float, precise: bool = True
) -> BodyHit | None:
    """The ray's first hit on an entity with a Transform and a visible MeshRenderer within
    ``far`` (its box only, when not ``precise``), or None."""
    entities = np.array(world.entities_with(Transform, MeshRenderer), dtype=np.int64)
    if not len(entities):
        return None
    renderers = world.components_of(entities.tolist(), MeshRenderer)
    shown = np.array([r.visible for r in renderers], dtype=bool)
    entities = entities[shown]
    renderers = [r for r, s in zip(renderers, shown, strict=True) if s]
    if not len(entities):
        return None
    lo, hi = world_boxes(world, entities, renderers)
    enter = slab_distances(origin, direction, lo, hi, far)
    order = np.argsort(enter, kind="stable")
    order = order[np.isfinite(enter[order])]
    best: BodyHit | None = None
    for k in order.tolist():
        if best is not None and enter[k] >= best.distance:
            break  # every box left starts beyond the hit
        entity = int(entities[k])
        if not precise:
            return _box_hit(entity, float(enter[k]), origin, direction, lo[k], hi[k])
        matrix = world.transforms.world[world.transforms.row_of(entity)].astype(np.float64)
        found = hit_model(renderers[k].model, matrix, origin, direction)
        if found is not None and found[0] <= far and (best is None or found[0] < best.distance):
            best = BodyHit(entity, found[0], origin + found[0] * direction, found[1])
    return best


def _box_hit(entity, distance, origin, direction, lo, hi) -> BodyHit:
    point = origin + distance * direction
    gaps = np.concatenate([np.abs(point - lo), np.abs(point - hi)])
    face = int(np.argmin(gaps))
    normal = np.zeros(3)
    normal[face % 3] = -1.0 if face < 3 else 1.0
    return BodyHit(entity, distance, point, normal)
