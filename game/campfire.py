"""A campfire and falling leaves for the demo: models, emitters and a flickering light.

``add_campfire`` puts a ring of stones with crossed logs on the ground, flames, smoke and
sparks over it (engine.particles.presets) and a warm PointLight just above that flickers
with the flames (engine.particles.flicker). ``add_falling_leaves`` lets leaves go from a
broadleaf tree's crown. Both only add entities (and the FlickerSystem, once), so a scene
can call them wherever it stands a fire or a tree.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from engine.assets import mesh as mesh_module
from engine.assets import noise as noise_module
from engine.assets import shapes as shapes_module
from engine.assets.cache import cached_arrays, mesh_arrays, mesh_from_arrays
from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.assets.noise import fbm3
from engine.assets.shapes import cylinder, disk, displace, icosphere, merge, transform_matrix
from engine.components import MeshRenderer, PointLight, Transform
from engine.components.light import FlickerLight
from engine.math.matrices import quat_from_axis_angle
from engine.particles import presets
from engine.particles.state import warm_up
from engine.systems.flicker import FlickerSystem
from engine.systems.particles import emitter_matrix
from game import models

STONES = 9
RING_RADIUS = 0.55  # metres from the fire's centre to the stones' middles
LOGS = 4
FIRE_HEIGHT = 0.22  # the flames' emitter above the ground: among the logs, not under it
SMOKE_HEIGHT = 1.0
WARM_UP_SECONDS = 4.0  # of burning before the first frame: flames full, smoke risen
WARM_UP_STEP = 1.0 / 30.0  # coarser than a frame: warming costs start-up time
LIGHT_HEIGHT = 0.7
FIRE_LIGHT = (1.0, 0.6, 0.28)


@dataclass(frozen=True, slots=True)
class Campfire:
    """The entities of one campfire."""

    model: int
    fire: int
    smoke: int
    sparks: int
    light: int


def _tilt_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    m = np.eye(4, dtype=np.float32)
    m[1:3, 1:3] = [[c, -s], [s, c]]
    return m


def _stone(seed: int) -> MeshData:
    """A small lumpy pebble (80 triangles)."""
    sphere = icosphere(1.0, 1)
    return displace(sphere, 0.22 * fbm3(sphere.positions * 1.7 + seed * 2.3, 3, seed=seed))


_MODELS: dict[int, Model] = {}
_NAMES = ("campfire_stones", "campfire_logs", "campfire_ash")
_SOURCES = (sys.modules[__name__], noise_module, shapes_module, mesh_module)
_ASH: list[Material] = []


def _ash() -> Material:
    """Burnt ground: the dirt texture darkened to soot."""
    if not _ASH:
        _ASH.append(
            Material(
                "campfire_ash",
                (0.2, 0.18, 0.17, 1.0),
                models.texture("dirt"),
                shine_damper=4.0,
                reflectivity=0.0,
            )
        )
    return _ASH[0]


def campfire_model(seed: int = 0) -> Model:
    """A ring of stones around crossed, leaning logs on a patch of ash (about 850 triangles),
    about 1.3 m across with its foot at the origin; shared per seed."""
    if seed in _MODELS:
        return _MODELS[seed]
    stones, logs, ash = _campfire_meshes(seed)
    model = Model(
        [
            ModelPart(stones, models.material("rock")),
            ModelPart(logs, models.material("bark")),
            ModelPart(ash, _ash()),
        ],
        source=f"<procedural campfire {seed}>",
    )
    _MODELS[seed] = model
    return model


def _campfire_meshes(seed: int) -> list[MeshData]:
    """The stones, logs and ash, read back from the asset cache on a warm start (the noisy
    pebbles take ~50 ms to make); editing this module or its shape makers invalidates it."""
    made: list[list[MeshData]] = []

    def build() -> dict[str, np.ndarray]:
        made.append(_make_meshes(seed))
        return {k: v for i, m in enumerate(made[-1]) for k, v in mesh_arrays(m, f"{i}").items()}

    arrays = cached_arrays(f"campfire-{seed}", seed, build, _SOURCES)
    if made:
        return made[0]
    return [mesh_from_arrays(arrays, f"{i}") for i in range(len(_NAMES))]


def _make_meshes(seed: int) -> list[MeshData]:
    rng = np.random.default_rng([seed, 17])
    stones = []
    for k in range(STONES):
        angle = 2.0 * np.pi * (k + rng.uniform(-0.2, 0.2)) / STONES
        radius = RING_RADIUS * rng.uniform(0.94, 1.06)
        size = rng.uniform(0.1, 0.15)
        scale = (size * rng.uniform(1.0, 1.3), size * rng.uniform(0.6, 0.8), size)
        at = (np.sin(angle) * radius, scale[1] * 0.55, np.cos(angle) * radius)
        stones.append((_stone(seed * 13 + k), transform_matrix(at, angle, scale)))
    logs = []
    for k in range(LOGS):
        angle = 2.0 * np.pi * (k + 0.5 + rng.uniform(-0.12, 0.12)) / LOGS
        length, radius = rng.uniform(0.62, 0.74), rng.uniform(0.045, 0.06)
        foot = 0.36 * rng.uniform(0.92, 1.05)
        lean = _tilt_x(-np.radians(rng.uniform(58.0, 66.0)))  # top towards the centre
        place = transform_matrix((np.sin(angle) * foot, radius, np.cos(angle) * foot), angle)
        logs.append((cylinder(radius, radius * 0.85, length, 8), place @ lean))
    ash = [(disk(0.5, 14), transform_matrix((0.0, 0.012, 0.0)))]
    return [merge(parts, name) for parts, name in zip((stones, logs, ash), _NAMES, strict=True)]


def _ensure_system(app, kind: type) -> None:
    """Add one ``kind`` system to ``app`` unless it has one (an App or a FakeApp)."""
    get = getattr(app, "get_system", None)
    present = get(kind) if get else next((s for s in app.systems if isinstance(s, kind)), None)
    if present is None:
        app.add_system(kind())


def add_campfire(app, position: tuple[float, float, float], seed: int = 0) -> Campfire:
    """A burning campfire standing at ``position`` (its foot on the ground): the model,
    flames, smoke, sparks and a flickering warm light; adds the FlickerSystem once."""
    x, y, z = (float(v) for v in position)
    world = app.world

    def above(height: float) -> Transform:
        return Transform(position=(x, y + height, z))

    turn = quat_from_axis_angle(
        (0.0, 1.0, 0.0), float(np.random.default_rng([seed, 3]).uniform(0, 360))
    )
    model = world.create_entity(
        Transform(position=(x, y, z), rotation=turn), MeshRenderer(campfire_model(seed))
    )
    emitters = [
        (FIRE_HEIGHT, presets.fire(seed)),
        (FIRE_HEIGHT + 0.1, presets.sparks(seed + 1)),
        (SMOKE_HEIGHT, presets.smoke(seed + 2)),
    ]
    fire, sparks, smoke = (_burning(world, above(h), e) for h, e in emitters)
    flicker = FlickerLight(intensity=2.6, color=FIRE_LIGHT, seed=seed)
    light = world.create_entity(
        above(LIGHT_HEIGHT),
        PointLight(color=FIRE_LIGHT, intensity=flicker.intensity, attenuation=(1.0, 0.2, 0.1)),
        flicker,
    )
    _ensure_system(app, FlickerSystem)
    return Campfire(model, fire, smoke, sparks, light)


def _burning(world, place: Transform, emitter) -> int:
    """An emitter's entity, warmed up so it is in full flow from the first frame."""
    warm_up(emitter, emitter_matrix(place), WARM_UP_SECONDS, WARM_UP_STEP)
    return world.create_entity(place, emitter)


def crown_box(tree: Model) -> tuple[np.ndarray, np.ndarray]:
    """(centre, half extents) of the box around a tree model's leaves (its parts drawn with
    the "leaves" material), in the model's own space."""
    points = [
        part.mesh.positions @ np.asarray(part.matrix)[:3, :3].T + np.asarray(part.matrix)[:3, 3]
        for part in tree.parts
        if part.material.name == "leaves"
    ]
    if not points:
        raise ValueError(f"{tree.source} has no leaves part")
    low, high = np.min([p.min(0) for p in points], 0), np.max([p.max(0) for p in points], 0)
    return (low + high) / 2.0, (high - low) / 2.0


def add_falling_leaves(
    app,
    position: tuple[float, float, float],
    tree: Model | None = None,
    seed: int = 0,
    scale: float = 1.0,
    area: tuple[float, float] = (1.5, 1.5),
    height: float = 3.0,
    rate: float = 4.0,
) -> list[int]:
    """Leaves falling under a tree whose foot is at ``position`` (on the ground): from its
    crown's lower half when ``tree`` (a broadleaf model, drawn at ``scale``) is given, else
    from a box ``area`` (half x, half z) wide ``height`` metres up. The emitters' entities
    (one per kind of leaf)."""
    x, y, z = (float(v) for v in position)
    if tree is not None:
        centre, half = crown_box(tree)
        area = (0.7 * half[0] * scale, 0.7 * half[2] * scale)
        height = (centre[1] - 0.3 * half[1]) * scale
        x, z = x + centre[0] * scale, z + centre[2] * scale
    emitters = presets.falling_leaves(seed, area, height, rate)
    world, place = app.world, Transform(position=(x, y + height, z))
    for emitter in emitters:  # leaves already on their way down, as they would be
        warm_up(emitter, emitter_matrix(place), WARM_UP_SECONDS, WARM_UP_STEP)
    return [
        world.create_entity(Transform(position=(x, y + height, z)), emitter) for emitter in emitters
    ]
