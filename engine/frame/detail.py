"""The frame's detail section: the quality knobs the passes need, as plain data.

Render passes read only the queue, so what they take from ``QualitySettings`` (which mesh
a whole batch draws with, how wide a cross-fade band is, how sharp the ground's layers
are) travels here, written each frame by the view system from the world's settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from engine.quality import QualitySettings

_DEFAULTS = QualitySettings()


@dataclass(frozen=True, slots=True)
class DetailSettings:
    """``lod_distance``: a whole batch (a view whose batches were not split per instance)
    past it draws its stand-in, and shadow cascades past the first draw stand-ins only
    where it is finite; ``lod_fade_fraction``: the cross-fade band's width, as a fraction
    of its edge's distance; ``ground_sharpness``: the terrain layers' mip bias."""

    lod_distance: float = _DEFAULTS.lod_distance
    lod_fade_fraction: float = _DEFAULTS.lod_fade_fraction
    ground_sharpness: float = _DEFAULTS.ground_sharpness

    @classmethod
    def of(cls, quality: QualitySettings) -> DetailSettings:
        return cls(quality.lod_distance, quality.lod_fade_fraction, quality.ground_sharpness)

    @property
    def stand_ins(self) -> bool:
        """Whether stand-ins are drawn at all (an infinite LOD distance: never)."""
        return math.isfinite(self.lod_distance)
