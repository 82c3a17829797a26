"""Transform system: world matrices for everything that moved, in one numpy pass."""

from __future__ import annotations

from engine.systems.base import System
from engine.world import World


class TransformSystem(System):
    stage = "transform"

    def __init__(self) -> None:
        self.last_updated = 0

    def update(self, world: World, dt: float) -> None:
        self.last_updated = world.transforms.update()
