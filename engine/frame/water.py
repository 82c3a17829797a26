"""The water's part of the render queue: plain data the Water system writes, no GL.

One :class:`WaterLevel` per water height in view: its visible tiles (:class:`WaterTile`, what
the passes read of each WaterSurface, copied out of the world), where on screen they
lie, and the queue its reflection is drawn from (the mirrored camera, the clip plane, the
batches and terrain chunks that camera sees). Every tile of a level shares that reflection;
the refraction is shared by all levels (taken from the main pass, or one scene drawn per
level with ``refraction == "pass"``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from engine.assets.mesh import ImageData

if TYPE_CHECKING:
    from engine.frame.queue import RenderQueue

# Tiles at heights closer than this share one reflection.
HEIGHT_QUANTUM = 1e-3


def height_key(height: float) -> int:
    """The key of a water height: tiles, reflections and occlusion queries at heights within
    HEIGHT_QUANTUM of each other share it."""
    return round(height / HEIGHT_QUANTUM)


@dataclass(frozen=True, slots=True)
class WaterTile:
    """One visible water tile as the passes draw it: a WaterSurface's numbers and maps, copied
    into the frame so that the queue holds no live component (see WaterSurface for what each
    means)."""

    size: float
    height: float
    centre: tuple[float, float]
    wave_strength: float
    texture_tile: float
    tint: tuple[float, float, float]
    murk_depth: float
    edge_softness: float
    shine_damper: float
    reflectivity: float
    dudv_map: ImageData | None = None
    normal_map: ImageData | None = None


@dataclass(slots=True)
class WaterLevel:
    """The visible water at one height.

    ``screen_rect`` is (x0, y0, x1, y1) in the main view's normalised device coordinates,
    padded for the waves' distortion; the reflection needs only that part of the screen
    (flipped upside down: the mirrored camera sees the surface there with y negated).
    ``reflection`` is None when the camera is under the surface. ``refraction`` is the
    scene below the surface from the main camera, drawn in "pass" refraction mode (and
    where the main target's depth cannot be copied).
    """

    height: float
    tiles: list[WaterTile]
    screen_rect: tuple[float, float, float, float]
    reflection: RenderQueue | None = None
    refraction: RenderQueue | None = None
    wave_offset: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))


@dataclass(slots=True)
class WaterFrame:
    """All water to draw this frame, and how: framebuffer sizes as fractions of the target.

    ``refraction`` is "copy" (the main pass's colour and depth, copied after the opaque
    scene) or "pass" (a separate scene render at ``refraction_scale``).
    """

    levels: list[WaterLevel]
    reflection_scale: float
    refraction: str = "copy"
    refraction_scale: float = 1.0

    @property
    def tiles(self) -> int:
        return sum(len(level.tiles) for level in self.levels)
