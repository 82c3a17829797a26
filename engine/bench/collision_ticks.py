"""The ``collision`` row of ``ticks``: N static colliders and 100 characters walking among
them, the CharacterSystem's step (broad phase, push-out, ground, triggers) against the same
collisions found the obvious way, every character against every collider in a Python loop.

Both sides walk the same characters at the same speeds in circles (W and A held) through the
same field of upright capsules and boxes on flat ground; the naive side pushes each
character out of each collider it overlaps, as a first collision script is written.
"""

from __future__ import annotations

import math

import numpy as np

from engine.bench.core import SEED
from engine.bench.ticks import median_tick_ms, naive_repeats, register_tick_benchmark, step_ms
from engine.components.character import CharacterController
from engine.components.collider import Collider
from engine.components.transform import Transform
from engine.resources import Input
from engine.simulation import DEFAULT_STEP, SimulationSchedule
from engine.systems.character import CharacterSystem
from engine.testing import make_world
from engine.world import World

MOVERS = 100
FIELD = 400.0  # metres across the square the colliders stand in
RADIUS, HALF, HEIGHT = 0.4, 0.6, 4.0  # capsules' radius, boxes' half-size, both's height


def _layout(count: int, field: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(collider x, z (N, 2), which are boxes (N,), movers' x, z (M, 2)) in a square
    ``field`` metres across, seeded."""
    rng = np.random.default_rng(SEED)
    spots = rng.uniform(-field / 2, field / 2, (count, 2))
    boxes = rng.random(count) < 0.5
    movers = rng.uniform(-field / 4, field / 4, (4 * MOVERS, 2))
    gaps = np.linalg.norm(movers[:, None, :] - spots[None, :, :], axis=2).min(axis=1, initial=9.0)
    return spots, boxes, movers[gaps > 2.0][:MOVERS]  # each starts clear of every collider


def engine_collision(count: int, field: float = FIELD) -> tuple[World, SimulationSchedule]:
    """A fake world with ``count`` colliders and 100 characters, and a CharacterSystem."""
    spots, boxes, movers = _layout(count, field)
    world = make_world()
    capsule = Collider("capsule", radius=RADIUS, height=HEIGHT, center=(0.0, HEIGHT / 2, 0.0))
    box = Collider("box", size=(2 * HALF, HEIGHT, 2 * HALF), center=(0.0, HEIGHT / 2, 0.0))
    positions = np.column_stack([spots[:, 0], np.zeros(count), spots[:, 1]])
    world.create_entities(count, [box if b else capsule for b in boxes], positions=positions)
    for x, z in movers:
        world.create_entity(Transform(position=(x, 0.0, z)), CharacterController(run_speed=3.5))
    world.resource(Input).keys_down.update({"w", "a", "left_shift"})
    scheduler = SimulationSchedule()
    scheduler.add(CharacterSystem())
    return world, scheduler


class NaiveCollision:
    """Every character tested against every collider, one Python comparison a pair."""

    def __init__(self, count: int, field: float = FIELD) -> None:
        spots, boxes, movers = _layout(count, field)
        self.statics = [
            (bool(b), float(x), float(z)) for (x, z), b in zip(spots, boxes, strict=True)
        ]
        self.movers = [[float(x), float(z), 0.0] for x, z in movers]  # x, z, yaw (degrees)

    def tick(self, dt: float = DEFAULT_STEP) -> None:
        c = CharacterController(run_speed=3.5)
        for mover in self.movers:
            mover[2] = (mover[2] + c.turn_speed * dt) % 360.0
            yaw = math.radians(mover[2])
            x = mover[0] + math.sin(yaw) * c.run_speed * dt
            z = mover[1] + math.cos(yaw) * c.run_speed * dt
            r = c.radius
            for is_box, sx, sz in self.statics:
                if is_box:
                    qx, qz = min(max(x, sx - HALF), sx + HALF), min(max(z, sz - HALF), sz + HALF)
                    reach = r
                else:
                    qx, qz, reach = sx, sz, r + RADIUS
                dx, dz = x - qx, z - qz
                gap = math.hypot(dx, dz)
                if 1e-12 < gap < reach:
                    x, z = x + dx / gap * (reach - gap), z + dz / gap * (reach - gap)
            mover[0], mover[1] = x, z


@register_tick_benchmark("collision", counts=(10_000,))
def bench_collision(count: int, repeats: int) -> tuple[float, float]:
    """``count`` static colliders and 100 walking characters, engine vs naive."""
    ms = step_ms(*engine_collision(count), repeats)
    naive = NaiveCollision(count)
    naive_ms = median_tick_ms(naive.tick, naive_repeats(count, repeats))
    return ms, naive_ms
