"""Helpers for users' own tests: a fake world with no window and no GPU, ticking systems,
and extracting a frame's queue.

world = make_world()
world.create_entity(Transform(), FreeFlyController())
world.resource(Input).keys_down.add("w")
tick(world, CameraSystem(), dt=0.1, steps=10)
queue = extract(world)  # the engine's frame systems; queue.batches, .terrain, .shadows...
queue = extract(world, [ViewSystem(), MySystem()])  # or only these, in stage order
app = FakeApp(); build_my_scene(app)  # a scene builder, without a window or a GPU
"""

from __future__ import annotations

from collections.abc import Iterable

from engine.extraction import ExtractionSchedule, default_extraction
from engine.frame.queue import RenderQueue
from engine.resources import ActiveCamera, Clock, Environment, Input, Viewport
from engine.simulation import DEFAULT_STEP, SimulationSchedule
from engine.systems.base import ExtractionSystem, System
from engine.world import World


class FakeApp:
    """What a scene builder uses of an App (``world``, ``set_camera``, ``add_system``), with
    no window and no GL: the systems it adds are kept in ``systems``, in order."""

    def __init__(self, size: tuple[int, int] = (256, 256)) -> None:
        self.world = make_world(size)
        self.systems: list[System | ExtractionSystem] = []

    def set_camera(self, entity: int) -> None:
        self.world.resource(ActiveCamera).entity = entity

    def add_system(self, system: System | ExtractionSystem) -> System | ExtractionSystem:
        self.systems.append(system)
        return system


def make_world(size: tuple[int, int] = (256, 256)) -> World:
    """A fresh, isolated world with the resources the App would give it."""
    world = World()
    for resource in (Input(), Clock(), ActiveCamera(), Viewport(*size), Environment()):
        world.set_resource(resource)
    return world


def tick(
    world: World,
    systems: System | Iterable[System],
    dt: float = DEFAULT_STEP,
    steps: int = 1,
) -> None:
    """Run ``systems`` (in stage order) for ``steps`` fixed steps of ``dt``; errors propagate."""
    scheduler = SimulationSchedule()
    for system in [systems] if isinstance(systems, System) else systems:
        scheduler.add(system)
    for _ in range(steps):
        scheduler.step(world, dt)


def extract(
    world: World,
    systems: ExtractionSchedule | Iterable[ExtractionSystem] | None = None,
) -> RenderQueue:
    """One frame's queue from ``systems`` (an ExtractionSchedule, kept across frames as the
    App keeps its own, or a list run in stage order; by default the engine's frame systems,
    fresh); errors propagate."""
    if systems is None:
        schedule = default_extraction()
    elif isinstance(systems, ExtractionSchedule):
        schedule = systems
    else:
        schedule = ExtractionSchedule(list(systems))
    return schedule.run(world)
