"""Hikers walking the path: the demo's other characters, there and back along its line.

They share the player's model, so however many walk they draw in the player's batch (one
call a pass); the AnimationSystem poses them together with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.components import Animator, MeshRenderer, OnTerrain, Skeleton, Transform
from engine.math.matrices import quat_from_axis_angle
from engine.systems.base import System
from engine.terrain.blend import smooth_path
from engine.world import World


@dataclass(slots=True)
class Hiker:
    """Walks ``route`` (an (N, 2) polyline of x, z) at ``speed``, turning at each end;
    ``travelled`` is how far along it is, in metres, counted there and back."""

    route: np.ndarray
    speed: float
    travelled: float = 0.0


def _along(route: np.ndarray, travelled: float) -> tuple[np.ndarray, np.ndarray]:
    """(point, unit heading) ``travelled`` metres along the route, there and back."""
    steps = np.linalg.norm(np.diff(route, axis=0), axis=1)
    length = float(steps.sum())
    lap = travelled % (2.0 * length)
    back = lap > length
    s = 2.0 * length - lap if back else lap
    k = int(np.clip(np.searchsorted(np.cumsum(steps), s), 0, len(steps) - 1))
    start = float(np.sum(steps[:k]))
    u = (s - start) / max(float(steps[k]), 1e-9)
    point = route[k] + (route[k + 1] - route[k]) * u
    heading = (route[k + 1] - route[k]) / max(float(steps[k]), 1e-9)
    return point, -heading if back else heading


class HikerSystem(System):
    """Moves each hiker on along its route and faces it the way it walks."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        for _, (t, hiker) in world.get_components(Transform, Hiker):
            hiker.travelled += hiker.speed * dt
            (x, z), (dx, dz) = _along(hiker.route, hiker.travelled)
            t.position = np.array([x, t.position[1], z], dtype=np.float32)
            yaw = math.degrees(math.atan2(dx, dz))  # the model faces +Z at yaw 0
            t.rotation = quat_from_axis_angle((0.0, 1.0, 0.0), yaw)


def add_hikers(
    app, model, path: np.ndarray, starts: list[float], walk_speed: float, ground
) -> list[int]:
    """Hikers on ``path`` (control points, smoothed here) at ``starts`` metres along it,
    standing at ``ground(x, z)`` from the first frame (OnTerrain keeps them there)."""
    route = smooth_path(np.asarray(path, dtype=np.float64), step=1.0)
    entities = []
    for i, start in enumerate(starts):
        hiker = Hiker(route, walk_speed, start)
        (x, z), _ = _along(route, start)
        entities.append(
            app.world.create_entity(
                Transform(position=(x, ground(x, z), z)),
                MeshRenderer(model),
                Skeleton(model.skeleton),
                Animator(model.animations, "walk", time=0.37 * i),
                hiker,
                OnTerrain(),
            )
        )
    app.add_system(HikerSystem())
    return entities
