"""``ticks``: systems timed per tick against the same work done the obvious way, one entity at
a time in plain esper. GL-free, so it runs where no OpenGL does.

A system joins the table by registering ``fn(count, repeats) -> (ms, naive_ms)`` with
:func:`register_tick_benchmark`; :func:`naive_repeats` says how many naive ticks to afford.
"""

from __future__ import annotations

import itertools
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import esper
import numpy as np

from engine.bench.core import DEFAULT_COUNTS, SEED
from engine.components import Transform
from engine.simulation import DEFAULT_STEP, Scheduler
from engine.systems.base import System
from engine.systems.transform import TransformSystem
from engine.testing import make_world
from engine.world import World

# Most entity-updates one naive measurement may spend, so 100k entities stay affordable.
NAIVE_BUDGET = 500_000

TickBenchmark = Callable[[int, int], tuple[float, float]]
TICK_BENCHMARKS: dict[str, TickBenchmark] = {}
# Each benchmark's own entity counts when ``--counts`` is not given (a character costs what
# thousands of plain transforms do).
TICK_COUNTS: dict[str, tuple[int, ...]] = {}


def register_tick_benchmark(
    name: str, counts: Sequence[int] = DEFAULT_COUNTS
) -> Callable[[TickBenchmark], TickBenchmark]:
    """Decorator: add ``fn(count, repeats) -> (ms, naive_ms)`` as a row of ``ticks``, run
    for ``counts`` unless the caller names its own."""

    def register(fn: TickBenchmark) -> TickBenchmark:
        TICK_BENCHMARKS[name] = fn
        TICK_COUNTS[name] = tuple(counts)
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


def run_ticks(counts: Sequence[int] | None, repeats: int) -> list[dict]:
    """One row per registered benchmark and entity count (``counts``, or each benchmark's
    own when None)."""
    rows = []
    for name, bench in TICK_BENCHMARKS.items():
        for count in TICK_COUNTS[name] if counts is None else counts:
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


TICK_COLUMNS = ("system", "entities", "ms", "naive_ms", "speedup", "repeats/naive")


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


def tick_footer() -> str:
    """The line under the table that says why naive repeats can be fewer."""
    return (
        "median ms per tick over the repeats; naive runs fewer repeats where entities x"
        f" repeats would pass {NAIVE_BUDGET:,} (the repeats/naive column)"
    )


# Rows defined elsewhere register themselves on import (they import the helpers above).
from engine.bench import animation_ticks, audio_ticks, gui_ticks, instance_ticks, particle_ticks  # noqa: E402, F401
