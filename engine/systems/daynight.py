"""DayNight: advances the TimeOfDay and sets sun, light, ambient, fog and sky from it.

Everything comes from one call to :func:`engine.sky.cycle.sky_state` with the same hour, so
the sky, the light on the terrain and the fog always agree. Pure numpy; no GL.
"""

from __future__ import annotations

import math

from engine.components.light import DirectionalLight
from engine.components.sky import Sky
from engine.resources import Environment, TimeOfDay
from engine.sky.cycle import HOURS_PER_DAY, SkyState, sky_state
from engine.systems.base import System
from engine.world import World


def advance_hours(time: TimeOfDay, dt: float) -> float:
    """The hour after ``dt`` seconds (unchanged while paused), folded into [0, 24)."""
    hours = float(time.hours)
    if not math.isfinite(hours):
        hours = 12.0
    if not time.paused and time.day_length > 0:
        hours += dt * time.speed * HOURS_PER_DAY / time.day_length
    return hours % HOURS_PER_DAY


def _vec(values) -> tuple[float, float, float]:
    return (float(values[0]), float(values[1]), float(values[2]))


def apply_state(world: World, state: SkyState) -> None:
    """Write ``state`` into every DirectionalLight and Sky and into the Environment."""
    for _, light in world.get_component(DirectionalLight):
        light.direction = _vec(state.light_direction)
        light.color = _vec(state.light_color)
    env = world.try_resource(Environment)
    if env is not None:
        env.fog_color = state.fog_color
        env.ambient = state.ambient
    for _, sky in world.get_component(Sky):
        sky.weights = tuple(float(w) for w in state.weights)
        sky.sun_direction = _vec(state.sun)
        sky.moon_direction = _vec(state.moon)
        sky.sun_disc = _vec(state.sun_disc)
        sky.moon_disc = _vec(state.moon_disc)
        sky.glow = _vec(state.glow)


class DayNightSystem(System):
    """Moves the time of day on; does nothing in a world without a TimeOfDay resource.

    It owns the scene's DirectionalLights (direction and colour; ``intensity`` stays the
    scene's), the Environment's fog colour and ambient level, and the Skies' blend, sun,
    moon and rotation.
    """

    stage = "daynight"

    def update(self, world: World, dt: float) -> None:
        time = world.try_resource(TimeOfDay)
        if time is None:
            return
        time.hours = advance_hours(time, dt)
        apply_state(world, sky_state(time.hours))
        for _, sky in world.get_component(Sky):
            sky.rotation = (sky.rotation + sky.rotation_speed * dt) % 360.0


def set_time(world: World, hours: float) -> None:
    """Jump to ``hours`` (wrapped into 0-24) and apply it at once, before the next step.

    Adds a TimeOfDay resource if the world has none.
    """
    if not math.isfinite(hours):
        raise ValueError(f"time of day must be a finite number of hours, got {hours}")
    time = world.try_resource(TimeOfDay)
    if time is None:
        time = TimeOfDay()
        world.set_resource(time)
    time.hours = float(hours) % HOURS_PER_DAY
    apply_state(world, sky_state(time.hours))
