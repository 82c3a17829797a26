"""The particles' part of the render queue: one instanced draw per emitter, plain arrays.

Each instance row is a camera-facing quad: centre (3), size (1, metres across), rotation
(1, radians), colour (4: sRGB multipliers and alpha), atlas frame (1) and blend towards the
next frame (1). Alpha-blended draws hold their particles back to front; draws are listed
back to front too, so the pass draws them in order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.mesh import ImageData

INSTANCE_WIDTH = 11  # floats a particle: centre 3, size 1, rotation 1, colour 4, frame 2


@dataclass(eq=False, slots=True)
class ParticleDraw:
    texture: ImageData | None
    atlas: tuple[int, int]  # rows, columns
    additive: bool
    lit: bool
    instances: np.ndarray  # (N, INSTANCE_WIDTH) float32
    distance: float  # from the eye to the emitter's particles, for ordering draws

    @property
    def count(self) -> int:
        return len(self.instances)
