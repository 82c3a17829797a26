"""Helpers for users' own tests: a fake world with no window and no GPU, ticking systems,
and extracting a frame's queue.

world = make_world()
world.create_entity(Transform(), FreeFlyController())
world.resource(Input).keys_down.add("w")
tick(world, CameraSystem(), dt=0.1, steps=10)
queue = extract(world)  # the engine's frame systems; queue.batches, .terrain, .shadows...
queue = extract(world, [ViewSystem(), MySystem()])  # or only these, in stage order
app = FakeApp(); build_my_scene(app)  # a scene builder, without a window or a GPU

A real App (headless is enough) driven as a player would, through the same event queue
the window feeds (``app.events``), so a test sees what the player would:

app = App(size=(320, 180), headless=True, strict=True); build_my_scene(app)
hold_key(app, "w"); run_frames(app, 30); release_key(app, "w")  # half a second of walking
click(app, 120, 40); run_frames(app)  # screen pixels, y down from the top, as the GUI counts
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Protocol

from engine.extraction import ExtractionSchedule, default_extraction
from engine.frame.queue import RenderQueue
from engine.input_events import InputQueue
from engine.resources import ActiveCamera, Clock, Environment, Input, Viewport
from engine.simulation import DEFAULT_STEP, SimulationSchedule
from engine.systems.base import ExtractionSystem, System
from engine.world import World

if TYPE_CHECKING:
    from engine.app import App


class FakeApp:
    """What a scene builder uses of an App (``world``, ``set_camera``, ``add_system``), with
    no window and no GL: the systems it adds are kept in ``systems``, in order."""

    def __init__(self, size: tuple[int, int] = (256, 256)) -> None:
        self.world = make_world(size)
        self.systems: list[System | ExtractionSystem] = []
        self.events = InputQueue()  # what the input helpers queue; a test applies it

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


class Driven(Protocol):
    """What the input helpers drive: an App, or a FakeApp (which a test then applies)."""

    events: InputQueue


# Driving an App's input. Each helper queues events on ``app.events`` (an App's or a
# FakeApp's InputQueue), exactly as the window's handlers do: they land in the Input, in
# order, at the start of the next frame that runs a step (run_frames).


def hold_key(app: Driven, name: str) -> None:
    """Press key ``name`` ("w", "space", "left_shift") and keep it down."""
    app.events.key_press(name)


def release_key(app: Driven, name: str) -> None:
    app.events.key_release(name)


def tap_key(app: Driven, name: str) -> None:
    """Press and release ``name`` before the next frame: one ``keys_pressed`` edge."""
    hold_key(app, name)
    release_key(app, name)


def type_text(app: Driven, text: str) -> None:
    app.events.type_text(text)


def move_mouse(app: Driven, x: float, y: float) -> None:
    """Move the mouse to screen pixel (``x``, ``y``) (y down from the top)."""
    app.events.mouse_move(x, y)


def mouse_down(app: Driven, x: float, y: float, button: str = "left") -> None:
    app.events.mouse_press(button, x, y)


def mouse_up(app: Driven, x: float, y: float, button: str = "left") -> None:
    app.events.mouse_release(button, x, y)


def click(app: Driven, x: float, y: float, button: str = "left", double: bool = False) -> None:
    """A quick click (two with ``double``) at (``x``, ``y``), press and release before the
    next frame, as ``xdotool click`` gives one."""
    for _ in range(2 if double else 1):
        mouse_down(app, x, y, button)
        mouse_up(app, x, y, button)


def scroll(app: Driven, clicks: float, clicks_x: float = 0.0) -> None:
    """Turn the wheel ``clicks`` up (negative: down)."""
    app.events.scroll(clicks, clicks_x)


def run_frames(app: App, frames: int = 1) -> None:
    """Run ``frames`` frames of a real App (headless: each one fixed step), the queued
    input applied at the start of the first."""
    app.run(frames=frames)
