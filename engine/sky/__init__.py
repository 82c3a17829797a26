"""The sky and the day/night cycle: the curves of the day and the generated cube maps.

Pure numpy (no GL): :mod:`engine.sky.cycle` turns an hour into sun, light, fog and sky blend;
:mod:`engine.sky.generate` makes the four time-of-day cube maps (cached on disk).
"""

from engine.sky.cycle import MAP_NAMES, SkyState, blend_weights, sky_state, sun_direction
from engine.sky.generate import generate_sky_maps, sky_cubemaps

__all__ = [
    "MAP_NAMES",
    "SkyState",
    "blend_weights",
    "generate_sky_maps",
    "sky_cubemaps",
    "sky_state",
    "sun_direction",
]
