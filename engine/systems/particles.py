"""ParticleSystem: every emitter's particles stepped in the simulation's particle stage.

Each emitter's particles are arrays (engine.particles.state): ageing, removal of the dead,
gravity, drag, motion and spawning are a few numpy operations an emitter, never a Python
object per particle. An emitter spawns where its entity is this step: the particle stage
runs after the transform stage, so a parented one is where this step's world matrices put
it; an unparented Transform is composed here, in double precision.
"""

from __future__ import annotations

import numpy as np

from engine.components.particles import Emitter
from engine.components.transform import Transform
from engine.math.transforms import compose_matrices
from engine.particles.state import step_emitter
from engine.resources import Clock
from engine.systems.base import System
from engine.wind import Wind
from engine.world import World

_IDENTITY = np.eye(4)


def emitter_matrix(transform: Transform | None) -> np.ndarray:
    """Where an emitter is now (4x4), from its Transform (identity without one)."""
    if transform is None:
        return _IDENTITY
    if transform.parent is not None:
        return transform.world_matrix.astype(np.float64)
    return compose_matrices(
        transform.position[None], transform.rotation[None], transform.scale[None], np.float64
    )[0]


class ParticleSystem(System):
    """Steps every Emitter's particles each fixed step (spawn at the emitter, age, move,
    remove the dead), as arrays, pushed by the world's Wind where an emitter takes it; the
    particle draws are extracted from them per frame."""

    stage = "particle"

    def update(self, world: World, dt: float) -> None:
        wind = world.try_resource(Wind)
        if wind is not None and wind.strength <= 0.0:
            wind = None
        clock = world.try_resource(Clock) or Clock()
        for entity, emitter in world.get_component(Emitter):
            place = emitter_matrix(world.try_component(entity, Transform))
            step_emitter(emitter, place, dt, wind, clock.time)
