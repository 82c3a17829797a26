"""The ``particles`` row of ``ticks``: the ParticleSystem stepping N live particles (an
emitter in steady state: as many born as die each step) against the same step written the
obvious way, one Python object per particle.

Both run the same physics (gravity, drag, ageing, deaths, births at the same rate); the
naive side draws its random numbers one particle at a time, as such code does.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from engine.bench.core import SEED
from engine.bench.ticks import median_tick_ms, naive_repeats, register_tick_benchmark, step_ms
from engine.components.particles import Emitter
from engine.particles.state import GRAVITY
from engine.simulation import DEFAULT_STEP, SimulationSchedule
from engine.systems.particles import ParticleSystem
from engine.testing import make_world
from engine.world import World

LIFETIME = (2.0, 4.0)
GRAVITY_FACTOR = -0.05
DRAG = 0.5
SPEED = (0.5, 1.5)
WARMUP_SECONDS = 4.0  # past the longest life: births and deaths in balance


def steady_emitter(count: int) -> Emitter:
    """An emitter whose rate keeps about ``count`` particles alive."""
    mean_life = sum(LIFETIME) / 2.0
    return Emitter(
        rate=count / mean_life,
        lifetime=LIFETIME,
        speed=SPEED,
        cone=30.0,
        gravity=GRAVITY_FACTOR,
        drag=DRAG,
        spin=(-45.0, 45.0),
        max_particles=int(count * 1.5),
        seed=SEED,
    )


def engine_particles(count: int) -> tuple[World, SimulationSchedule, Emitter]:
    world = make_world()
    emitter = steady_emitter(count)
    world.create_entity(emitter)
    scheduler = SimulationSchedule()
    scheduler.add(ParticleSystem())
    for _ in range(int(WARMUP_SECONDS / DEFAULT_STEP)):
        scheduler.step(world, DEFAULT_STEP)
    return world, scheduler, emitter


@dataclass(slots=True)
class _Particle:
    x: float
    y: float
    z: float
    vx: float
    vy: float
    vz: float
    age: float
    life: float
    rotation: float
    spin: float


class NaiveParticles:
    """One object a particle, a Python loop a step."""

    def __init__(self, count: int) -> None:
        self.rng = random.Random(SEED)
        self.rate = count / (sum(LIFETIME) / 2.0)
        self.carry = 0.0
        self.particles = [self._spawn() for _ in range(count)]
        for p in self.particles:  # as if in steady state: lives part lived
            p.age = self.rng.uniform(0.0, p.life)

    def tick(self, dt: float = DEFAULT_STEP) -> None:
        drag = math.exp(-DRAG * dt)
        fall = GRAVITY * GRAVITY_FACTOR * dt
        alive = []
        for p in self.particles:
            p.age += dt
            if p.age >= p.life:
                continue
            p.vy -= fall
            p.vx *= drag
            p.vy *= drag
            p.vz *= drag
            p.x += p.vx * dt
            p.y += p.vy * dt
            p.z += p.vz * dt
            p.rotation += p.spin * dt
            alive.append(p)
        self.particles = alive
        self.carry += self.rate * dt
        born = math.floor(self.carry)
        self.carry -= born
        for _ in range(born):
            self.particles.append(self._spawn())

    def _spawn(self) -> _Particle:
        rng = self.rng
        cos_theta = rng.uniform(math.cos(math.radians(30.0)), 1.0)
        sin_theta = math.sqrt(1.0 - cos_theta * cos_theta)
        phi = rng.uniform(0.0, 2.0 * math.pi)
        speed = rng.uniform(*SPEED)
        return _Particle(
            0.0,
            0.0,
            0.0,
            sin_theta * math.cos(phi) * speed,
            cos_theta * speed,
            sin_theta * math.sin(phi) * speed,
            0.0,
            rng.uniform(*LIFETIME),
            rng.uniform(0.0, 360.0),
            rng.uniform(-45.0, 45.0),
        )


@register_tick_benchmark("particles", counts=(1000, 10000, 100000))
def bench_particles(count: int, repeats: int) -> tuple[float, float]:
    """Step an emitter holding about ``count`` live particles, engine vs naive."""
    world, scheduler, _ = engine_particles(count)
    ms = step_ms(world, scheduler, repeats)
    naive = NaiveParticles(count)
    naive_ms = median_tick_ms(naive.tick, naive_repeats(count, repeats))
    return ms, naive_ms
