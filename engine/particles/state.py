"""An emitter's live particles as a structure of arrays, and their step in numpy.

Rows [0, count) are alive. Spawning writes new rows at the end; the dead are replaced by the
living from the end of the rows (a step's few deaths move a few rows, not all of them);
integration is a few array operations. Nothing is done per particle
in Python, so 100k particles cost what a few hundred numpy element-wise passes do.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from engine.components.particles import Emitter
    from engine.wind import Wind

GRAVITY = 9.81  # m/s^2, scaled by each emitter's gravity factor
_FIELDS = {"position": 3, "velocity": 3, "age": 0, "life": 0, "size": 0, "rotation": 0, "spin": 0}


class ParticleState:
    """Live particles (position, velocity, age, life, size, rotation, spin) and what the
    next spawn needs: the emitter's random generator and the fraction of a particle its
    rate has accumulated."""

    def __init__(self, capacity: int, seed: int) -> None:
        self.capacity = capacity
        self.count = 0
        self.carry = 0.0
        self.rng = np.random.default_rng(seed)
        self.cone_basis: tuple[tuple, np.ndarray] | None = None  # (direction, axis/u/v rows)
        for name, width in _FIELDS.items():
            shape = (capacity, width) if width else (capacity,)
            setattr(self, name, np.zeros(shape, dtype=np.float32))

    def alive(self, name: str) -> np.ndarray:
        """The live rows of one field (a view)."""
        return getattr(self, name)[: self.count]

    def remove_dead(self) -> None:
        """Drop the particles past their life: each hole below the new count is filled by a
        living particle from above it (order is not kept; drawing sorts what needs it)."""
        dead = self.alive("age") >= self.alive("life")
        holes = np.flatnonzero(dead)
        if len(holes) == 0:
            return
        count = self.count - len(holes)
        holes = holes[holes < count]
        movers = count + np.flatnonzero(~dead[count:])
        for name in _FIELDS:
            array = getattr(self, name)
            array[holes] = array[movers]
        self.count = count

    def clear(self) -> None:
        self.count = 0
        self.carry = 0.0


def step_emitter(
    emitter: Emitter,
    world: np.ndarray,
    dt: float,
    wind: Wind | None = None,
    time: float = 0.0,
) -> None:
    """Age, kill, move and spawn one emitter's particles by ``dt`` seconds; ``world`` is the
    emitter's world matrix (4x4), where new particles start; ``wind`` (the field at ``time``)
    pushes those of an emitter that takes it."""
    state = emitter.state
    if state.count:
        _integrate(emitter, state, dt)
        if wind is not None and emitter.wind > 0.0 and state.count:
            _blow(emitter, state, dt, wind, time)
    wanted = emitter.burst
    emitter.burst = 0
    if emitter.emitting:
        state.carry += emitter.rate * dt
        whole = math.floor(state.carry)
        state.carry -= whole
        wanted += whole
    room = emitter.max_particles - state.count
    if wanted > 0 and room > 0:
        _spawn(emitter, state, min(wanted, room), world)


def warm_up(emitter: Emitter, world: np.ndarray, seconds: float, dt: float = 1.0 / 60.0) -> None:
    """Step an emitter standing at ``world`` for ``seconds`` before its first frame, so a
    fire is burning and smoke already rising when the scene is first seen, not growing
    from nothing."""
    for _ in range(round(seconds / dt)):
        step_emitter(emitter, world, dt)


def _integrate(emitter: Emitter, state: ParticleState, dt: float) -> None:
    """Ageing first (those past their life are gone), then gravity, drag and motion: v gains
    g*dt, is scaled by exp(-drag*dt), and moves x by v*dt (semi-implicit Euler)."""
    state.alive("age")[:] += dt
    state.remove_dead()
    velocity = state.alive("velocity")
    if emitter.gravity:
        velocity[:, 1] -= GRAVITY * emitter.gravity * dt
    if emitter.drag:
        velocity *= math.exp(-emitter.drag * dt)
    state.alive("position")[:] += velocity * dt
    if emitter.spin != (0.0, 0.0):
        state.alive("rotation")[:] += state.alive("spin") * dt


def _blow(emitter: Emitter, state: ParticleState, dt: float, wind: Wind, time: float) -> None:
    """Horizontal velocity closes on the wind's where each particle is: the same field
    that sways the trees, so smoke and leaves lean their way at the same place."""
    velocity = state.alive("velocity")
    air = wind.at(state.alive("position")[:, [0, 2]], time)
    take = 1.0 - math.exp(-emitter.wind * dt)
    velocity[:, 0] += (air[:, 0] - velocity[:, 0]) * take
    velocity[:, 2] += (air[:, 1] - velocity[:, 2]) * take


def _spawn(emitter: Emitter, state: ParticleState, n: int, world: np.ndarray) -> None:
    """``n`` new particles at the end of the rows; one draw of uniforms for all their
    ranges (a call per range would cost more than the arithmetic at a step's few births)."""
    u = state.rng.random((n, 8))
    rows = slice(state.count, state.count + n)
    local = _volume_offsets(emitter, state.rng, n)
    state.position[rows] = local @ world[:3, :3].T + world[:3, 3]
    directions = _cone_directions(emitter, state, u[:, 0], u[:, 1]) @ world[:3, :3].T
    directions /= np.maximum(np.linalg.norm(directions, axis=1, keepdims=True), 1e-12)
    state.velocity[rows] = directions * _within(emitter.speed, u[:, 2])[:, None]
    state.age[rows] = 0.0
    state.life[rows] = _within(emitter.lifetime, u[:, 3])
    state.size[rows] = _within(emitter.size, u[:, 4])
    state.rotation[rows] = _within(emitter.rotation, u[:, 5])
    state.spin[rows] = _within(emitter.spin, u[:, 6])
    state.count += n


def _within(bounds: tuple[float, float], u: np.ndarray) -> np.ndarray:
    low, high = bounds
    return low + (high - low) * u


def _volume_offsets(emitter: Emitter, rng: np.random.Generator, n: int) -> np.ndarray:
    """Spawn points in the emitter's own space: its origin, or uniform in its box or ball."""
    if emitter.volume == "point":
        return np.zeros((n, 3))
    extent = np.asarray(emitter.extent, dtype=np.float64)
    if emitter.volume == "box":
        return rng.uniform(-1.0, 1.0, (n, 3)) * extent
    points = rng.normal(size=(n, 3))
    points /= np.maximum(np.linalg.norm(points, axis=1, keepdims=True), 1e-12)
    return points * (extent[0] * rng.uniform(0.0, 1.0, n) ** (1.0 / 3.0))[:, None]


def _cone_directions(
    emitter: Emitter, state: ParticleState, u0: np.ndarray, u1: np.ndarray
) -> np.ndarray:
    """Unit vectors uniform over the spherical cap within ``cone`` degrees of ``direction``,
    from two uniforms a particle."""
    basis = _basis(emitter, state)
    cos_theta = 1.0 - u0 * (1.0 - math.cos(math.radians(emitter.cone)))
    sin_theta = np.sqrt(np.maximum(1.0 - cos_theta**2, 0.0))
    phi = u1 * (2.0 * math.pi)
    weights = np.stack([cos_theta, sin_theta * np.cos(phi), sin_theta * np.sin(phi)], axis=1)
    return weights @ basis


def _basis(emitter: Emitter, state: ParticleState) -> np.ndarray:
    """Rows (axis, u, v): the emitter's direction and two unit vectors across it, kept
    while the direction stays the same."""
    key = tuple(emitter.direction)
    if state.cone_basis is not None and state.cone_basis[0] == key:
        return state.cone_basis[1]
    axis = np.asarray(key, dtype=np.float64)
    axis /= np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u)
    basis = np.stack([axis, u, np.cross(axis, u)])
    state.cone_basis = (key, basis)
    return basis
