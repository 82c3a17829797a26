"""The ``placement`` row of ``ticks``: placing N instances of a model from numpy arrays with
:func:`engine.instances.place_instances`, against the same done one by one
(``world.create_entity(Transform(...), MeshRenderer(model))`` per instance).

Both make the same entities (tests/test_instances.py checks that); each timed run places into a
fresh world, which is made and closed outside the timing.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable

import numpy as np

from engine.assets.mesh import Model
from engine.assets.shapes import triangle
from engine.bench.core import SEED
from engine.bench.ticks import naive_repeats, register_tick_benchmark
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.instances import place_instances
from engine.testing import make_world
from engine.world import World

SPREAD = 300.0  # half the side of the square the instances stand on, metres


def bench_model() -> Model:
    return Model.single(triangle())


def placement_arrays(count: int, seed: int = SEED) -> tuple[np.ndarray, ...]:
    """Seeded positions on a square, yaw quaternions and uniform scales, as a forest has."""
    rng = np.random.default_rng(seed)
    positions = rng.uniform(-SPREAD, SPREAD, (count, 3))
    positions[:, 1] = rng.uniform(0.0, 20.0, count)
    half = rng.uniform(0.0, math.pi, count)
    zeros = np.zeros(count)
    rotations = np.stack([zeros, np.sin(half), zeros, np.cos(half)], axis=1)
    scales = rng.uniform(0.8, 1.2, count)
    return positions, rotations, scales


def place_bulk(world: World, model: Model, arrays: tuple[np.ndarray, ...]) -> None:
    place_instances(world, model, *arrays)


def place_naive(world: World, model: Model, arrays: tuple[np.ndarray, ...]) -> None:
    for p, r, s in zip(*arrays, strict=True):
        world.create_entity(Transform(position=p, rotation=r, scale=float(s)), MeshRenderer(model))


def median_placement_ms(
    place: Callable[[World, Model, tuple[np.ndarray, ...]], None],
    arrays: tuple[np.ndarray, ...],
    repeats: int,
) -> float:
    """Median wall time of ``place`` into a fresh world, ``repeats`` times."""
    model = bench_model()
    times = []
    for _ in range(repeats):
        world = make_world()
        try:
            start = time.perf_counter()
            place(world, model, arrays)
            times.append((time.perf_counter() - start) * 1000)
        finally:
            world.close()
    return statistics.median(times)


@register_tick_benchmark("placement", counts=(1000, 10000, 100000))
def bench_placement(count: int, repeats: int) -> tuple[float, float]:
    """Placing ``count`` instances, bulk vs one by one."""
    arrays = placement_arrays(count)
    median_placement_ms(place_bulk, placement_arrays(16), 1)  # warm-up
    ms = median_placement_ms(place_bulk, arrays, repeats)
    naive_ms = median_placement_ms(place_naive, arrays, naive_repeats(count, repeats))
    return ms, naive_ms
