"""FlickerSystem: every FlickerLight's clock advanced and its PointLight rewritten, each step
(the signal itself is :mod:`engine.particles.flicker`'s)."""

from __future__ import annotations

import numpy as np

from engine.components.light import FlickerLight, PointLight
from engine.particles.flicker import flicker_light, flicker_signal
from engine.systems.base import System
from engine.world import World


class FlickerSystem(System):
    """Advances every FlickerLight's clock and rewrites its entity's PointLight."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        pairs = world.get_components(FlickerLight, PointLight)
        if not pairs:
            return
        for _, (flicker, _) in pairs:
            flicker.time += dt
        flickers = [flicker for _, (flicker, _) in pairs]
        signals = flicker_signal(
            np.array([f.time for f in flickers]),
            np.array([f.seed for f in flickers]),
            np.array([f.speed for f in flickers]),
        )
        for (_, (flicker, light)), signal in zip(pairs, signals.tolist(), strict=True):
            flicker_light(flicker, light, signal)
