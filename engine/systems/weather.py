"""WeatherSystem: steps the Weather's transition and lays its look over the day's.

It runs in the "daynight" stage after the DayNight system, so each step it starts from the
light, fog and sky the hour gave and dims, greys and thickens them by the weather: the sun's
direct light loses ``light_dim``, the fog grows ``1 + fog_boost`` times denser and turns
towards a grey overcast of its own colour, the sky's dome greys over by ``cloudiness`` and
its clouds drift faster with the wind. Values it changes are remembered, so in a world
without a TimeOfDay (nothing rewrites them each step) it never compounds its own change.
It keeps the rain and snow emitters (engine.particles.precipitation) over the active
camera. Pure numpy; no GL.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from engine.cameras import active_camera
from engine.components.light import DirectionalLight
from engine.components.particles import Emitter
from engine.components.sky import Sky
from engine.components.transform import Transform
from engine.frame.queue import WeatherFrame
from engine.particles import precipitation
from engine.quality import QualitySettings
from engine.resources import Clock, Environment
from engine.systems.base import System
from engine.weather import Weather
from engine.world import World

# Without a Wind resource the clouds drift as in this wind (m/s), and at its strength the
# sky turns at its own rotation_speed; stronger winds turn it faster in proportion.
DEFAULT_WIND_SPEED = 3.0
OVERCAST_GREY = 0.6  # the overcast fog's brightness, times its own grey


def wind_of(world: World, wind_type: type | None, weather: Weather) -> tuple[np.ndarray, float]:
    """(xz unit direction, speed) of the world's wind resource of ``wind_type``, read by
    its ``direction`` and ``strength`` (which already carries the weather's
    ``wind_strength``, fed into it where the two meet); where there is none, a fixed
    westerly drift of DEFAULT_WIND_SPEED times ``wind_strength``."""
    wind = world.try_resource(wind_type) if wind_type is not None else None
    if wind is None:
        return np.array([1.0, 0.0]), DEFAULT_WIND_SPEED * weather.wind_strength
    direction = np.asarray(wind.direction, dtype=np.float64).reshape(-1)[:2]
    norm = float(np.linalg.norm(direction))
    return (direction / norm if norm > 0 else np.array([1.0, 0.0])), float(wind.strength)


def overcast_fog(fog: tuple[float, float, float], cloudiness: float, dim: float):
    """The fog colour greyed and darkened under ``cloudiness`` of cloud dimming ``dim``."""
    colour = np.asarray(fog, dtype=np.float64)
    grey = float(colour @ (0.2126, 0.7152, 0.0722)) * OVERCAST_GREY + 0.15 * (1.0 - dim)
    mixed = colour + (grey - colour) * cloudiness
    return tuple(float(c) for c in np.clip(mixed * (1.0 - 0.35 * dim), 0.0, 1.0))


class _Overlay:
    """Values the system changes: what it found (the base) and what it wrote over it."""

    def __init__(self) -> None:
        self._base: dict[Any, Any] = {}
        self._wrote: dict[Any, Any] = {}

    def base(self, key: Any, current: Any) -> Any:
        if key not in self._wrote or self._wrote[key] != current:
            self._base[key] = current
        return self._base[key]

    def wrote(self, key: Any, value: Any) -> Any:
        self._wrote[key] = value
        return value


class WeatherSystem(System):
    """Steps the world's Weather resource (nothing without one) and applies it.

    ``wind_type``: the resource class whose ``direction`` (xz) and ``strength`` move the
    clouds, and whose strength the weather scales (the App's default: engine's Wind); None
    drifts them at DEFAULT_WIND_SPEED.
    """

    stage = "daynight"

    def __init__(self, wind_type: type | None = None) -> None:
        self.wind_type = wind_type
        self._overlay = _Overlay()
        self._emitters: dict[str, int] = {}

    def update(self, world: World, dt: float) -> None:
        weather = world.try_resource(Weather)
        if weather is None:
            return
        weather.step(dt)
        self._wind(world, weather)
        self._light(world, weather)
        self._fog(world, weather)
        self._sky(world, weather)
        self._precipitation(world, weather)

    def _wind(self, world: World, weather: Weather) -> None:
        """The wind's strength: what the game set, times the weather's ``wind_strength``
        (a storm blows harder), so trees, grass, smoke and clouds feel the weather."""
        wind = world.try_resource(self.wind_type) if self.wind_type is not None else None
        if wind is None:
            return
        base = self._overlay.base("wind", float(wind.strength))
        wind.strength = self._overlay.wrote("wind", base * weather.wind_strength)

    def _light(self, world: World, weather: Weather) -> None:
        keep = 1.0 - weather.light_dim
        for entity, light in world.get_component(DirectionalLight):
            base = self._overlay.base(("light", entity), tuple(light.color))
            light.color = self._overlay.wrote(("light", entity), tuple(c * keep for c in base))

    def _fog(self, world: World, weather: Weather) -> None:
        env = world.try_resource(Environment)
        if env is None:
            return
        overlay = self._overlay
        density = overlay.base("fog_density", env.fog_density)
        env.fog_density = overlay.wrote("fog_density", density * (1.0 + weather.fog_boost))
        colour = overlay.base("fog_color", tuple(env.fog_color))
        env.fog_color = overlay.wrote(
            "fog_color", overcast_fog(colour, weather.cloudiness, weather.light_dim)
        )

    def _sky(self, world: World, weather: Weather) -> None:
        _, speed = wind_of(world, self.wind_type, weather)
        gust = speed / DEFAULT_WIND_SPEED
        for entity, sky in world.get_component(Sky):
            base = self._overlay.base(("sky", entity), sky.rotation_speed)
            sky.rotation_speed = self._overlay.wrote(("sky", entity), base * gust)
            sky.overcast = weather.cloudiness

    def _precipitation(self, world: World, weather: Weather) -> None:
        camera, _ = active_camera(world)
        if camera is None or not world.has_component(camera, Transform):
            return
        if weather.precipitation <= 0.0 and not self._emitters:
            return
        eye = world.component(camera, Transform).world_matrix[:3, 3]
        quality = world.try_resource(QualitySettings) or QualitySettings()
        direction, speed = wind_of(world, self.wind_type, weather)
        lean = direction * min(speed / 20.0, 0.6)
        for kind, amount, make in (
            ("rain", weather.rain, precipitation.rain),
            ("snow", weather.snowfall, precipitation.snow),
        ):
            entity = self._emitters.get(kind)
            if entity is None or not world.entity_exists(entity):
                if amount <= 0.0:
                    continue
                entity = world.create_entity(Transform(), make(quality.weather_particles))
                self._emitters[kind] = entity
            emitter = world.component(entity, Emitter)
            emitter.rate = precipitation.rate_for(emitter, amount)
            emitter.direction = (float(lean[0]), -1.0, float(lean[1]))
            world.component(entity, Transform).position = precipitation.centre(eye)


def weather_frame(world: World) -> WeatherFrame:
    """The frame's weather section: clear and dry in a world without a Weather."""
    weather = world.try_resource(Weather)
    if weather is None:
        return WeatherFrame()
    clock = world.try_resource(Clock)
    return WeatherFrame(
        wetness=weather.wetness,
        snow_cover=weather.snow_cover,
        rain=weather.rain,
        time=clock.time if clock is not None else 0.0,
    )
