"""``ticks``: systems timed per tick against the same work done the obvious way, one entity at
a time in plain esper. GL-free, so it runs where no OpenGL does.

A system joins the table by registering ``fn(count, repeats)`` with
:func:`register_tick_benchmark`: it returns the engine's median ms a tick, or ``(ms,
naive_ms)`` with a naive version to compare against (``naive_ms`` may be None);
:func:`time_systems` times systems on a world, :func:`naive_repeats` says how many naive
ticks to afford. ``python -m engine.bench ticks --module PATH_OR_MODULE`` imports a user's
module first, so its registrations become rows too (``--only-module``: only those; see
:mod:`engine.bench.tick_modules`). Writing one, and the bulk paths a fast system takes, is
in :mod:`engine.bench`'s notes.
"""

from __future__ import annotations

import importlib
import itertools
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import esper
import numpy as np

from engine.bench.core import DEFAULT_COUNTS, SEED
from engine.components import Transform
from engine.simulation import DEFAULT_STEP, SimulationSchedule
from engine.systems.base import System
from engine.systems.transform import TransformSystem
from engine.testing import make_world
from engine.world import World

# Most entity-updates one naive measurement may spend, so 100k entities stay affordable.
NAIVE_BUDGET = 500_000

TickResult = float | tuple[float, float | None]
TickBenchmark = Callable[[int, int], TickResult]
TICK_BENCHMARKS: dict[str, TickBenchmark] = {}
# Each benchmark's own entity counts when ``--counts`` is not given (a character costs what
# thousands of plain transforms do).
TICK_COUNTS: dict[str, tuple[int, ...]] = {}
# The module each benchmark was registered from, so ``--only-module`` can pick a user's.
TICK_MODULES: dict[str, str] = {}
# Modules whose rows register themselves (with register_tick_benchmark) when imported.
ENGINE_TICK_MODULES = (
    "engine.bench.animation_ticks",
    "engine.bench.audio_ticks",
    "engine.bench.collision_ticks",
    "engine.bench.gui_ticks",
    "engine.bench.instance_ticks",
    "engine.bench.particle_ticks",
)


def register_tick_benchmark(
    name: str, counts: Sequence[int] = DEFAULT_COUNTS
) -> Callable[[TickBenchmark], TickBenchmark]:
    """Decorator: add ``fn(count, repeats)`` as a row of ``ticks`` (returning the engine's
    median ms a tick, or ``(ms, naive_ms)``), run for ``counts`` unless the caller names its
    own. A name another module registered already is refused (a ValueError), so a user's
    row never silently replaces the engine's; the same module registering again (imported
    twice) replaces its own."""

    def register(fn: TickBenchmark) -> TickBenchmark:
        module = getattr(fn, "__module__", "")
        if TICK_MODULES.get(name, module) != module:
            raise ValueError(
                f"a tick benchmark named {name!r} is registered already (by {TICK_MODULES[name]})"
            )
        TICK_BENCHMARKS[name] = fn
        TICK_COUNTS[name] = tuple(counts)
        TICK_MODULES[name] = module
        return fn

    return register


def tick_benchmarks() -> dict[str, TickBenchmark]:
    """Every row of ``ticks``: the modules of :data:`ENGINE_TICK_MODULES` are imported first, here
    rather than at the top, because they import this module's helpers (a cycle otherwise)."""
    for module in ENGINE_TICK_MODULES:
        importlib.import_module(module)
    return TICK_BENCHMARKS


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


def step_ms(world: World, scheduler: SimulationSchedule, repeats: int) -> float:
    """Median ms of one fixed step of ``scheduler`` on ``world`` over ``repeats`` steps; the
    world is closed after, as each engine row's is."""
    try:
        return median_tick_ms(lambda: scheduler.step(world, DEFAULT_STEP), repeats)
    finally:
        world.close()


def time_systems(world: World, systems: System | Sequence[System], repeats: int) -> float:
    """Median ms of one fixed step of ``systems`` (in stage order) on ``world``, over
    ``repeats`` steps after a warm-up one: the engine's half of most tick benchmarks."""
    scheduler = SimulationSchedule()
    for system in [systems] if isinstance(systems, System) else systems:
        scheduler.add(system)
    return median_tick_ms(lambda: scheduler.step(world, DEFAULT_STEP), repeats)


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


def engine_transform_world(data: TransformData) -> tuple[World, SimulationSchedule]:
    """A fake world with one Transform per row of ``data``, and Drift + TransformSystem."""
    world = make_world()
    entities = [
        world.create_entity(Transform(p, r, s))
        for p, r, s in zip(data.position, data.rotation, data.scale, strict=True)
    ]
    velocity = np.zeros((len(world.transforms.alive), 3), dtype=np.float32)
    velocity[world.transforms.rows_of(entities)] = data.velocity
    scheduler = SimulationSchedule()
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
    ms = step_ms(*engine_transform_world(data), repeats)
    naive = NaiveTransformWorld(data)
    try:
        naive_ms = median_tick_ms(naive.tick, naive_repeats(count, repeats))
    finally:
        naive.close()
    return ms, naive_ms


def run_ticks(
    counts: Sequence[int] | None, repeats: int, names: Sequence[str] | None = None
) -> list[dict]:
    """One row per registered benchmark (or only those in ``names``) and entity count
    (``counts``, or each benchmark's own when None); ``naive_ms`` and ``naive_repeats`` are
    None for a benchmark with no naive version."""
    rows = []
    for name, bench in tick_benchmarks().items():
        if names is not None and name not in names:
            continue
        for count in TICK_COUNTS[name] if counts is None else counts:
            result = bench(count, repeats)
            ms, naive_ms = result if isinstance(result, tuple) else (result, None)
            rows.append(
                {
                    "system": name,
                    "entities": count,
                    "ms": float(ms),
                    "naive_ms": None if naive_ms is None else float(naive_ms),
                    "repeats": repeats,
                    "naive_repeats": None if naive_ms is None else naive_repeats(count, repeats),
                }
            )
    return rows


TICK_COLUMNS = ("system", "entities", "ms", "naive_ms", "speedup", "repeats/naive")


def tick_table(rows: list[dict]) -> list[tuple[str, ...]]:
    """Rows of ``ticks`` as printed cells, with the speed-up of the engine over naive."""
    return [
        (
            r["system"],
            str(r["entities"]),
            f"{r['ms']:.3f}",
            "-" if r["naive_ms"] is None else f"{r['naive_ms']:.3f}",
            f"{r['naive_ms'] / r['ms']:.1f}x" if r["ms"] > 0 and r["naive_ms"] is not None else "-",
            f"{r['repeats']}/{'-' if r['naive_repeats'] is None else r['naive_repeats']}",
        )
        for r in rows
    ]


def tick_footer() -> str:
    """The line under the table that says why naive repeats can be fewer."""
    return (
        "median ms per tick over the repeats; naive runs fewer repeats where entities x"
        f" repeats would pass {NAIVE_BUDGET:,} (the repeats/naive column)"
    )
