"""Warm by the fire: a trigger round the campfire, and a line on screen while the player
stands in it.

The campfire's trigger (a Collider with ``trigger=True`` and a :class:`Hearth`) is sensed by
the engine's CharacterSystem; the WarmthSystem, added after it, reads the TriggerEvents of
the same step and shows "Warm by the fire" at the top of the window while any character is
inside a hearth's trigger.
"""

from __future__ import annotations

from dataclasses import dataclass

from engine.collision import TriggerEvents
from engine.components import Collider, Transform
from engine.components.gui import GuiNode, TextLabel
from engine.gui.layout import Place
from engine.gui.style import TextStyle
from engine.systems.base import System
from engine.world import World

WARM_RADIUS = 3.2  # metres from the fire's foot
WARM_TEXT = "Warm by the fire"
WARM_COLOUR = (1.0, 0.78, 0.45, 1.0)


@dataclass(slots=True)
class Hearth:
    """Marks a trigger that warms the characters standing in it."""

    text: str = WARM_TEXT


def add_hearth(app, position: tuple[float, float, float]) -> int:
    """The warm trigger round a fire standing at ``position``; its entity."""
    return app.world.create_entity(
        Transform(position=position),
        Collider("sphere", radius=WARM_RADIUS, trigger=True),
        Hearth(),
    )


class WarmthSystem(System):
    """Shows the hearth's line while a character is in its trigger (see the module's notes).
    The label is made the first time someone is warm, and kept (a GUI entity outlives a new
    world from another seed)."""

    stage = "game"

    def __init__(self) -> None:
        self.label: int | None = None
        self.warm: set[tuple[int, int]] = set()

    def update(self, world: World, dt: float) -> None:
        events = world.try_resource(TriggerEvents)
        if events is None:
            return
        for pair in events.entered:
            if world.has_component(pair[0], Hearth):
                self.warm.add(pair)
        self.warm.difference_update(events.exited)
        if self.warm and self.label is None:
            hearth = world.component(next(iter(self.warm))[0], Hearth)
            self.label = world.create_entity(
                GuiNode(Place(0, 70, 320, 32, anchor="top")),
                TextLabel(
                    hearth.text,
                    size_px=22,
                    style=TextStyle(color=WARM_COLOUR, shadow_offset=(1.0, 1.5)),
                    align="centre",
                    valign="centre",
                ),
            )
        if self.label is not None and world.entity_exists(self.label):
            world.component(self.label, GuiNode).visible = bool(self.warm)
