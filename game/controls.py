"""Keys for the day/night cycle and the weather: t speeds time up (x4, cycling), p pauses,
[ and ] scrub, r changes the weather (clear, cloudy, rain, snow, over WEATHER_SECONDS)."""

from __future__ import annotations

from engine.resources import Input, TimeOfDay
from engine.systems.base import System
from engine.weather import Weather
from engine.world import World

SPEEDS: tuple[float, ...] = (1.0, 4.0, 16.0, 64.0, 256.0)
SCRUB_HOURS = 1.0
WEATHER_SECONDS = 8.0  # a weather change eases in over this long


def next_speed(speed: float) -> float:
    """The speed after ``speed`` in SPEEDS, back to the first after the last."""
    faster = [s for s in SPEEDS if s > speed + 1e-9]
    return faster[0] if faster else SPEEDS[0]


class TimeControls(System):
    """Reads this step's key presses and changes the TimeOfDay and Weather resources."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        inp, time = world.try_resource(Input), world.try_resource(TimeOfDay)
        if inp is None:
            return
        pressed = inp.keys_pressed
        if "r" in pressed:
            next_weather(world)
        if time is None:
            return
        if "t" in pressed:
            time.speed = next_speed(time.speed)
        if "p" in pressed:
            time.paused = not time.paused
        scrub = ("bracketright" in pressed) - ("bracketleft" in pressed)
        if scrub:
            time.hours = (time.hours + scrub * SCRUB_HOURS) % 24.0


def next_weather(world: World) -> str:
    """Head for the next weather (a Weather resource is made if the world has none); its name."""
    weather = world.try_resource(Weather)
    if weather is None:
        weather = Weather()
        world.set_resource(weather)
    return weather.cycle(WEATHER_SECONDS)
