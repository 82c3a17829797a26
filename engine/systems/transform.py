"""Transform system: world matrices for everything that moved, in one numpy pass."""

from __future__ import annotations

from engine.systems.base import System
from engine.world import World


class TransformSystem(System):
    """Works out world matrices (parents first) for every Transform changed since the last
    step, in one numpy pass over the world's transform store; ``last_updated`` is how many
    it wrote."""

    stage = "transform"

    def __init__(self) -> None:
        self.last_updated = 0

    def update(self, world: World, dt: float) -> None:
        self.last_updated = world.transforms.update()
