"""Sky: the skybox cube maps and what the time of day shows of them (plain data)."""

from __future__ import annotations

from dataclasses import dataclass

from engine.assets.cubemap import CubeMapData


@dataclass(slots=True)
class Sky:
    """A skybox drawn behind everything.

    ``maps`` are the time-of-day cube maps in the order night, dawn, day, dusk (see
    ``engine.sky.sky_cubemaps``), or a single map for a fixed sky. ``weights`` says how much
    of each shows (at most two non-zero); the DayNight system writes it, and the sun and
    moon fields, from the TimeOfDay resource. Directions point from the ground towards the
    body; colours are linear (zero hides a disc). ``rotation`` (degrees about +Y) advances by
    ``rotation_speed`` degrees per second, so clouds drift and stars wheel. ``overcast``
    (0-1, the WeatherSystem writes it from the weather's cloudiness) greys the dome over.
    """

    maps: tuple[CubeMapData, ...]
    weights: tuple[float, ...] = (0.0, 0.0, 1.0, 0.0)
    rotation: float = 0.0
    rotation_speed: float = 0.5
    sun_direction: tuple[float, float, float] = (0.0, 0.87, 0.5)
    moon_direction: tuple[float, float, float] = (0.0, -0.87, -0.5)
    sun_disc: tuple[float, float, float] = (4.0, 3.8, 3.4)
    moon_disc: tuple[float, float, float] = (0.0, 0.0, 0.0)
    glow: tuple[float, float, float] = (0.5, 0.45, 0.35)
    overcast: float = 0.0
