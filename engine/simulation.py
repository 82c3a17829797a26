"""Running systems: the fixed-step accumulator and the ordered system list.

Shared by the App (driven by pyglet's clock) and engine.testing (driven by a test), so both
tick systems the same way.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from engine.deprecation import warn_once
from engine.resources import Clock, Input
from engine.schedule import SystemList
from engine.stats import FrameStats
from engine.systems.animation import AnimationSystem
from engine.systems.audio import AudioSystem
from engine.systems.base import SIMULATION_STAGES, System
from engine.systems.camera import CameraSystem
from engine.systems.daynight import DayNightSystem
from engine.systems.particles import ParticleSystem
from engine.systems.terrain_follow import TerrainFollowSystem
from engine.systems.transform import TransformSystem
from engine.systems.weather import WeatherSystem
from engine.wind import Wind
from engine.world import World

DEFAULT_STEP = 1.0 / 60.0
DEFAULT_MAX_STEPS = 5


@dataclass(slots=True)
class FixedStep:
    """Turns variable frame times into whole fixed steps, at most ``max_steps`` per frame.

    A frame slower than ``max_steps`` steps drops the rest rather than spiralling: the game
    slows down instead of freezing.
    """

    step: float = DEFAULT_STEP
    max_steps: int = DEFAULT_MAX_STEPS
    accumulator: float = 0.0

    def __post_init__(self) -> None:
        if self.step <= 0 or self.max_steps < 1:
            raise ValueError("fixed step must be positive and max_steps at least 1")

    def advance(self, frame_dt: float) -> int:
        self.accumulator += max(frame_dt, 0.0)
        steps = min(int(self.accumulator / self.step + 1e-9), self.max_steps)
        self.accumulator -= steps * self.step
        if steps == self.max_steps:
            self.accumulator = min(self.accumulator, self.step)
        return steps


class SimulationSchedule(SystemList[System]):
    """The simulation's systems, in SIMULATION_STAGES order, run every fixed step."""

    kind = System
    stages = SIMULATION_STAGES

    def step(
        self, world: World, dt: float, stats: FrameStats | None = None, catch: bool = False
    ) -> None:
        """One fixed step of every system; with ``catch``, a failing system is logged, not fatal."""
        clock = world.try_resource(Clock)
        if clock is not None:
            clock.dt = dt
        for system in self.systems:
            start = time.perf_counter()
            try:
                system.update(world, dt)
            except Exception as exc:
                if not catch:
                    raise
                self.report(system, exc, stats)
            if stats is not None:
                stats.systems_ms[system.name].append((time.perf_counter() - start) * 1000)
        if clock is not None:
            clock.time += dt
        inp = world.try_resource(Input)
        if inp is not None:
            inp.end_frame()


def default_simulation() -> SimulationSchedule:
    """The App's own simulation systems, in stage order: the camera controllers, then
    TerrainFollowSystem (so an ``OnTerrain`` entity stands on the ground with no set-up,
    after whatever the game and camera stages moved), day/night, animation, transforms, sound and
    particles. A scene that adds its own TerrainFollowSystem should replace this one
    (``app.replace_system``), not add a second."""
    scheduler = SimulationSchedule()
    for system in (
        CameraSystem(),
        TerrainFollowSystem(),
        DayNightSystem(),
        WeatherSystem(Wind),  # after the day's light and fog, which it dims; scales the wind
        AnimationSystem(),
        TransformSystem(),
        AudioSystem(),  # silent; a window's App plays through the device
        ParticleSystem(),
    ):
        scheduler.add(system)
    return scheduler


class Scheduler(SimulationSchedule):
    """The old name of :class:`SimulationSchedule` (beside ``ExtractionSchedule``), kept for
    one release: it works the same and warns once."""

    def __init__(self) -> None:
        warn_once("engine.simulation.Scheduler", "engine.simulation.SimulationSchedule")
        super().__init__()
