"""The day/night cycle without GL: blend weights, sun, light, fog, the system and the keys."""

import numpy as np
import pytest

from engine.cli import run_cli
from engine.components import DirectionalLight, Sky
from engine.resources import Environment, Input, TimeOfDay
from engine.sky.cycle import (
    DAWN,
    DAY,
    DUSK,
    NIGHT,
    blend_weights,
    moon_direction,
    sky_state,
    sun_direction,
)
from engine.sky.generate import generate_sky_maps
from engine.systems.daynight import DayNightSystem, advance_hours, set_time
from engine.systems.sky import extract_sky, pick_maps
from engine.testing import extract, make_world, tick
from game.controls import SPEEDS, TimeControls, next_speed

# Every 36 seconds of the day, and the same again shifted across midnight.
HOURS = np.linspace(0.0, 24.0, 2401)


def _steps(values: np.ndarray) -> float:
    """Largest change between neighbouring samples, including 24:00 -> 00:00."""
    wrapped = np.concatenate([values, values[:1]])
    return float(np.abs(np.diff(wrapped, axis=0)).max())


@pytest.fixture(scope="module")
def maps():
    return generate_sky_maps(8, seed=3)


# the curves


def test_blend_weights_sum_to_one_with_at_most_two_maps():
    weights = blend_weights(HOURS)
    assert weights.shape == (len(HOURS), 4)
    assert np.allclose(weights.sum(axis=1), 1.0)
    assert (weights >= 0).all()
    assert ((weights > 1e-9).sum(axis=1) <= 2).all()


def test_blend_weights_are_continuous_over_the_day_and_midnight():
    weights = blend_weights(HOURS[:-1])
    assert _steps(weights) < 0.01  # 36 s steps: the steepest smoothstep moves ~0.005
    assert np.allclose(blend_weights(24.0), blend_weights(0.0))
    assert np.allclose(blend_weights(-1.0), blend_weights(23.0))
    assert np.allclose(blend_weights(23.9999), blend_weights(0.0), atol=1e-3)


@pytest.mark.parametrize(("hours", "name"), [(0, NIGHT), (6, DAWN), (12, DAY), (18, DUSK)])
def test_each_map_shows_alone_at_its_time(hours, name):
    expected = np.zeros(4)
    expected[name] = 1.0
    assert np.allclose(blend_weights(hours), expected)


def test_sun_rises_east_is_high_south_at_noon_and_below_at_midnight():
    noon, midnight, dawn = sun_direction(12.0), sun_direction(0.0), sun_direction(6.0)
    assert np.allclose(np.linalg.norm(sun_direction(HOURS), axis=1), 1.0)
    assert noon[1] > 0.8 and noon[2] > 0 and abs(noon[0]) < 1e-6
    assert midnight[1] < -0.5
    assert dawn[0] > 0.9 and 0.0 < dawn[1] < 0.2  # just over the eastern horizon
    assert sun_direction(18.0)[0] < -0.9  # sets in the west
    assert np.allclose(moon_direction(0.0), -midnight)
    assert _steps(sun_direction(HOURS[:-1])) < 0.01


def test_light_comes_from_the_sun_by_day_and_the_moon_by_night():
    noon, midnight, dawn = sky_state(12.0), sky_state(0.0), sky_state(6.0)
    assert np.allclose(noon.light_direction, -noon.sun)
    assert np.allclose(midnight.light_direction, -midnight.moon)
    assert midnight.light_direction[1] < 0  # the moonlight still falls downwards
    assert noon.light_color.min() > 0.8  # bright, near white
    assert midnight.light_color.max() < 0.5  # dim...
    assert midnight.light_color[2] > midnight.light_color[0]  # ...and blue
    assert dawn.light_color[0] > dawn.light_color[2] * 1.5  # warm
    assert noon.ambient > dawn.ambient > midnight.ambient >= 0.05  # night stays readable
    assert midnight.light_color.max() < 0.25  # moonlight: dark, not a blue dusk


def test_light_and_ambient_change_smoothly_through_sunrise_and_sunset():
    states = [sky_state(h) for h in HOURS[:-1]]
    assert _steps(np.array([s.light_color for s in states])) < 0.05
    assert _steps(np.array([s.ambient for s in states])) < 0.002


def test_fog_colour_is_continuous_and_matches_the_sky_horizon():
    fog = np.array([sky_state(h).fog_color for h in HOURS[:-1]])
    assert _steps(fog) < 0.02
    day, night, dusk = sky_state(12.0), sky_state(0.0), sky_state(18.0)
    assert day.fog_color[2] > day.fog_color[0]  # a blue-grey haze by day
    assert max(night.fog_color) < 0.3  # dark blue at night
    assert dusk.fog_color[0] > dusk.fog_color[2] + 0.3  # warm at dusk


# the system


def test_time_advances_by_day_length_and_speed_and_wraps():
    time = TimeOfDay(hours=23.5, day_length=240.0, speed=2.0)
    assert advance_hours(time, 5.0) == pytest.approx(0.5)  # 10 s of a 240 s day = 1 h
    time.paused = True
    assert advance_hours(time, 5.0) == pytest.approx(23.5)
    assert advance_hours(TimeOfDay(hours=float("nan")), 0.0) == 12.0


def test_daynight_system_drives_light_fog_ambient_and_sky(maps):
    world = make_world()
    light = DirectionalLight()
    world.create_entity(light)
    sky = Sky(maps, rotation_speed=10.0)
    world.create_entity(sky)
    world.set_resource(TimeOfDay(hours=5.99, day_length=86.4))  # one hour = 3.6 s
    tick(world, DayNightSystem(), dt=0.036, steps=1)  # + 36 s of day time
    state = sky_state(6.0)
    env = world.resource(Environment)
    assert world.resource(TimeOfDay).hours == pytest.approx(6.0)
    assert np.allclose(light.direction, state.light_direction, atol=1e-6)
    assert np.allclose(light.color, state.light_color, atol=1e-6)
    assert np.allclose(env.fog_color, state.fog_color, atol=1e-6)
    assert env.ambient == pytest.approx(state.ambient)
    assert np.allclose(sky.weights, state.weights, atol=1e-6)
    assert sky.rotation == pytest.approx(0.36)


def test_daynight_system_is_a_no_op_without_a_time_of_day():
    world = make_world()
    light = DirectionalLight(direction=(0.0, -1.0, 0.0))
    world.create_entity(light)
    tick(world, DayNightSystem(), steps=3)
    assert light.direction == (0.0, -1.0, 0.0)


def test_set_time_applies_at_once_and_refuses_nonsense():
    world = make_world()
    set_time(world, 30.0)
    assert world.resource(TimeOfDay).hours == pytest.approx(6.0)
    assert world.resource(Environment).fog_color == sky_state(6.0).fog_color
    with pytest.raises(ValueError, match="finite"):
        set_time(world, float("inf"))


# extraction


def test_pick_maps_takes_the_two_heaviest():
    assert pick_maps((0.0, 0.3, 0.7, 0.0), 4) == (2, 1, pytest.approx(0.3))
    assert pick_maps((0.0, 0.0, 1.0, 0.0), 4) == (2, 0, 0.0)  # one map: one tap
    assert pick_maps((0.0, 0.0), 1) == (0, 0, 0.0)  # no weight: the first map
    assert pick_maps((1.0,), 3) == (0, 1, 0.0)  # missing weights are zero


def test_queue_carries_the_sky_and_its_clear_colour_agrees(maps):
    world = make_world()
    assert extract_sky(world) is None
    assert extract(world).sky is None
    world.create_entity(Sky(maps, rotation=90.0))
    set_time(world, 6.75)
    queue = extract(world)
    sky = queue.sky
    assert sky.cubemaps == tuple(maps)
    assert {sky.first, sky.second} == {DAWN, DAY} and sky.blend == pytest.approx(0.5)
    assert sky.rotation == pytest.approx(np.pi / 2)
    assert np.allclose(sky.to_sun, sky_state(6.75).sun, atol=1e-6)
    assert queue.fog_color == sky_state(6.75).fog_color


# the demo's keys and flag


def test_keys_speed_up_pause_and_scrub_time():
    world = make_world()
    world.set_resource(TimeOfDay(hours=23.5))
    inp = world.resource(Input)
    inp.keys_pressed.update({"t", "p", "bracketright"})
    tick(world, TimeControls())
    time = world.resource(TimeOfDay)
    assert (time.speed, time.paused, time.hours) == (4.0, True, pytest.approx(0.5))
    inp.keys_pressed.update({"p", "bracketleft"})
    tick(world, TimeControls())
    assert (time.paused, time.hours) == (False, pytest.approx(23.5))
    assert [next_speed(s) for s in SPEEDS] == [*SPEEDS[1:], SPEEDS[0]]


@pytest.mark.parametrize("value", ["25", "-1", "noon", "nan"])
def test_demo_refuses_a_bad_time_of_day_in_one_line(value, capsys):
    from game.__main__ import main

    assert run_cli(main, "game", ["--headless", "--time-of-day", value]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("game: error:") and "--time-of-day" in err and "\n" not in err
