"""The benchmark presets that are the demo's scenes (``python -m engine.bench scene --preset
NAME`` finds each through :data:`engine.bench.core.PRESETS`), built the way a user would
script them from the demo's land, models and interface, each with its camera on a fixed path
(:func:`engine.bench.presets.add_path_camera`) so that two runs see the same frames.

- ``thesis``: the seed's scene: over 40,000 entity vertices (pines, broadleaves, rocks,
  bushes, ferns, a walking hiker, the campfire), the demo's land at 128 x 128 cells, the
  campfire's flames, smoke and sparks, the lake with its reflection and refraction, shadows,
  the day sky and a GUI stats label, grass on the land and the demo's breeze swaying the
  vegetation. The camera circles the lake, looking across it.
- ``forest``: ``entities`` trees of FOREST_TREE_VERTICES vertices (each with a coarse
  stand-in for its crown) spread over a 600 m square of flat grass, the camera turning on
  the spot at its centre; :func:`engine.bench.presets.run_forest` measures it against the
  naive reference in the same run.

They live here, not in ``engine.bench``, because the framework never imports its demo.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import replace
from functools import partial

import numpy as np

from engine.app import App
from engine.assets.mesh import Model, ModelPart
from engine.assets.shapes import cylinder, plane
from engine.bench.core import SEED
from engine.bench.presets import (
    DEFAULT_ENTITIES,
    CameraPath,
    add_path_camera,
    add_stats_label,
    entity_vertices,
    facing,
    live_particles,
    model_vertices,
    simulate_seconds,
)
from engine.components import Camera, DirectionalLight, Emitter, MeshRenderer, Sky, Transform
from engine.components.grass import Grass
from engine.instances import place_instances
from engine.resources import Environment
from engine.sky import sky_cubemaps
from engine.systems.daynight import set_time
from engine.terrain import ScatterRule, height_at, scatter_entities
from engine.wind import Wind
from game import character, models
from game.campfire import add_campfire
from game.hikers import add_hikers
from game.interface.look import style
from game.lake import add_lake
from game.scene import FOG_DENSITY, WIND_SPEED
from game.terrain import PATH_POINTS, build_land

THESIS_SEED = 0
THESIS_TERRAIN = 129  # vertices along a side: 128 x 128 cells, 16,641 vertices
THESIS_HOURS = 11.0
THESIS_ORBIT_RADIUS = 46.0  # metres from the lake's centre
THESIS_ORBIT_SECONDS = 120.0  # one lap: 3 degrees a second
THESIS_EYE = 2.5  # metres above the ground (or the water)
THESIS_START_ANGLE = 72.0  # degrees round the lake from +X towards +Z: behind the fire
FIRE_DENSER = (2.5, 2.5, 4.0)  # the campfire's flames, smoke and sparks: 250 alive
PARTICLE_WARMUP_S = 6.0  # simulated before the first frame, so the fire burns at full size
# (kind, make(seed), count, scale range, sink): about 42,000 vertices with the hiker and fire
THESIS_KINDS = (
    ("pine", "pine_tree", 70, (0.8, 1.4), 0.05),
    ("broadleaf", "broadleaf_tree", 45, (0.8, 1.3), 0.05),
    ("rock", "rock", 25, (0.5, 1.6), 0.05),
    ("bush", "bush", 25, (0.7, 1.3), 0.05),
)
THESIS_FERNS = 80
THESIS_VARIANTS = 3
SCATTER_REACH = 85.0  # metres from the lake's centre that things are scattered within

FOREST_SIZE = 600.0  # metres along a side of the square the trees stand on
FOREST_CLEARING = 3.0  # no tree within this of the camera
FOREST_EYE = 1.8
FOREST_PITCH = -3.0
FOREST_TURN = 30.0  # degrees a second, on the spot
FOREST_VARIANTS = 3
FOREST_TREE_VERTICES = 368  # trunk 18, crown 182 + 3 x 56


def thesis_path(centre: tuple[float, float], ground: Callable[[float, float], float]) -> CameraPath:
    """A slow lap round the lake at THESIS_EYE over the ground, looking at its middle: it
    starts behind the campfire, with the fire, the path's hiker and the lake ahead."""
    cx, cz = centre
    target_y = ground(cx, cz) + 1.0

    def pose(t: float):
        angle = math.radians(THESIS_START_ANGLE + 360.0 * t / THESIS_ORBIT_SECONDS)
        x = cx + THESIS_ORBIT_RADIUS * math.cos(angle)
        z = cz + THESIS_ORBIT_RADIUS * math.sin(angle)
        y = ground(x, z) + THESIS_EYE
        pitch = -math.degrees(math.atan2(y - target_y, THESIS_ORBIT_RADIUS))
        return (x, y, z), facing(cx - x, cz - z), pitch

    return pose


def build_thesis(app: App) -> dict:
    """The seed's scene, scripted with the engine and the demo's models; returns what it
    holds (entity vertices, terrain vertices, particles) for the bench to report."""
    world = app.world
    seed = THESIS_SEED
    env = world.resource(Environment)
    env.fog_color, env.fog_density, env.ambient = (0.62, 0.74, 0.86), FOG_DENSITY, 0.12
    land = build_land(seed, THESIS_TERRAIN)
    terrain = land.terrain
    world.create_entity(terrain, Grass(seed=seed))
    world.set_resource(Wind(direction=(1.0, 0.3), strength=WIND_SPEED, gustiness=0.6))
    lake_x, lake_z = land.lake_centre
    campfire = (-2.6, -4.5)

    def around(x: np.ndarray, z: np.ndarray) -> np.ndarray:
        r = np.hypot(x - lake_x, z - lake_z)
        on_orbit = np.abs(r - THESIS_ORBIT_RADIUS) < 5.0  # keep the camera out of the crowns
        by_fire = np.hypot(x - campfire[0], z - campfire[1]) < 4.0
        return (r > land.lake_radius * 1.25) & (r < SCATTER_REACH) & ~on_orbit & ~by_fire

    trees = ScatterRule(max_slope=22.0, avoid=("green", "blue"), where=around)
    lower = ScatterRule(max_slope=32.0, avoid=("blue",), where=around)
    for index, (kind, make, count, scale, sink) in enumerate(THESIS_KINDS):
        variants = [getattr(models, make)(seed * 31 + v) for v in range(THESIS_VARIANTS)]
        rule = trees if kind in ("pine", "broadleaf") else lower
        scatter_entities(world, terrain, variants, count, seed * 101 + index, rule, scale, sink)
    fern = models.fern(seed)
    ferns = scatter_entities(world, terrain, [fern], THESIS_FERNS, 7, lower, (0.9, 1.6), 0.02)
    kinds = np.random.default_rng([seed, 7]).integers(0, models.FERN_VARIANTS, len(ferns))
    for entity, kind in zip(ferns, kinds, strict=True):
        world.add_component(entity, MeshRenderer(fern, atlas_index=int(kind)))
    ground = partial(height_at, terrain)
    x, z = campfire
    fire = add_campfire(app, (x, float(ground(x, z)), z), seed)
    # The seed's fire kept about 250 particles alive; the demo's campfire keeps about 90:
    # the same flames, smoke and sparks, only denser.
    for entity, denser in zip((fire.fire, fire.smoke, fire.sparks), FIRE_DENSER, strict=True):
        emitter = world.component(entity, Emitter)
        rate = emitter.rate * denser
        capacity = math.ceil(emitter.max_particles * denser)
        world.add_component(entity, replace(emitter, rate=rate, max_particles=capacity))
    add_lake(app, land.lake_centre, land.lake_radius, land.lake_level)
    hiker = character.build_character()
    add_hikers(app, hiker, np.array(PATH_POINTS), [44.0], character.WALK_SPEED, ground)
    world.create_entity(DirectionalLight(direction=(-0.45, -0.75, -0.5), color=(1.0, 0.95, 0.85)))
    world.create_entity(Sky(sky_cubemaps(256, seed)))
    set_time(world, THESIS_HOURS)

    def eye_ground(x: float, z: float) -> float:
        return max(float(ground(x, z)), land.lake_level)

    lap = thesis_path(land.lake_centre, eye_ground)

    def path(t: float):  # time 0 of the lap: the first frame, after the fire's warm-up
        return lap(t - PARTICLE_WARMUP_S)

    add_path_camera(app, path, Camera(fov_y=65.0, near=0.1, far=400.0))
    add_stats_label(app, style())
    simulate_seconds(app, PARTICLE_WARMUP_S)
    return {
        "preset": "thesis",
        "entity_vertices": entity_vertices(world),
        "terrain_vertices": int(np.asarray(terrain.heights).size),
        "particles": live_particles(world),
    }


def forest_tree(seed: int = 0) -> Model:
    """A broadleaf of FOREST_TREE_VERTICES vertices (576 triangles): a trunk under a lumpy
    crown of one big lump and three smaller ones round it; the crown's LOD stand-in is the
    same lumps a subdivision coarser (101 vertices and 140 triangles for the crown's 350 and
    560). Materials are the demo's shared (swaying) tree bark
    and leaves, so every variant batches with the others' materials."""
    rng = np.random.default_rng([seed, 400])
    trunk_h, radius = rng.uniform(1.8, 2.4), rng.uniform(1.6, 2.1)
    trunk = cylinder(0.22, 0.12, trunk_h + 0.6 * radius, 8, caps=False)
    start = rng.uniform(0.0, 2.0 * np.pi)
    angles = start + np.arange(3) * 2.0 * np.pi / 3.0 + rng.uniform(-0.3, 0.3, 3)
    crown, coarse = models.lumpy_crown(
        radius, trunk_h + 0.7 * radius, rng, seed, angles, side_scale=(0.5, 0.65)
    )
    return Model(
        [
            ModelPart(trunk, models.material("tree_bark")),
            ModelPart(crown, models.material("leaves"), lod_mesh=coarse),
        ],
        source=f"<bench forest tree {seed}>",
    )


def forest_path(turn: float = FOREST_TURN) -> CameraPath:
    """On the spot at the forest's centre, turning ``turn`` degrees a second."""

    def pose(t: float):
        return (0.0, FOREST_EYE, 0.0), turn * t, FOREST_PITCH

    return pose


def build_forest(app: App, entities: int = DEFAULT_ENTITIES) -> dict:
    """``entities`` trees placed over a FOREST_SIZE square of flat grass (in bulk, with
    :func:`engine.instances.place_instances`), a sun with shadows and fog; the camera turns
    on the spot at the centre."""
    world = app.world
    env = world.resource(Environment)
    env.fog_color, env.fog_density, env.ambient = (0.62, 0.74, 0.86), 0.006, 0.15
    grass = models.material("grass")
    ground = plane(FOREST_SIZE, FOREST_SIZE, 8, 8, uv_repeat=FOREST_SIZE / models.GRASS_TILE_METRES)
    world.create_entity(
        Transform(),
        MeshRenderer(Model([ModelPart(ground, grass)], "bench ground"), cast_shadows=False),
    )
    variants = [forest_tree(SEED + v) for v in range(FOREST_VARIANTS)]
    rng = np.random.default_rng([SEED, entities])
    half = FOREST_SIZE / 2.0
    xz = np.zeros((0, 2))
    while len(xz) < entities:
        more = rng.uniform(-half, half, (entities, 2))
        xz = np.vstack([xz, more[np.hypot(more[:, 0], more[:, 1]) > FOREST_CLEARING]])
    xz = xz[:entities]
    yaws = rng.uniform(0.0, 360.0, entities)
    scales = rng.uniform(0.8, 1.3, entities)
    picks = rng.integers(0, FOREST_VARIANTS, entities)
    half_turns = np.radians(yaws) / 2.0
    rotations = np.zeros((entities, 4))
    rotations[:, 1], rotations[:, 3] = np.sin(half_turns), np.cos(half_turns)  # about +Y
    positions = np.column_stack([xz[:, 0], np.zeros(entities), xz[:, 1]])
    start = time.perf_counter()
    for v, variant in enumerate(variants):  # in bulk, as a script placing thousands should
        mine = picks == v
        place_instances(world, variant, positions[mine], rotations[mine], scales[mine])
    placed_s = time.perf_counter() - start
    world.create_entity(DirectionalLight(direction=(-0.45, -0.75, -0.5), color=(1.0, 0.95, 0.85)))
    add_path_camera(app, forest_path(), Camera(fov_y=65.0, near=0.1, far=450.0))
    return {
        "preset": "forest",
        "entities": entities,
        "tree_vertices": [model_vertices(m) for m in variants],
        "entity_vertices": entity_vertices(world),
        "place_s": placed_s,
    }
