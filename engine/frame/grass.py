"""The frame's grass section: which tiles of blades to draw, how many of each, and how.

Written by the grass system (``engine.systems.grass``) from terrains that carry a Grass;
the blades themselves are made and cached by ``engine.terrain.grass``. Plain data.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(slots=True)
class GrassTileDraw:
    """The first ``count`` blades (by rank) of one tile; ``key`` names its blades for the
    GPU buffer that holds them (the same key, the same blades)."""

    key: tuple
    blades: np.ndarray  # (N, 7) float32, see engine.terrain.grass
    count: int


@dataclass(slots=True)
class GrassField:
    """One terrain's grass in view: its tiles and its blades' look (colours sRGB)."""

    tiles: list[GrassTileDraw]
    width: float
    sway: float
    base_color: tuple[float, float, float]
    tip_color: tuple[float, float, float]


@dataclass(slots=True)
class GrassFrame:
    """Every grass field in view, how far grass reaches (``distance``, thinning from
    ``full`` metres), and up to four characters that push blades aside: rows of x, y, z,
    reach."""

    fields: list[GrassField] = field(default_factory=list)
    distance: float = 0.0
    full: float = 0.0
    pushers: np.ndarray = field(default_factory=lambda: np.zeros((4, 4), np.float32))

    @property
    def blades(self) -> int:
        """Blades drawn this frame (in the tiles in view)."""
        return sum(t.count for f in self.fields for t in f.tiles)
