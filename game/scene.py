"""The nature demo's scene: rolling ground, a forest, rocks, bushes and a lamp by the path.

Everything is generated from ``seed``; model variants are few and shared, so hundreds of
entities draw as a handful of instanced batches.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.app import App
from engine.assets.mesh import Model
from engine.components import (
    Camera,
    DirectionalLight,
    FreeFlyController,
    MeshRenderer,
    PointLight,
    Sky,
    Transform,
)
from engine.math.matrices import quat_from_axis_angle
from engine.resources import Environment
from engine.sky import sky_cubemaps
from engine.systems.daynight import set_time
from game import models

WORLD_SIZE = 200.0
CLEARING_RADIUS = 9.0
SKY_COLOR = (0.62, 0.74, 0.86)
START_HOURS = 10.0  # the demo starts mid-morning; --time-of-day changes it
SKY_FACE_SIZE = 256


@dataclass(frozen=True, slots=True)
class Population:
    """How many of each kind to scatter, and how many shape variants they share."""

    pines: int = 140
    broadleaves: int = 70
    rocks: int = 45
    bushes: int = 90
    variants: int = 3


def _scatter(rng: np.random.Generator, count: int, spread: float) -> np.ndarray:
    """Points in the playable disc, outside the clearing where the camera starts."""
    points = np.empty((0, 2))
    while len(points) < count:
        candidate = rng.uniform(-spread, spread, size=(count * 2, 2))
        radius = np.hypot(candidate[:, 0], candidate[:, 1])
        keep = (radius > CLEARING_RADIUS) & (radius < spread)
        points = np.vstack([points, candidate[keep]])
    return points[:count]


def _place(
    app: App,
    variants: list[Model],
    points: np.ndarray,
    rng: np.random.Generator,
    seed: int,
    scale: tuple[float, float],
) -> None:
    heights = models.ground_height(points[:, 0], points[:, 1], WORLD_SIZE, seed)
    yaws = rng.uniform(0.0, 360.0, len(points))
    scales = rng.uniform(*scale, len(points))
    picks = rng.integers(0, len(variants), len(points))
    for (x, z), y, yaw, s, pick in zip(points, heights, yaws, scales, picks, strict=True):
        app.world.create_entity(
            Transform(
                position=(x, y - 0.05, z),
                rotation=quat_from_axis_angle((0.0, 1.0, 0.0), float(yaw)),
                scale=float(s),
            ),
            MeshRenderer(variants[pick]),
        )


def build_scene(app: App, seed: int = 0, population: Population | None = None) -> int:
    """Fill ``app.world`` with the demo scene; returns the camera entity."""
    pop = population or Population()
    rng = np.random.default_rng(seed)
    world = app.world
    env = world.resource(Environment)
    env.fog_color, env.fog_density, env.ambient = SKY_COLOR, 0.009, 0.12
    world.create_entity(Transform(), MeshRenderer(models.ground(WORLD_SIZE, 96, seed)))
    spread = WORLD_SIZE * 0.45
    kinds = (
        (models.pine_tree, pop.pines, (0.8, 1.4)),
        (models.broadleaf_tree, pop.broadleaves, (0.8, 1.3)),
        (models.rock, pop.rocks, (0.5, 1.6)),
        (models.bush, pop.bushes, (0.7, 1.3)),
    )
    for make, count, scale in kinds:
        variants = [make(seed * 31 + v) for v in range(pop.variants)]
        _place(app, variants, _scatter(rng, count, spread), rng, seed, scale)
    _add_lamp(app, seed)
    world.create_entity(DirectionalLight(direction=(-0.45, -0.75, -0.5), color=(1.0, 0.95, 0.85)))
    start_y = float(models.ground_height(0.0, 6.0, WORLD_SIZE, seed)) + 2.2
    camera = world.create_entity(
        Transform(position=(0.0, start_y, 6.0)),
        Camera(fov_y=65.0, near=0.1, far=400.0),
        FreeFlyController(speed=6.0, pitch=-8.0),
    )
    app.set_camera(camera)
    _add_sky(app, seed)
    return camera


def _add_sky(app: App, seed: int) -> None:
    """The four time-of-day skies and the clock that blends them, starting at START_HOURS."""
    app.world.create_entity(Sky(sky_cubemaps(SKY_FACE_SIZE, seed)))
    set_time(app.world, START_HOURS)


def _add_lamp(app: App, seed: int) -> None:
    x, z = 2.5, -3.0
    y = float(models.ground_height(x, z, WORLD_SIZE, seed))
    app.world.create_entity(Transform(position=(x, y, z)), MeshRenderer(models.lamp_post()))
    app.world.create_entity(
        Transform(position=(x + 0.5, y + 2.1, z)),
        PointLight(color=(1.0, 0.75, 0.4), intensity=2.0, attenuation=(1.0, 0.25, 0.15)),
    )
