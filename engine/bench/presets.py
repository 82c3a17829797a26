"""Benchmark presets (``python -m engine.bench scene --preset NAME``): scenes built the way a
user would script them, each with its camera on a fixed path parametrised by the simulated
time, so two runs (headless frames advance the clock by one fixed step each) see the same
frames and compare.

- ``thesis``: the seed's scene: over 40,000 entity vertices (pines, broadleaves, rocks,
  bushes, ferns, a walking hiker, the campfire), the demo's land at 128 x 128 cells, the
  campfire's flames, smoke and sparks, the lake with its reflection and refraction, shadows,
  the day sky and a GUI stats label. The camera circles the lake, looking across it.
- ``forest``: ``entities`` trees of FOREST_TREE_VERTICES vertices (each with a coarse
  stand-in for its crown) spread over a 600 m square of flat grass, the camera turning on
  the spot at its centre. :func:`run_forest` also measures, in the same run and in
  interleaved blocks, the naive reference: every visible tree at full detail
  (:func:`full_detail`), and reports both and their ratio.

The entity vertex count a table prints is counted from the scene itself
(:func:`entity_vertices`): each MeshRenderer's model's parts' vertices, summed over entities.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable, Iterator
from dataclasses import replace
from functools import partial

import numpy as np

from engine.app import App
from engine.assets.mesh import Model, ModelPart
from engine.assets.shapes import cylinder, plane
from engine.bench.core import PRESETS, SEED
from engine.components import (
    Camera,
    DirectionalLight,
    Emitter,
    GuiNode,
    MeshRenderer,
    Sky,
    TextLabel,
    Transform,
)
from engine.gui.layout import Place
from engine.instances import place_instances
from engine.math.matrices import quat_from_yaw_pitch
from engine.quality import QualitySettings
from engine.resources import Clock, Environment
from engine.sky import sky_cubemaps
from engine.stats import FrameStats
from engine.systems.base import System
from engine.systems.daynight import set_time
from engine.terrain import ScatterRule, height_at, scatter_entities
from engine.world import World

# The camera's path: a pose (position, yaw, pitch in degrees) at a simulated time in seconds.
CameraPath = Callable[[float], tuple[tuple[float, float, float], float, float]]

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
LABEL_EVERY_S = 0.5

FOREST_SIZE = 600.0  # metres along a side of the square the trees stand on
FOREST_CLEARING = 3.0  # no tree within this of the camera
FOREST_EYE = 1.8
FOREST_PITCH = -3.0
FOREST_TURN = 30.0  # degrees a second, on the spot
FOREST_VARIANTS = 3
FOREST_TREE_VERTICES = 368  # trunk 18, crown 182 + 3 x 56
FOREST_BLOCK = 4  # measured frames a variant per block, after one unmeasured
DEFAULT_ENTITIES = 1000


# ---------------------------------------------------------------------------------------------
# What both presets share: the camera on a path, the vertex count.


class PathCamera(System):
    """Puts the active camera where ``path`` says at the clock's time: the same frames every
    run, however long each takes."""

    stage = "camera"

    def __init__(self, path: CameraPath) -> None:
        self.path = path

    def update(self, world: World, dt: float) -> None:
        from engine.resources import ActiveCamera

        camera = world.resource(ActiveCamera).entity
        if camera is None:
            return
        position, yaw, pitch = self.path(world.resource(Clock).time)
        t = world.component(camera, Transform)
        t.position = position
        t.rotation = quat_from_yaw_pitch(yaw, pitch)


def facing(dx: float, dz: float) -> float:
    """The yaw (degrees) that looks along (dx, dz): yaw 0 looks down -Z."""
    return math.degrees(math.atan2(-dx, -dz))


def add_path_camera(app: App, path: CameraPath, camera: Camera) -> int:
    """A camera entity placed on ``path`` at time 0, made active, and the PathCamera."""
    position, yaw, pitch = path(0.0)
    entity = app.world.create_entity(
        Transform(position=position, rotation=quat_from_yaw_pitch(yaw, pitch)), camera
    )
    app.set_camera(entity)
    app.add_system(PathCamera(path))
    return entity


def model_vertices(model: Model) -> int:
    """Vertices of a model at full detail: its parts' meshes' positions."""
    return sum(len(part.mesh.positions) for part in model.parts)


def entity_vertices(world: World) -> int:
    """Vertices of every visible MeshRenderer's model at full detail, summed over entities
    (what "the scene draws N entity vertices" means: instances counted, not models)."""
    return sum(model_vertices(r.model) for _, r in world.get_component(MeshRenderer) if r.visible)


def live_particles(world: World) -> int:
    return sum(e.state.count for _, e in world.get_component(Emitter))


class StatsLabel(System):
    """GUI text that says the frame rate, rewritten every LABEL_EVERY_S like a game's
    readout (so the bench measures text being laid out again, not only drawn)."""

    def __init__(self, app: App, entity: int) -> None:
        self.app, self.entity, self.since = app, entity, LABEL_EVERY_S

    def update(self, world: World, dt: float) -> None:
        self.since += dt
        if self.since < LABEL_EVERY_S:
            return
        self.since = 0.0
        stats = self.app.stats
        if not stats.frame_ms:
            return
        ms = stats.frame_ms[-1]
        fps = 1000.0 / ms if ms > 0 else 0.0
        label = world.component(self.entity, TextLabel)
        label.text = (
            f"Natura  {fps:.1f} fps  {ms:.1f} ms\n"
            f"{stats.draw_calls} draws  {stats.triangles} triangles"
        )


def add_stats_label(app: App) -> int:
    """A stats label at the top left, kept up to date by a StatsLabel."""
    from game.interface.look import style

    entity = app.world.create_entity(
        GuiNode(Place(12, 12, 360, 44)), TextLabel("Natura", size_px=15.0, style=style())
    )
    app.add_system(StatsLabel(app, entity))
    return entity


def _simulate(app: App, seconds: float) -> None:
    """Run the fixed steps of ``seconds`` without rendering (fires reach their size)."""
    for _ in range(round(seconds / app.fixed.step)):
        app.scheduler.step(app.world, app.fixed.step)


# ---------------------------------------------------------------------------------------------
# thesis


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
    from game import character, models
    from game.campfire import add_campfire
    from game.hikers import add_hikers
    from game.lake import add_lake
    from game.scene import FOG_DENSITY
    from game.terrain import PATH_POINTS, build_land

    world = app.world
    seed = THESIS_SEED
    env = world.resource(Environment)
    env.fog_color, env.fog_density, env.ambient = (0.62, 0.74, 0.86), FOG_DENSITY, 0.12
    land = build_land(seed, THESIS_TERRAIN)
    terrain = land.terrain
    world.create_entity(terrain)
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
    add_stats_label(app)
    _simulate(app, PARTICLE_WARMUP_S)
    return {
        "preset": "thesis",
        "entity_vertices": entity_vertices(world),
        "terrain_vertices": int(np.asarray(terrain.heights).size),
        "particles": live_particles(world),
    }


# ---------------------------------------------------------------------------------------------
# forest


def forest_tree(seed: int = 0) -> Model:
    """A broadleaf of FOREST_TREE_VERTICES vertices (576 triangles): a trunk under a lumpy
    crown of one big lump and three smaller ones round it; the crown's LOD stand-in is the
    same lumps a subdivision coarser (101 vertices and 140 triangles for the crown's 350 and
    560). Materials are the demo's shared bark
    and leaves, so every variant batches with the others' materials."""
    from game import models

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
            ModelPart(trunk, models.material("bark")),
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
    from game import models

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


@contextlib.contextmanager
def full_detail(world: World) -> Iterator[None]:
    """The naive reference's drawing: every visible instance at full detail, in the main
    view, the reflections and every shadow cascade (today's path without level of detail),
    through the world's QualitySettings (an infinite LOD distance also keeps stand-ins out
    of the shadow maps).

    Whatever level of detail the engine gains must be switched off here too, or the
    forest's ratio stops meaning "against drawing everything at full detail"."""
    held = world.try_resource(QualitySettings) or QualitySettings()
    world.set_resource(replace(held, lod_distance=math.inf, impostor_distance=math.inf))
    try:
        yield
    finally:
        world.set_resource(held)


def _block(app: App, stats: FrameStats, frames: int, naive: bool) -> None:
    """One unmeasured frame (the switch's: shadow maps redrawn with this side's casters),
    then ``frames`` measured into ``stats``."""
    with full_detail(app.world) if naive else contextlib.nullcontext():
        app.renderer.pass_named("shadow").invalidate()
        app.stats = FrameStats()
        app.run(1)
        app.stats = stats
        app.run(frames)


def run_forest(
    size: tuple[int, int],
    entities: int,
    frames: int,
    warmup: int,
    passes: bool,
    render_scale: float | str | None = None,
) -> dict:
    """The forest with the engine's level of detail and, in the same App, the naive
    reference: ``frames`` measured frames each, in blocks of FOREST_BLOCK ordered ABBA so a
    drifting host speed touches both alike. The engine side's stats summary, its vertex
    count, and the naive side's frame times, draws and triangles with the ratio. Both sides
    draw at one render scale: ``render_scale``, or where the engine side's auto scale
    settled (then held, so the naive side's frames do not move it)."""
    from engine.bench.core import ab_summary
    from engine.bench.scene import settle_render_scale

    app = App(size=size, headless=True)
    try:
        built = build_forest(app, entities)
        if render_scale is not None:
            app.quality.render_scale = render_scale
        app.renderer.profile = passes
        app.run(max(warmup, 1))
        settle_render_scale(app)
        app.quality.render_scale = app.render_scale
        for naive in (False, True):
            with full_detail(app.world) if naive else contextlib.nullcontext():
                app.run(max(warmup, 1))  # both sides' meshes uploaded, programs compiled
        stats = {False: FrameStats(), True: FrameStats()}
        done, block = 0, 0
        while done < frames:
            count = min(FOREST_BLOCK, frames - done)
            for naive in (False, True) if block % 2 == 0 else (True, False):
                _block(app, stats[naive], count, naive)
            done, block = done + count, block + 1
        summary = stats[False].summary(app.size)
        naive = stats[True].summary(app.size)
        times = {True: stats[False].frame_ms, False: stats[True].frame_ms}
        comparison = ab_summary(times, "engine", "naive")
        summary.update(built)
        summary["naive"] = {
            key: naive[key]
            for key in ("frame_ms", "fps", "cpu_ms", "draw_calls", "triangles", "passes_ms")
            if key in naive
        }
        summary["comparison"] = comparison
        engine_ms, naive_ms = summary["frame_ms"]["median"], naive["frame_ms"]["median"]
        summary["speedup"] = naive_ms / engine_ms if engine_ms > 0 else float("nan")
        return summary
    finally:
        app.close()


def preset_builder(name: str, entities: int | None = None) -> Callable[[App], object]:
    """The function(app) that builds preset ``name``, for any subcommand's ``build``."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; expected one of {PRESETS}")
    if name == "forest":
        return partial(build_forest, entities=entities or DEFAULT_ENTITIES)
    return build_thesis
