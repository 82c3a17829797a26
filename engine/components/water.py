"""WaterSurface: one square tile of water (plain data; the Water system and passes draw it)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from engine.assets.mesh import ImageData
from engine.errors import AssetError


@dataclass(slots=True)
class WaterSurface:
    """A square of water ``size`` metres across at world ``height``, centred on ``centre``
    (world x, z). Tiles at the same height share one reflection.

    ``wave_speed`` is how many repeats of the wave maps drift by per second;
    ``wave_strength`` how far (a fraction of the screen) the DuDv map bends what is seen in
    and through the water; the maps repeat every ``texture_tile`` metres. ``tint`` (sRGB) is
    the colour of deep water, reached through about ``murk_depth`` metres of it; the water
    fades into the shore over ``edge_softness`` metres of depth. ``shine_damper`` and
    ``reflectivity`` shape the sun's highlights on the waves. ``dudv_map`` and ``normal_map``
    (data maps of one size, given together) replace the engine's generated ones.
    """

    size: float = 20.0
    height: float = 0.0
    centre: tuple[float, float] = (0.0, 0.0)
    wave_speed: float = 0.03
    wave_strength: float = 0.015
    texture_tile: float = 8.0
    tint: tuple[float, float, float] = (0.10, 0.28, 0.30)
    murk_depth: float = 2.5
    edge_softness: float = 0.4
    shine_damper: float = 40.0
    reflectivity: float = 0.8
    dudv_map: ImageData | None = None
    normal_map: ImageData | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.size) and self.size > 0):
            raise ValueError(f"water tile size must be a positive number, got {self.size}")
        for name in ("texture_tile", "murk_depth", "edge_softness", "shine_damper"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"water {name} must be positive, got {value}")
        for name in ("height", "wave_speed"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"water {name} must be a finite number, got {getattr(self, name)}")
        if not (math.isfinite(self.wave_strength) and self.wave_strength >= 0):
            raise ValueError(f"water wave_strength must be >= 0, got {self.wave_strength}")
        if len(self.centre) != 2:
            raise ValueError(f"water centre must be (x, z), got {self.centre!r}")
        _check_maps(self.dudv_map, self.normal_map)


def _check_maps(dudv: ImageData | None, normal: ImageData | None) -> None:
    if dudv is None and normal is None:
        return
    for name, image in (("dudv_map", dudv), ("normal_map", normal)):
        if not isinstance(image, ImageData):
            raise AssetError(
                None, f"water {name} must be an ImageData (both maps, or neither), got {image!r}"
            )
    if (dudv.width, dudv.height) != (normal.width, normal.height):
        raise AssetError(
            normal.source,
            f"water normal map is {normal.width}x{normal.height} but its DuDv map "
            f"{dudv.source} is {dudv.width}x{dudv.height}: they must match",
        )
