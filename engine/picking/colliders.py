"""Where a ray meets the solid Colliders: spheres, capsules and boxes, all at once in numpy.

Each shape gives the distance at which the ray enters it (inf where it misses, or starts
inside it: a ray cast from within a collider passes out of it, as from within a mesh's box);
the nearest wins, and its normal is the shape's surface normal there. The shapes are the
collision system's (:class:`engine.collision.StaticColliders`, over every collider), kept
per world between rays.
"""

from __future__ import annotations

from weakref import WeakKeyDictionary

import numpy as np

from engine.collision.shapes import BOX, CAPSULE, SPHERE, WorldShapes
from engine.collision.statics import StaticColliders
from engine.picking.bodies import BodyHit
from engine.world import World


def _sphere_enter(origin, direction, center, radius) -> np.ndarray:
    offset = origin - center
    b = offset @ direction
    c = np.einsum("ij,ij->i", offset, offset) - radius * radius
    disc = b * b - c
    enter = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc >= 0.0) & (c > 0.0) & (enter >= 0.0), enter, np.inf)


def _capsule_enter(origin, direction, shapes: WorldShapes) -> np.ndarray:
    """Entry into each capsule: its side (a cylinder round the segment) or a cap."""
    a = shapes.center - shapes.half_segment
    axis = 2.0 * shapes.half_segment
    length2 = np.maximum(np.einsum("ij,ij->i", axis, axis), 1e-12)
    offset = origin - a
    ad, ao = axis @ direction, np.einsum("ij,ij->i", axis, offset)
    qa = length2 - ad * ad
    qb = length2 * (offset @ direction) - ao * ad
    qc = length2 * np.einsum("ij,ij->i", offset, offset) - ao * ao - shapes.radius**2 * length2
    disc = qb * qb - qa * qc
    with np.errstate(divide="ignore", invalid="ignore"):
        side = (-qb - np.sqrt(np.maximum(disc, 0.0))) / qa
    along = (ao + side * ad) / length2
    side_ok = (disc >= 0.0) & (qa > 1e-12) & (side >= 0.0) & (along >= 0.0) & (along <= 1.0)
    caps = np.minimum(
        _sphere_enter(origin, direction, a, shapes.radius),
        _sphere_enter(origin, direction, a + axis, shapes.radius),
    )
    enter = np.where(side_ok, side, caps)
    inside = _segment_distance(origin[None], a, axis, length2) < shapes.radius
    return np.where(inside, np.inf, enter)


def _segment_distance(points, a, axis, length2) -> np.ndarray:
    share = np.clip(np.einsum("ij,ij->i", points - a, axis) / length2, 0.0, 1.0)
    return np.linalg.norm(points - (a + axis * share[:, None]), axis=1)


def _box_enter(origin, direction, shapes: WorldShapes) -> np.ndarray:
    local_origin = np.einsum("nji,nj->ni", shapes.axes, origin - shapes.center)
    local_dir = np.einsum("nji,j->ni", shapes.axes, direction)
    half = shapes.half
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (-half - local_origin) / local_dir, (half - local_origin) / local_dir
    flat = local_dir == 0.0
    within = np.abs(local_origin) <= half
    near = np.where(flat, np.where(within, -np.inf, np.inf), np.minimum(t1, t2))
    far = np.where(flat, np.where(within, np.inf, -np.inf), np.maximum(t1, t2))
    enter, leave = near.max(axis=1), far.min(axis=1)
    return np.where((enter <= leave) & (enter >= 0.0), enter, np.inf)


def _normal(shapes: WorldShapes, k: int, point: np.ndarray) -> np.ndarray:
    kind = int(shapes.kind[k])
    center = shapes.center[k]
    if kind == SPHERE:
        normal = point - center
    elif kind == CAPSULE:
        a, axis = center - shapes.half_segment[k], 2.0 * shapes.half_segment[k]
        share = np.clip((point - a) @ axis / max(float(axis @ axis), 1e-12), 0.0, 1.0)
        normal = point - (a + axis * share)
    else:
        local = shapes.axes[k].T @ (point - center)
        face = int(np.argmax(np.abs(local) / np.maximum(shapes.half[k], 1e-12)))
        normal = shapes.axes[k][:, face] * np.sign(local[face])
    return normal / max(float(np.linalg.norm(normal)), 1e-12)


_CACHES: WeakKeyDictionary[World, StaticColliders] = WeakKeyDictionary()


def solid_shapes(world: World) -> WorldShapes | None:
    """The world's solid (not trigger) colliders, characters' too; None when there are
    none. Kept per world between rays until colliders come, go or move."""
    cache = _CACHES.get(world)
    if cache is None:
        cache = _CACHES[world] = StaticColliders()
    cache.refresh(world)
    return cache.solid.shapes if cache.solid is not None else None


def hit_colliders(
    world: World, origin: np.ndarray, direction: np.ndarray, far: float
) -> BodyHit | None:
    """The ray's first hit on a solid Collider within ``far``, or None."""
    shapes = solid_shapes(world)
    if shapes is None:
        return None
    enter = np.full(len(shapes), np.inf)
    for kind, test in (
        (SPHERE, lambda s: _sphere_enter(origin, direction, s.center, s.radius)),
        (CAPSULE, lambda s: _capsule_enter(origin, direction, s)),
        (BOX, lambda s: _box_enter(origin, direction, s)),
    ):
        rows = np.flatnonzero(shapes.kind == kind)
        if len(rows):
            enter[rows] = test(shapes.take(rows))
    k = int(np.argmin(enter))
    if not enter[k] <= far:
        return None
    distance = float(enter[k])
    point = origin + distance * direction
    return BodyHit(int(shapes.entity[k]), distance, point, _normal(shapes, k, point))
