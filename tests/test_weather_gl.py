"""Weather on a headless context: wet ground is darker than dry under the same light, rain's
fog hides the distance more, and rain rings the water with ripples."""

from __future__ import annotations

import numpy as np
import pytest

from engine.components.terrain import TerrainLayer
from engine.resources import Environment
from engine.systems.weather import WeatherSystem
from engine.terrain import terrain_from_function
from engine.testing import tick
from engine.weather import Weather
from tests.gl_scene import pool, render, terrain_world

pytestmark = pytest.mark.gl


def _flat():
    return terrain_from_function(
        lambda x, z: np.zeros((len(z), len(x))),
        33,
        400.0,
        origin=(-200.0, -200.0),
        layers=(TerrainLayer(),),
    )


def _weathered(state: str, settle: bool, fog: float = 0.0):
    world = terrain_world(_flat(), (0.0, 3.0, 0.0), pitch=-12.0, fog=fog)
    weather = Weather()
    weather.set(state, seconds=0.0)
    if settle:
        weather.settle()
    world.set_resource(weather)
    tick(world, WeatherSystem())
    return world


def test_wet_ground_is_darker_than_dry_under_the_same_sky(ctx, tmp_path):
    dry, _ = render(ctx, _weathered("rain", settle=False))  # raining, not yet wet
    wet, _ = render(ctx, _weathered("rain", settle=True))
    near_dry, near_wet = (p[-40:].astype(float).mean() for p in (dry, wet))
    assert near_wet < near_dry * 0.8
    assert near_wet > 20  # darker, not black


def _fogginess(ctx, state: str) -> float:
    """How far the ground halfway to the horizon is from the fog's own colour (0: all fog)."""
    world = _weathered(state, settle=True, fog=0.01)
    pixels, _ = render(ctx, world)
    fog = np.array(world.resource(Environment).fog_color) * 255.0
    band = pixels[60:80].reshape(-1, 3).astype(float)
    return float(np.abs(band - fog).mean())


def test_rain_thickens_the_fog(ctx):
    assert _fogginess(ctx, "rain") < _fogginess(ctx, "clear") * 0.7


def test_rain_rings_the_water_with_ripples(frames):
    def surface(rain: bool) -> np.ndarray:
        world, _ = pool((0, 6, 0), 0, -90)
        if rain:
            weather = Weather()
            weather.set("rain", seconds=0.0)
            world.set_resource(weather)
        return frames(world).render(np.int16)[24:104, 24:104]

    calm, rained = surface(False), surface(True)
    changed = np.abs(rained - calm).max(axis=2) > 6
    assert 0.01 < changed.mean() < 0.6  # rings here and there, not the whole surface
