"""Raycasts and picking: the nearest thing along a ray, and what is under a screen pixel.

``world.raycast(origin, direction)`` (or :func:`raycast`) tests the terrains' heights
(:mod:`engine.picking.ground`) and the entities' boxes and triangles
(:mod:`engine.picking.bodies`) and returns the nearest hit as a :class:`RaycastHit`.
:func:`pick` turns a pixel into the ray through it from the active camera; ``app.pick(x, y)``
is that on the App's world. All of it is numpy on the world's data: no GL, so it works in a
test on a fake world, and before the first frame (world matrices are brought up to date
first).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.cameras import active_camera
from engine.components.camera import Camera
from engine.components.terrain import Terrain
from engine.components.transform import Transform
from engine.math.matrices import perspective
from engine.picking.bodies import hit_bodies
from engine.picking.colliders import hit_colliders
from engine.picking.ground import hit_terrain
from engine.resources import Viewport
from engine.screen import to_ndc
from engine.world import World

DEFAULT_MAX_DISTANCE = 1000.0
Vector = tuple[float, float, float] | np.ndarray


@dataclass(frozen=True, slots=True)
class RaycastHit:
    """What a ray hit first.

    ``entity`` is the entity hit, or None where the ray met the ground (``terrain`` is then
    the Terrain's entity); ``point`` the world point, ``distance`` how far along the ray it
    is, and ``normal`` the unit normal of the surface there, facing the ray.
    """

    entity: int | None
    point: np.ndarray
    distance: float
    normal: np.ndarray
    terrain: int | None = None

    @property
    def is_ground(self) -> bool:
        """True where the ray met a terrain rather than an entity."""
        return self.entity is None


def _unit(direction: Vector) -> np.ndarray:
    d = np.asarray(direction, dtype=np.float64).reshape(3)
    length = float(np.linalg.norm(d))
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"a ray's direction must be a non-zero vector, got {direction!r}")
    return d / length


def raycast(
    world: World,
    origin: Vector,
    direction: Vector,
    max_distance: float = DEFAULT_MAX_DISTANCE,
    terrain: bool = True,
    entities: bool = True,
    precise: bool = True,
) -> RaycastHit | None:
    """The nearest hit within ``max_distance`` of the ray from ``origin`` along
    ``direction`` (any length; it is normalised), or None.

    ``terrain`` and ``entities`` say what to test. Entities are hit on their solid Collider's
    shape (one with no mesh too: an invisible wall) and, with a Transform and a visible
    MeshRenderer, on their triangles (``precise``) or only their world boxes: the nearer
    counts, so a tree is hit on its trunk's collider or its crown's leaves. A shape or box
    the ray starts inside is passed through.
    """
    o = np.asarray(origin, dtype=np.float64).reshape(3)
    d = _unit(direction)
    if not np.isfinite(o).all():
        raise ValueError(f"a ray's origin must be finite, got {origin!r}")
    if not max_distance > 0:
        raise ValueError(f"max_distance must be positive, got {max_distance}")
    far = float(max_distance)
    best: RaycastHit | None = None
    if terrain:
        for entity, land in world.get_component(Terrain):
            found = hit_terrain(land, o, d, far)
            if found is not None and (best is None or found[0] < best.distance):
                best = RaycastHit(None, found[1], found[0], found[2], terrain=entity)
    if entities:
        world.transforms.update()  # world matrices as of now, even before the first frame
        limit = best.distance if best is not None else far
        for body in (hit_colliders(world, o, d, limit), hit_bodies(world, o, d, limit, precise)):
            if body is not None and (best is None or body.distance < best.distance):
                best = RaycastHit(body.entity, body.point, body.distance, body.normal)
    return best


def screen_ray(world: World, x: float, y: float, camera: int | None = None):
    """The world ray (origin, unit direction) through pixel (``x``, ``y``) of the Viewport:
    screen pixels (x from the left, y down from the top, as ``Input.mouse_x`` and
    ``mouse_y`` count them: see :mod:`engine.screen`), seen from ``camera`` (by default the
    active camera)."""
    if camera is None:
        camera = active_camera(world)[0]
    if camera is None:
        raise ValueError("no camera to pick from: app.set_camera(entity) first")
    world.transforms.update()
    viewport = world.try_resource(Viewport) or Viewport()
    cam = world.component(camera, Camera)
    matrix = world.component(camera, Transform).world_matrix.astype(np.float64)
    ndc_x, ndc_y = to_ndc(x, y, viewport.width, viewport.height)
    inverse = np.linalg.inv(perspective(cam.fov_y, viewport.aspect, cam.near, cam.far))
    near = inverse @ np.array([ndc_x, ndc_y, -1.0, 1.0])
    eye_dir = near[:3] / near[3]
    rotation = matrix[:3, :3] / np.linalg.norm(matrix[:3, :3], axis=0, keepdims=True)
    return matrix[:3, 3].copy(), _unit(rotation @ eye_dir)


def pick(
    world: World,
    x: float,
    y: float,
    max_distance: float | None = None,
    camera: int | None = None,
) -> RaycastHit | None:
    """The entity or ground under pixel (``x``, ``y``) (see :func:`screen_ray`), as a
    :class:`RaycastHit`, or None where only sky is; ``max_distance`` defaults to the
    camera's far plane."""
    origin, direction = screen_ray(world, x, y, camera)
    if max_distance is None:
        entity = camera if camera is not None else active_camera(world)[0]
        max_distance = world.component(entity, Camera).far
    return raycast(world, origin, direction, max_distance)
