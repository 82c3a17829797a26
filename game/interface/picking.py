"""Clicking the world: a click (a left press and release without dragging, away from the
GUI) on a tree, rock or bush names it at the bottom of the window; a click on the ground puts
a marker there and says where it is.

``ClickPicker`` runs in the "input" stage after the GuiSystem, so a click on a button never
reaches it (the GUI keeps the buttons it takes), and a drag to look around is not a click.
It asks ``engine.picking.pick`` what is under the mouse, through the active camera.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

from engine.assets.mesh import Material, Model
from engine.assets.shapes import box
from engine.components import MeshRenderer, Transform
from engine.picking import RaycastHit, pick
from engine.resources import Clock, Input
from engine.systems.base import ExtractionSystem
from engine.world import World

CLICK_SLOP = 6.0  # pixels the mouse may move between press and release and still click
MARKER_HEIGHT = 1.2
_PROCEDURAL = re.compile(r"<procedural ([A-Za-z_]+?)(?: \d+)?>")

Say = Callable[[World, str, float], None]


def thing_name(world: World, entity: int) -> str:
    """What to call ``entity``: its model's name ("pine tree", "rock"), or its number."""
    renderer = world.try_component(entity, MeshRenderer)
    if renderer is None:
        return f"entity {entity}"
    source = renderer.model.source
    found = _PROCEDURAL.fullmatch(source)
    name = found.group(1) if found else Path(source.strip("<>")).stem
    return name.replace("_", " ") or f"entity {entity}"


class ClickPicker(ExtractionSystem):
    """Names what a click lands on, or marks the ground there (see the module's notes);
    ``say(world, text, now)`` shows a message. ``last`` is the last click's hit."""

    stage = "input"

    def __init__(self, say: Say, button: str = "left") -> None:
        self.say = say
        self.button = button
        self.last: RaycastHit | None = None
        self.marker: int | None = None
        self._down: tuple[float, float] | None = None
        self._marker_model = Model.single(
            box(0.12, MARKER_HEIGHT, 0.12), Material(base_color=(1.0, 0.35, 0.1, 1.0))
        )

    def extract(self, world: World, frame) -> None:
        inp = world.try_resource(Input)
        if inp is None:
            return
        for event in inp.mouse_events:  # what the GUI left to the game, in order
            if event.button != self.button:
                continue
            if event.kind == "press":
                self._down = (event.x, event.y)
            elif self._down is not None:
                start, self._down = self._down, None
                if abs(event.x - start[0]) + abs(event.y - start[1]) <= CLICK_SLOP:
                    self.click(world, event.x, event.y)

    def click(self, world: World, x: float, y: float) -> RaycastHit | None:
        """Pick at screen pixel (``x``, ``y``) (y down from the top) and say what is there."""
        clock = world.try_resource(Clock)
        now = clock.time if clock is not None else 0.0
        try:
            hit = pick(world, x, y)
        except ValueError:  # no camera to pick from
            return None
        self.last = hit
        if hit is None:
            self.say(world, "Only sky there", now)
        elif hit.entity is not None and hit.entity != self.marker:
            self.say(world, f"A {thing_name(world, hit.entity)}, {hit.distance:.0f} m away", now)
        else:
            px, py, pz = (float(v) for v in hit.point)
            self._place_marker(world, (px, py, pz))
            self.say(world, f"Ground at x {px:.0f}, z {pz:.0f}: {py:.1f} m up", now)
        return hit

    def _place_marker(self, world: World, point: tuple[float, float, float]) -> None:
        position = (point[0], point[1] + MARKER_HEIGHT / 2, point[2])
        if self.marker is None or not world.entity_exists(self.marker):
            self.marker = world.create_entity(
                Transform(position=position),
                MeshRenderer(self._marker_model, cast_shadows=False),
            )
        else:
            world.component(self.marker, Transform).position = position
