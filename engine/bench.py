"""Benchmarks: ``python -m engine.bench scene`` renders a fixed scene and reports frame stats;
``shadows`` and ``pass NAME`` measure what shadows, or one render pass, cost a frame by A/B
within one run; ``ticks`` times systems per tick against a naive per-entity esper loop.

Both are deterministic (seeded) so numbers from two commits compare. A system joins the ticks
table by registering a function ``(count, repeats) -> (ms, naive_ms)`` with
:func:`register_tick_benchmark`; :func:`naive_repeats` says how many naive ticks to afford.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import itertools
import json
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import esper
import numpy as np

from engine.app import App
from engine.assets import shapes
from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.cli import CliParser, int_list, non_negative_int, parse_size, positive_int, run_cli
from engine.components import Camera, DirectionalLight, MeshRenderer, PointLight, Transform
from engine.components.terrain import Terrain
from engine.math.matrices import quat_from_axis_angle, quat_from_yaw_pitch, quat_multiply
from engine.render.passes import default_passes
from engine.render.queue import Batch, CameraView, ShadowCascade, ShadowFrame
from engine.resources import ActiveCamera
from engine.simulation import DEFAULT_STEP, Scheduler
from engine.stats import FrameStats
from engine.systems.base import System
from engine.systems.shadow import (
    ShadowPlanner,
    ShadowSettings,
    casts_shadows,
    fit_sphere,
    light_rotation,
)
from engine.systems.transform import TransformSystem
from engine.testing import make_world
from engine.world import World

SEED = 1234
SCENE_OBJECTS = 320
SCENE_EXTENT = 60.0  # objects are spread over a square of this side, centred on the origin
DEFAULT_COUNTS = (1000, 10000, 100000)
DEFAULT_REPEATS = 7
# Most entity-updates one naive measurement may spend, so 100k entities stay affordable.
NAIVE_BUDGET = 500_000

# the render scene


def _model(mesh: MeshData, color: tuple[float, float, float], **material: float) -> Model:
    return Model([ModelPart(mesh, Material(base_color=(*color, 1.0), **material))], "bench")


def _tree() -> Model:
    """Two parts (trunk, crown) so the scene also has multi-part models."""
    trunk = ModelPart(shapes.cylinder(0.25, 0.18, 2.0), Material(base_color=(0.4, 0.28, 0.16, 1)))
    crown = ModelPart(
        shapes.cylinder(1.2, 0.0, 2.6, segments=12),
        Material(base_color=(0.18, 0.45, 0.2, 1)),
        shapes.transform_matrix(translate=(0.0, 1.5, 0.0)),
    )
    return Model([trunk, crown], "bench-tree")


def build_bench_scene(app: App) -> int:
    """Ground, SCENE_OBJECTS instanced objects of four models, a sun, two lamps and a camera.

    Returns the camera entity (already active). Placement is seeded, so every run is the same.
    """
    world = app.world
    rng = np.random.default_rng(SEED)
    ground = _model(shapes.plane(SCENE_EXTENT * 2, SCENE_EXTENT * 2), (0.35, 0.5, 0.25))
    world.create_entity(Transform(), MeshRenderer(ground, cast_shadows=False))
    models = [  # (model, height of its origin above the ground at scale 1)
        (_tree(), 0.0),
        (_model(shapes.icosphere(0.6, 1), (0.5, 0.5, 0.52)), 0.2),
        (_model(shapes.box(1.0, 1.0, 1.0), (0.7, 0.5, 0.3), reflectivity=0.3), 0.5),
        (_model(shapes.uv_sphere(0.5), (0.8, 0.2, 0.2), reflectivity=0.6, shine_damper=20.0), 0.5),
    ]
    xz = rng.uniform(-SCENE_EXTENT / 2, SCENE_EXTENT / 2, (SCENE_OBJECTS, 2))
    for index, (x, z) in enumerate(xz):
        model, lift = models[index % len(models)]
        turn = quat_from_axis_angle((0.0, 1.0, 0.0), float(rng.uniform(0.0, 360.0)))
        scale = float(rng.uniform(0.7, 1.4))
        transform = Transform(position=(x, lift * scale, z), rotation=turn, scale=scale)
        world.create_entity(transform, MeshRenderer(model))
    world.create_entity(DirectionalLight())
    world.create_entity(Transform(position=(-8.0, 2.0, 5.0)), PointLight(intensity=3.0))
    world.create_entity(
        Transform(position=(10.0, 2.0, -6.0)), PointLight(color=(0.5, 0.7, 1.0), intensity=3.0)
    )
    camera = world.create_entity(
        Transform(position=(0.0, 14.0, 38.0), rotation=quat_from_yaw_pitch(0.0, -22.0)),
        Camera(far=300.0),
    )
    app.set_camera(camera)
    return camera


def scene_builder(spec: str) -> Callable[[App], object]:
    """``"package.module:function"`` -> that function; how other scenes (the demo) are benched."""
    module_name, sep, attr = spec.partition(":")
    if not sep or not module_name or not attr:
        raise argparse.ArgumentTypeError(f"bad scene {spec!r}: expected module:function")
    try:
        builder = getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError) as exc:
        raise argparse.ArgumentTypeError(f"cannot load scene {spec!r}: {exc}") from None
    if not callable(builder):
        raise argparse.ArgumentTypeError(f"scene {spec!r} is not callable")
    return builder


class Dolly(System):
    """Walks the active camera forward and turns it, so view-dependent work (shadow boxes,
    culling, reflections) is measured as a player sees it, not only for a still camera."""

    stage = "camera"
    SPEED = 2.0  # metres per second
    TURN = 12.0  # degrees per second

    def update(self, world: World, dt: float) -> None:
        camera = world.resource(ActiveCamera).entity
        if camera is None:
            return
        t = world.component(camera, Transform)
        turn = quat_from_axis_angle((0.0, 1.0, 0.0), self.TURN * dt)
        t.rotation = quat_multiply(turn, t.rotation)
        forward = -t.world_matrix[:3, 2]
        t.position = t.position + forward * self.SPEED * dt


def _scene_app(size: tuple[int, int], build: Callable[[App], object], moving: bool) -> App:
    """A headless App with the scene built, and the camera walking when ``moving``."""
    app = App(size=size, headless=True)
    try:
        build(app)
    except BaseException:
        app.close()
        raise
    if moving:
        app.add_system(Dolly())
    return app


def run_scene(
    size: tuple[int, int],
    frames: int,
    warmup: int,
    passes: bool,
    build: Callable[[App], object] = build_bench_scene,
    moving: bool = False,
) -> dict:
    """Warm up (shader compiles, uploads), then measure ``frames`` frames; the stats summary."""
    app = _scene_app(size, build, moving)
    try:
        app.renderer.profile = passes
        app.run(warmup)
        app.stats = FrameStats()
        app.run(frames)
        return app.stats.summary(app.size)
    finally:
        app.close()


# What the shadows benchmark compares, each against shadows off: the scene's own settings
# (or the defaults), a single cascade, and the naive reference the budget is set against.
SHADOW_VARIANTS = ("off", "default", "one_cascade", "naive")
NAIVE_MAP_SIZE = 2048
BLOCK_FRAMES = 3  # measured frames per variant per block, after one unmeasured
# On a shared machine a frame's time swings by several ms, more than the differences
# measured: runs of 60 blocks (180 frames a variant, about a minute for the demo) in one
# period agreed within about a millisecond, where runs of 20 spread over 3 ms.
DEFAULT_BLOCKS = 60


class WholeScenePlanner(ShadowPlanner):
    """The naive reference for shadows: one map whose box holds the whole scene (every batch,
    and the ``terrains``), fitted to nothing the camera does, redrawn every frame (with
    :meth:`ShadowPass.invalidate`), and sampled per pixel by everything that receives."""

    def __init__(self, terrains: Sequence[Terrain] = ()) -> None:
        super().__init__()
        self._terrains = [_terrain_sphere(t) for t in terrains]

    def plan(
        self,
        camera: CameraView,
        sun_direction: np.ndarray,
        casters: list[Batch],
        settings: ShadowSettings,
        culler: object = None,
    ) -> ShadowFrame | None:
        if not casts_shadows(settings, sun_direction):
            return None
        spheres = [(np.asarray(b.centre, np.float64), float(b.radius)) for b in casters]
        spheres += self._terrains
        if not spheres:
            return None
        centres = np.array([c for c, _ in spheres])
        radii = np.array([r for _, r in spheres])
        centre = (centres.min(axis=0) + centres.max(axis=0)) / 2.0
        radius = float(np.max(np.linalg.norm(centres - centre, axis=1) + radii))
        sun = np.asarray(sun_direction, dtype=np.float64)
        rotation = light_rotation(sun / np.linalg.norm(sun))
        matrix, texel = fit_sphere(centre, radius, rotation, settings.map_size, 1)
        distance = min(settings.distance, camera.far)
        shadow_casters = [b for b in casters if b.casts_shadows]
        cascade = ShadowCascade(matrix, camera.near, distance, texel, shadow_casters)
        return ShadowFrame(
            cascades=[cascade],
            map_size=settings.map_size,
            distance=distance,
            fade=settings.fade,
            filter_taps=settings.filter_taps,
        )


def _terrain_sphere(terrain: Terrain) -> tuple[np.ndarray, float]:
    """A sphere round a terrain's box."""
    heights = np.asarray(terrain.heights)
    ox, oz = terrain.origin
    lo = np.array([ox, float(heights.min()), oz])
    hi = np.array([ox + terrain.size, float(heights.max()), oz + terrain.size])
    return (lo + hi) / 2.0, float(np.linalg.norm(hi - lo)) / 2.0


def run_shadows(
    size: tuple[int, int],
    blocks: int,
    build: Callable[[App], object] = build_bench_scene,
    moving: bool = False,
) -> dict:
    """Frame-time medians with shadows off, on, and with one cascade, measured in one App
    in interleaved blocks, so a host whose speed drifts (a shared machine) shifts all three
    alike; and the cost of each setting as its difference from off, both as a difference of
    medians and as the median over blocks of each block's difference (which a drift within
    the run moves less)."""
    app = _scene_app(size, build, moving)
    try:
        own = app.world.try_resource(ShadowSettings) or ShadowSettings()
        settings = {
            "off": dataclasses.replace(own, enabled=False),
            "default": own,
            "one_cascade": dataclasses.replace(own, cascades=1),
            "naive": dataclasses.replace(own, cascades=1, map_size=NAIVE_MAP_SIZE),
        }
        terrains = [t for _, t in app.world.get_component(Terrain)]
        planners = {"naive": WholeScenePlanner(terrains)}
        engine_planner = app.render_system.shadow_planner
        shadow_pass = app.renderer.pass_named("shadow")
        times: dict[str, list[float]] = {name: [] for name in SHADOW_VARIANTS}
        block_means: dict[str, list[float]] = {name: [] for name in SHADOW_VARIANTS}
        block_cpu: dict[str, list[float]] = {name: [] for name in SHADOW_VARIANTS}
        for _ in range(blocks):
            for name in SHADOW_VARIANTS:
                app.world.set_resource(settings[name])
                app.render_system.shadow_planner = planners.get(name, engine_planner)
                app.run(1)  # the switch's own frame: maps redrawn, variants compiled
                app.stats = FrameStats()
                cpu_start = time.process_time()
                for _ in range(BLOCK_FRAMES):
                    if name == "naive":
                        shadow_pass.invalidate()
                    app.run(1)
                block_cpu[name].append((time.process_time() - cpu_start) * 1000 / BLOCK_FRAMES)
                times[name].extend(app.stats.frame_ms)
                block_means[name].append(statistics.fmean(app.stats.frame_ms))
    finally:
        app.close()
    medians = {name: statistics.median(values) for name, values in times.items()}
    cpu = {name: statistics.median(values) for name, values in block_cpu.items()}
    result = {
        "size": list(size),
        "frames_per_variant": blocks * BLOCK_FRAMES,
        "frame_ms": medians,
        "cost_ms": {name: medians[name] - medians["off"] for name in SHADOW_VARIANTS[1:]},
        "paired_cost_ms": {
            name: _median_difference(block_means[name], block_means["off"])
            for name in SHADOW_VARIANTS[1:]
        },
        "cpu_ms": cpu,
        "cpu_cost_ms": {name: cpu[name] - cpu["off"] for name in SHADOW_VARIANTS[1:]},
    }
    result["share_of_naive"] = share_of_naive(result)
    return result


def share_of_naive(result: dict) -> dict[str, float]:
    """Each setting's paired cost as a share of the naive reference's: the figure to hold
    against a budget given beside a naive cost, since a shared host's speed moves both."""
    naive = result["paired_cost_ms"]["naive"]
    return {
        name: cost / naive if naive > 0 else float("nan")
        for name, cost in result["paired_cost_ms"].items()
    }


def _median_difference(a: list[float], b: list[float]) -> float:
    return statistics.median(x - y for x, y in zip(a, b, strict=True))


SHADOW_COLUMNS = (
    "shadows",
    "frame_ms median",
    "cost_ms",
    "paired cost_ms",
    "cpu_ms (all threads)",
    "cpu cost_ms",
    "of naive",
)


def shadow_rows(result: dict) -> list[tuple[str, ...]]:
    """The shadows benchmark as table rows: off, then each setting with its costs."""
    ms, cpu = result["frame_ms"], result["cpu_ms"]
    rows = [("off", f"{ms['off']:.2f}", "", "", f"{cpu['off']:.2f}", "", "")]
    shares = result["share_of_naive"]
    for name in SHADOW_VARIANTS[1:]:
        costs = (result["cost_ms"][name], result["paired_cost_ms"][name])
        rows.append(
            (
                name,
                f"{ms[name]:.2f}",
                *(f"{c:+.2f}" for c in costs),
                f"{cpu[name]:.2f}",
                f"{result['cpu_cost_ms'][name]:+.2f}",
                f"{shares[name]:.0%}",
            )
        )
    return rows


PASS_WARMUP = 5  # frames before measuring: shader compiles, uploads, the first bakes
DEFAULT_PAIRS = 150


def pass_names() -> list[str]:
    """Every render pass a benchmark can switch off, in drawing order."""
    return [p.name for stage in default_passes().values() for p in stage]


def run_pass_cost(
    size: tuple[int, int],
    name: str,
    pairs: int,
    build: Callable[[App], object] = build_bench_scene,
    moving: bool = False,
) -> dict:
    """What one render pass costs a frame: frames alternately with the pass and without it
    (ABBA order, in one App), so whatever the pass's work shares with the rest of the frame
    (a CPU rasteriser bins a whole frame's draws and shades each tile while it is in cache)
    is counted as in a real frame. Timing the pass alone between GL finishes, as ``scene
    --passes`` does, would count a flush and cold tiles that a real frame does not pay."""
    app = _scene_app(size, build, moving)
    try:
        render_pass = app.renderer.pass_named(name)
        app.run(PASS_WARMUP)
        times: dict[bool, list[float]] = {True: [], False: []}
        for pair in range(pairs):
            for enabled in (True, False) if pair % 2 == 0 else (False, True):
                render_pass.enabled = enabled
                app.stats = FrameStats()
                app.run(1)
                times[enabled].extend(app.stats.frame_ms)
    finally:
        app.close()
    on, off = statistics.median(times[True]), statistics.median(times[False])
    return {
        "pass": name,
        "size": list(size),
        "pairs": pairs,
        "frame_ms": {"with": on, "without": off},
        "cost_ms": on - off,
        "paired_cost_ms": _median_difference(times[True], times[False]),
    }


def scene_rows(summary: dict) -> list[tuple[str, str]]:
    """The summary as (metric, value) rows for the printed table."""
    rows = [
        ("frame_ms median", f"{summary['frame_ms']['median']:.2f}"),
        ("frame_ms p95", f"{summary['frame_ms']['p95']:.2f}"),
        ("fps", f"{summary['fps']:.1f}"),
        ("cpu_ms median", f"{summary['cpu_ms']['median']:.2f}"),
        ("draw_calls", str(summary["draw_calls"])),
        ("triangles", str(summary["triangles"])),
    ]
    rows += [(f"system {name} ms", f"{ms:.3f}") for name, ms in summary["systems_ms"].items()]
    rows += [(f"pass {name} ms", f"{ms:.3f}") for name, ms in summary.get("passes_ms", {}).items()]
    return rows


# tick benchmarks

TickBenchmark = Callable[[int, int], tuple[float, float]]
TICK_BENCHMARKS: dict[str, TickBenchmark] = {}


def register_tick_benchmark(name: str) -> Callable[[TickBenchmark], TickBenchmark]:
    """Decorator: add ``fn(count, repeats) -> (ms, naive_ms)`` as a row of ``ticks``."""

    def register(fn: TickBenchmark) -> TickBenchmark:
        TICK_BENCHMARKS[name] = fn
        return fn

    return register


def naive_repeats(count: int, repeats: int) -> int:
    """How many naive ticks to time for ``count`` entities: ``repeats``, cut to NAIVE_BUDGET."""
    return max(1, min(repeats, NAIVE_BUDGET // max(count, 1)))


def median_tick_ms(tick: Callable[[], object], repeats: int) -> float:
    """Median wall time of ``repeats`` calls after one untimed warm-up call."""
    tick()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        tick()
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times)


@dataclass(slots=True)
class TransformData:
    """Seeded starting values shared by the engine and the naive version of a benchmark."""

    position: np.ndarray  # (N, 3)
    rotation: np.ndarray  # (N, 4) unit quaternions xyzw
    scale: np.ndarray  # (N, 3)
    velocity: np.ndarray  # (N, 3)

    @classmethod
    def random(cls, count: int, seed: int = SEED) -> TransformData:
        rng = np.random.default_rng(seed)
        rotation = rng.normal(size=(count, 4))
        rotation /= np.linalg.norm(rotation, axis=1, keepdims=True)
        return cls(
            position=rng.uniform(-100.0, 100.0, (count, 3)).astype(np.float32),
            rotation=rotation.astype(np.float32),
            scale=rng.uniform(0.5, 2.0, (count, 3)).astype(np.float32),
            velocity=rng.normal(0.0, 2.0, (count, 3)).astype(np.float32),
        )


class Drift(System):
    """A game-stage system moving every entity by its velocity: one numpy pass over the store."""

    stage = "game"

    def __init__(self, velocity_by_row: np.ndarray) -> None:
        self.velocity = velocity_by_row

    def update(self, world: World, dt: float) -> None:
        store = world.transforms
        alive = store.alive
        store.position[alive] += self.velocity[alive] * dt


def engine_transform_world(data: TransformData) -> tuple[World, Scheduler]:
    """A fake world with one Transform per row of ``data``, and Drift + TransformSystem."""
    world = make_world()
    entities = [
        world.create_entity(Transform(p, r, s))
        for p, r, s in zip(data.position, data.rotation, data.scale, strict=True)
    ]
    velocity = np.zeros((len(world.transforms.alive), 3), dtype=np.float32)
    velocity[world.transforms.rows_of(entities)] = data.velocity
    scheduler = Scheduler()
    scheduler.add(Drift(velocity))
    scheduler.add(TransformSystem())
    return world, scheduler


@dataclass(slots=True)
class Position:
    x: float
    y: float
    z: float


@dataclass(slots=True)
class Velocity:
    x: float
    y: float
    z: float


@dataclass(slots=True)
class Rotation:
    x: float
    y: float
    z: float
    w: float


@dataclass(slots=True)
class Scale:
    x: float
    y: float
    z: float


_naive_names = itertools.count(1)


def naive_world_matrix(p: Position, r: Rotation, s: Scale) -> np.ndarray:
    """T * R * S for one entity, the way per-entity code writes it with numpy."""
    q = np.array([r.x, r.y, r.z, r.w])
    x, y, z, w = q / np.linalg.norm(q)
    rotation = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    m = np.eye(4, dtype=np.float32)
    m[:3, :3] = rotation * (s.x, s.y, s.z)
    m[:3, 3] = (p.x, p.y, p.z)
    return m


class NaiveTransformWorld:
    """The same work as the engine's transform tick, done the obvious way in plain esper."""

    def __init__(self, data: TransformData) -> None:
        self.name = f"bench-naive-{next(_naive_names)}"
        self.matrices: dict[int, np.ndarray] = {}
        self._activate()
        for p, r, s, v in zip(
            data.position.tolist(),
            data.rotation.tolist(),
            data.scale.tolist(),
            data.velocity.tolist(),
            strict=True,
        ):
            esper.create_entity(Position(*p), Velocity(*v), Rotation(*r), Scale(*s))

    def _activate(self) -> None:
        if esper.current_world != self.name:
            esper.switch_world(self.name)

    def tick(self, dt: float = DEFAULT_STEP) -> None:
        self._activate()
        for ent, (p, v, r, s) in esper.get_components(Position, Velocity, Rotation, Scale):
            p.x += v.x * dt
            p.y += v.y * dt
            p.z += v.z * dt
            self.matrices[ent] = naive_world_matrix(p, r, s)

    def close(self) -> None:
        if esper.current_world == self.name:
            esper.switch_world("default")
        esper.delete_world(self.name)


@register_tick_benchmark("transform")
def bench_transform(count: int, repeats: int) -> tuple[float, float]:
    """Move ``count`` entities and recompute their world matrices, engine vs naive."""
    data = TransformData.random(count)
    world, scheduler = engine_transform_world(data)
    try:
        ms = median_tick_ms(lambda: scheduler.step(world, DEFAULT_STEP), repeats)
    finally:
        world.close()
    naive = NaiveTransformWorld(data)
    try:
        naive_ms = median_tick_ms(naive.tick, naive_repeats(count, repeats))
    finally:
        naive.close()
    return ms, naive_ms


def run_ticks(counts: Sequence[int], repeats: int) -> list[dict]:
    """One row per registered benchmark and entity count."""
    rows = []
    for name, bench in TICK_BENCHMARKS.items():
        for count in counts:
            ms, naive_ms = bench(count, repeats)
            rows.append(
                {
                    "system": name,
                    "entities": count,
                    "ms": ms,
                    "naive_ms": naive_ms,
                    "repeats": repeats,
                    "naive_repeats": naive_repeats(count, repeats),
                }
            )
    return rows


def tick_table(rows: list[dict]) -> list[tuple[str, ...]]:
    """Rows of ``ticks`` as printed cells, with the speed-up of the engine over naive."""
    return [
        (
            r["system"],
            str(r["entities"]),
            f"{r['ms']:.3f}",
            f"{r['naive_ms']:.3f}",
            f"{r['naive_ms'] / r['ms']:.1f}x" if r["ms"] > 0 else "-",
            f"{r['repeats']}/{r['naive_repeats']}",
        )
        for r in rows
    ]


# output and command line


def print_table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> None:
    """Aligned columns: names left, numbers right, so runs are easy to compare by eye."""
    widths = [max(len(row[i]) for row in [header, *rows]) for i in range(len(header))]
    for row in [header, *rows]:
        cells = [
            cell.ljust(w) if i == 0 else cell.rjust(w)
            for i, (cell, w) in enumerate(zip(row, widths, strict=True))
        ]
        print("  ".join(cells))


def write_json(path: Path, value: object) -> None:
    """Write results for scripts and CI to compare; creates the folder if needed."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(value, indent=2) + "\n")


def _add_scene_flags(command: argparse.ArgumentParser) -> None:
    """The flags every subcommand that renders a scene takes."""
    command.add_argument(
        "--size", type=parse_size, default=(1280, 720), metavar="WxH", help="(1280x720)"
    )
    command.add_argument(
        "--moving", action="store_true", help="walk and turn the camera while measuring"
    )
    command.add_argument(
        "--scene",
        type=scene_builder,
        default=build_bench_scene,
        metavar="MODULE:FUNC",
        help="a function(app) that builds the scene, e.g. game.scene:build_scene (built-in)",
    )
    command.add_argument("--json", type=Path, metavar="PATH", help="also write the result here")


def build_parser() -> argparse.ArgumentParser:
    """The ``scene``, ``shadows``, ``pass`` and ``ticks`` subcommands; bad flags become
    one-line usage errors."""
    parser = CliParser(
        prog="python -m engine.bench",
        description="Benchmark the engine: render a fixed scene, or time systems per tick.",
    )
    commands = parser.add_subparsers(
        dest="command", required=True, metavar="{scene,shadows,pass,ticks}"
    )
    scene = commands.add_parser("scene", help="render the benchmark scene headless")
    _add_scene_flags(scene)
    scene.add_argument(
        "--frames", type=positive_int, default=120, metavar="N", help="frames measured (120)"
    )
    scene.add_argument(
        "--warmup", type=non_negative_int, default=10, metavar="K", help="frames before (10)"
    )
    scene.add_argument("--passes", action="store_true", help="time each render pass (GL sync)")
    shadows = commands.add_parser(
        "shadows",
        help="what shadows cost a frame: off, on, one cascade and naive, A/B in one run",
    )
    _add_scene_flags(shadows)
    shadows.add_argument(
        "--blocks",
        type=positive_int,
        default=DEFAULT_BLOCKS,
        metavar="N",
        help=f"interleaved blocks, {BLOCK_FRAMES} measured frames per variant each"
        f" ({DEFAULT_BLOCKS})",
    )
    cost = commands.add_parser(
        "pass", help="what one render pass costs a frame: frames with and without it, A/B"
    )
    cost.add_argument("name", choices=pass_names(), help="the render pass")
    _add_scene_flags(cost)
    cost.add_argument(
        "--pairs",
        type=positive_int,
        default=DEFAULT_PAIRS,
        metavar="N",
        help=f"frame pairs, one with the pass and one without ({DEFAULT_PAIRS})",
    )
    ticks = commands.add_parser("ticks", help="time systems per tick vs naive esper")
    ticks.add_argument(
        "--counts",
        type=int_list,
        default=list(DEFAULT_COUNTS),
        metavar="N,N,...",
        help="entity counts, comma-separated (1000,10000,100000)",
    )
    ticks.add_argument(
        "--repeats", type=positive_int, default=DEFAULT_REPEATS, metavar="R", help="timed ticks (7)"
    )
    ticks.add_argument("--json", type=Path, metavar="PATH", help="also write the rows here")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.command == "scene":
        result: object = run_scene(
            args.size, args.frames, args.warmup, args.passes, args.scene, args.moving
        )
        print_table(("metric", "value"), scene_rows(result))
    elif args.command == "shadows":
        result = run_shadows(args.size, args.blocks, args.scene, args.moving)
        print_table(SHADOW_COLUMNS, shadow_rows(result))
    elif args.command == "pass":
        result = run_pass_cost(args.size, args.name, args.pairs, args.scene, args.moving)
        ms = result["frame_ms"]
        rows = [
            (f"frame_ms median with {args.name}", f"{ms['with']:.2f}"),
            (f"frame_ms median without {args.name}", f"{ms['without']:.2f}"),
            ("cost_ms (difference of medians)", f"{result['cost_ms']:+.2f}"),
            ("cost_ms (median of pair differences)", f"{result['paired_cost_ms']:+.2f}"),
        ]
        print_table(("metric", "value"), rows)
    else:
        result = run_ticks(args.counts, args.repeats)
        header = ("system", "entities", "ms", "naive_ms", "speedup", "repeats/naive")
        print_table(header, tick_table(result))
        print(
            "median ms per tick over the repeats; naive runs fewer repeats where entities x"
            f" repeats would pass {NAIVE_BUDGET:,} (the repeats/naive column)"
        )
    if args.json:
        write_json(args.json, result)
    return 0


if __name__ == "__main__":
    sys.exit(run_cli(main, "bench"))
