"""Weather on fake worlds: transitions and their blended values, the ground's lag, the look
laid over the day's (light, fog, sky), the rain and snow columns following the camera, and
the demo's key and button."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from engine.components import Camera, DirectionalLight, Transform
from engine.components.particles import Emitter
from engine.components.sky import Sky
from engine.particles.precipitation import SPAWN_HALF_WIDTH
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Environment, Input, TimeOfDay
from engine.systems.daynight import DayNightSystem
from engine.systems.particles import ParticleSystem
from engine.systems.transform import TransformSystem
from engine.systems.view import ViewSystem
from engine.systems.weather import DEFAULT_WIND_SPEED, WeatherSystem, wind_of
from engine.testing import extract, make_world, tick
from engine.weather import LOOKS, STATES, Weather
from game.controls import TimeControls

STEP = 1.0 / 60.0


def _run(weather: Weather, seconds: float) -> None:
    for _ in range(round(seconds / STEP)):
        weather.step(STEP)


def test_a_transition_eases_from_what_shows_to_the_target():
    weather = Weather()
    weather.set("rain", seconds=10.0)
    assert weather.state == "rain" and weather.cloudiness == 0.0
    _run(weather, 5.0)
    assert weather.progress == pytest.approx(0.5, abs=1e-6)
    rain = LOOKS["rain"]
    assert weather.cloudiness == pytest.approx(rain.cloudiness / 2, abs=1e-6)  # eased: half
    assert 0.0 < weather.rain < 1.0 and 0.0 < weather.light_dim < rain.light_dim
    _run(weather, 5.0)
    for name in ("cloudiness", "rain", "snowfall", "fog_boost", "light_dim", "wind_strength"):
        assert getattr(weather, name) == pytest.approx(getattr(rain, name))
    assert weather.precipitation == pytest.approx(1.0)


def test_a_transition_cut_short_starts_from_where_it_had_got_to():
    weather = Weather()
    weather.set("rain", seconds=10.0)
    _run(weather, 5.0)
    halfway = weather.cloudiness
    weather.set("clear", seconds=4.0)
    weather.step(STEP)
    assert weather.cloudiness == pytest.approx(halfway, abs=0.01)  # no jump
    _run(weather, 4.0)
    assert weather.cloudiness == pytest.approx(0.0) and weather.rain == pytest.approx(0.0)


def test_the_ground_gets_wet_while_it_rains_and_dries_after():
    weather = Weather()
    weather.set("rain", seconds=0.0)
    assert weather.wetness == 0.0
    _run(weather, 30.0)
    soaked = weather.wetness
    assert 0.8 < soaked < 1.0
    weather.set("clear", seconds=0.0)
    _run(weather, 30.0)
    assert 0.0 < weather.wetness < soaked * 0.7  # drying, slower than it soaked
    assert weather.snow_cover == 0.0


def test_snow_settles_and_settle_jumps_to_the_end():
    weather = Weather()
    weather.set("snow", seconds=20.0)
    weather.settle()
    assert weather.snowfall == 1.0 and weather.snow_cover == 1.0 and weather.wetness == 0.0
    assert weather.progress == 1.0


def test_cycle_visits_every_state_and_bad_input_is_refused():
    weather = Weather()
    seen = [weather.cycle(1.0) for _ in STATES]
    assert seen == [*STATES[1:], STATES[0]]
    with pytest.raises(ValueError, match="weather must be one of"):
        weather.set("hail")
    with pytest.raises(ValueError, match=">= 0 seconds"):
        weather.set("rain", seconds=-1.0)
    with pytest.raises(ValueError, match="weather must be one of"):
        Weather(state="fog")


def _world(state: str, hours: float | None = 12.0):
    world = make_world()
    if hours is not None:
        world.set_resource(TimeOfDay(hours=hours, paused=True))
    camera = world.create_entity(Transform(position=(5.0, 2.0, -3.0)), Camera())
    world.resource(ActiveCamera).entity = camera
    world.create_entity(DirectionalLight())
    weather = Weather()
    weather.set(state, seconds=0.0)
    world.set_resource(weather)
    return world, camera


def _light(world) -> np.ndarray:
    return np.array(world.get_component(DirectionalLight)[0][1].color)


def test_rain_dims_the_sun_and_thickens_and_greys_the_fog():
    clear, _ = _world("clear")
    rain, _ = _world("rain")
    for world in (clear, rain):
        tick(world, [DayNightSystem(), WeatherSystem()], steps=3)
    assert _light(rain) == pytest.approx(_light(clear) * (1.0 - LOOKS["rain"].light_dim))
    dry, wet = clear.resource(Environment), rain.resource(Environment)
    assert wet.fog_density == pytest.approx(dry.fog_density * (1.0 + LOOKS["rain"].fog_boost))
    saturation = [max(env.fog_color) - min(env.fog_color) for env in (dry, wet)]
    assert saturation[1] < saturation[0] * 0.5 and sum(wet.fog_color) < sum(dry.fog_color)


def test_without_a_time_of_day_the_look_is_laid_on_once_not_compounded():
    world, _ = _world("rain", hours=None)
    env = world.resource(Environment)
    base_density, base_light = env.fog_density, _light(world)
    tick(world, WeatherSystem(), steps=20)
    assert env.fog_density == pytest.approx(base_density * (1.0 + LOOKS["rain"].fog_boost))
    assert _light(world) == pytest.approx(base_light * (1.0 - LOOKS["rain"].light_dim))
    env.fog_density = 0.02  # the game changes it: the new value is the base from now on
    tick(world, WeatherSystem(), steps=2)
    assert env.fog_density == pytest.approx(0.02 * (1.0 + LOOKS["rain"].fog_boost))


def test_clouds_thicken_and_drift_with_the_wind():
    world, _ = _world("cloudy")
    sky = Sky(maps=(), rotation_speed=0.5)
    world.create_entity(sky)
    system = WeatherSystem()
    tick(world, system)
    assert sky.overcast == pytest.approx(LOOKS["cloudy"].cloudiness)
    assert sky.rotation_speed == pytest.approx(0.5 * LOOKS["cloudy"].wind_strength)

    @dataclass
    class Wind:  # duck-typed: what the weather reads of a wind resource
        direction: tuple[float, float] = (0.0, 2.0)
        strength: float = 2.0 * DEFAULT_WIND_SPEED

    world.set_resource(Wind())
    system.wind_type = Wind
    tick(world, system)
    stormy = LOOKS["cloudy"].wind_strength  # the weather scales the wind it finds
    assert sky.rotation_speed == pytest.approx(0.5 * 2.0 * stormy)
    direction, speed = wind_of(world, Wind, world.resource(Weather))
    assert direction == pytest.approx([0.0, 1.0])
    assert speed == pytest.approx(2.0 * DEFAULT_WIND_SPEED * stormy)


def test_the_rain_column_follows_the_camera_and_its_rate_the_rain():
    world, camera = _world("clear")
    systems = [WeatherSystem(), TransformSystem(), ParticleSystem()]
    tick(world, systems)
    assert not world.get_component(Emitter)  # clear weather: no emitter at all
    world.resource(Weather).set("rain", seconds=2.0)
    world.set_resource(QualitySettings(weather_particles=500))
    tick(world, systems, steps=30)
    ((entity, emitter),) = world.get_component(Emitter)
    assert emitter.max_particles == 500
    halfway = emitter.rate
    tick(world, systems, steps=120)
    assert 0.0 < halfway < emitter.rate
    assert emitter.rate * emitter.lifetime[1] == pytest.approx(500.0)
    position = np.array(world.component(entity, Transform).position)
    assert position[[0, 2]] == pytest.approx([5.0, -3.0])
    assert position[1] > 2.0  # the column rises over the eye
    world.component(camera, Transform).position = (40.0, 10.0, 25.0)
    tick(world, systems, steps=2)  # the camera's world matrix moves, then the column
    position = np.array(world.component(entity, Transform).position)
    assert position[[0, 2]] == pytest.approx([40.0, 25.0]) and position[1] > 10.0
    drops = emitter.state.alive("position")
    assert len(drops) > 0
    # Only round the camera, never across the land: the newest drops are by the new eye.
    near = np.abs(drops[:, [0, 2]] - (40.0, 25.0)).max(axis=1) <= SPAWN_HALF_WIDTH + 0.5
    assert near.any()
    assert (np.abs(drops[:, [0, 2]]).max(axis=1) < 60.0).all()
    world.resource(Weather).set("clear", seconds=0.0)
    tick(world, systems)
    assert emitter.rate == 0.0


def test_snow_falls_slowly_in_its_own_emitter():
    world, _ = _world("snow")
    tick(world, WeatherSystem())
    ((_, emitter),) = world.get_component(Emitter)
    assert emitter.speed[1] < 2.0 and emitter.rate > 0.0


def test_the_frame_carries_the_weather_for_the_ground_and_water():
    world, _ = _world("rain")
    world.resource(Weather).settle()
    queue = extract(world, [ViewSystem()])
    assert queue.weather.wetness == 1.0 and queue.weather.rain == 1.0
    assert extract(make_world(), [ViewSystem()]).weather.wetness == 0.0


def test_the_r_key_cycles_the_weather():
    world = make_world()
    tick(world, TimeControls())
    assert world.try_resource(Weather) is None
    world.resource(Input).keys_pressed.add("r")
    tick(world, TimeControls())
    weather = world.resource(Weather)
    assert weather.state == "cloudy" and weather.duration > 0 and not math.isnan(weather.duration)


def test_the_weather_scales_the_worlds_wind_and_a_game_set_strength_becomes_the_base():
    from engine.simulation import default_simulation
    from engine.wind import Wind

    world = make_world()
    wind = Wind(direction=(1.0, 0.0), strength=2.0)
    world.set_resource(wind)
    weather = Weather()
    world.set_resource(weather)
    system = next(s for s in default_simulation().systems if isinstance(s, WeatherSystem))
    weather.set("rain", seconds=0.0)
    tick(world, system, steps=3)
    stormy = LOOKS["rain"].wind_strength
    assert stormy != 1.0
    assert wind.strength == pytest.approx(2.0 * stormy)  # not compounded step after step
    wind.strength = 5.0  # the game changes its wind: the weather scales that one
    tick(world, system, steps=2)
    assert wind.strength == pytest.approx(5.0 * stormy)
