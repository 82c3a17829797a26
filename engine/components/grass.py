"""Grass: dense blades over a terrain, on the entity that holds its Terrain.

Plain data. Blades are never entities: they are placed per tile of ground near the camera
(``engine.terrain.grass``), where the terrain's blend map gives ``layer`` (the grass layer:
the background, by the engine's ground), drawn instanced, bent by the world's Wind and
pushed aside by characters. How many grow a square metre and how far they reach are
quality knobs (``QualitySettings.grass_density``, ``grass_distance``), not the component's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from engine.components.terrain import LAYER_NAMES


@dataclass(slots=True)
class Grass:
    """``layer``: the blend-map layer grass grows on ("background", "red", "green",
    "blue"), thinning where its weight is lower; ``height`` (low, high) and ``width`` of a
    blade in metres; ``base_color`` and ``tip_color`` (sRGB) from root to tip;
    ``max_slope`` (degrees) above which none grows; ``sway``: metres a blade's tip leans
    per m/s of wind; ``seed`` makes a different but repeatable field."""

    layer: str = "background"
    height: tuple[float, float] = (0.25, 0.5)
    width: float = 0.05
    base_color: tuple[float, float, float] = (0.16, 0.27, 0.07)
    tip_color: tuple[float, float, float] = (0.47, 0.58, 0.22)
    max_slope: float = 35.0
    sway: float = 0.03
    seed: int = 0

    def __post_init__(self) -> None:
        if self.layer not in LAYER_NAMES:
            raise ValueError(f"grass layer must be one of {LAYER_NAMES}, got {self.layer!r}")
        low, high = (float(v) for v in self.height)
        if not (0.0 < low <= high and math.isfinite(high)):
            raise ValueError(
                f"grass height must be (low, high) with 0 < low <= high: {self.height}"
            )
        self.height = (low, high)
        if not (math.isfinite(self.width) and self.width > 0.0):
            raise ValueError(f"grass width must be > 0, got {self.width}")
        if not 0.0 < self.max_slope <= 90.0:
            raise ValueError(f"grass max_slope must be in (0, 90] degrees, got {self.max_slope}")
        if not (math.isfinite(self.sway) and self.sway >= 0.0):
            raise ValueError(f"grass sway must be >= 0, got {self.sway}")
