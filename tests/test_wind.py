"""The Wind field: gusts that travel downwind, what the frame's wind section says, and the
particles that lean with it."""

import numpy as np
import pytest

from engine.components import Transform
from engine.components.particles import Emitter
from engine.quality import QualitySettings
from engine.resources import Clock
from engine.systems.particles import ParticleSystem
from engine.testing import extract, make_world, tick
from engine.wind import Wind


def test_the_wind_blows_along_its_direction_at_its_mean_strength():
    wind = Wind(direction=(3.0, 4.0), strength=5.0, gustiness=0.5)
    points = np.random.default_rng(1).uniform(-500, 500, (4000, 2))
    velocity = wind.at(points, 7.0)
    np.testing.assert_allclose(
        velocity / np.linalg.norm(velocity, axis=1)[:, None], [[0.6, 0.8]] * 4000
    )
    speed = np.linalg.norm(velocity, axis=1)
    assert speed.min() >= 2.5 - 1e-9 and speed.max() <= 7.5 + 1e-9
    assert abs(speed.mean() - 5.0) < 0.25


def test_gusts_travel_downwind_at_the_wind_speed():
    wind = Wind(direction=(1.0, 0.0), strength=4.0, gustiness=1.0)
    points = np.random.default_rng(2).uniform(-50, 50, (100, 2))
    later = points + np.array([4.0 * 2.5, 0.0])  # where the wind carries them in 2.5 s
    np.testing.assert_allclose(wind.gust(later, 2.5), wind.gust(points, 0.0), atol=1e-9)
    assert not np.allclose(wind.gust(points, 2.5), wind.gust(points, 0.0))


def test_a_steady_wind_has_no_gusts():
    wind = Wind(strength=2.0, gustiness=0.0)
    np.testing.assert_allclose(wind.gust(np.zeros((3, 2)), 9.0), 1.0)


@pytest.mark.parametrize(
    "bad", [dict(strength=-1.0), dict(gustiness=1.5), dict(gust_scale=0.0), dict(direction=(0, 0))]
)
def test_bad_wind_is_refused(bad):
    with pytest.raises(ValueError):
        Wind(**bad)


def test_the_frame_carries_the_wind_only_when_it_blows():
    world = make_world()
    assert extract(world).wind is None
    world.set_resource(Wind(strength=0.0))
    assert extract(world).wind is None
    world.set_resource(Wind(strength=3.0))
    world.resource(Clock).time = 4.0
    frame = extract(world).wind
    assert dict(frame.uniforms)["u_wind_time"] == (4.0,)
    assert dict(frame.uniforms)["u_wind"][0] == 3.0
    world.set_resource(QualitySettings(sway=False))
    assert extract(world).wind is None


def _drift(wind: Wind | None, take: float) -> float:
    """Mean x of a still emitter's particles after 2 s."""
    world = make_world()
    if wind is not None:
        world.set_resource(wind)
    emitter = Emitter(rate=50.0, speed=(0.0, 0.0), lifetime=(5.0, 5.0), wind=take, seed=3)
    world.create_entity(Transform(), emitter)
    tick(world, ParticleSystem(), steps=120)
    return float(emitter.state.alive("position")[:, 0].mean())


def test_particles_that_take_the_wind_drift_downwind():
    wind = Wind(direction=(1.0, 0.0), strength=3.0)
    assert _drift(None, 1.0) == 0.0
    assert _drift(wind, 0.0) == 0.0
    assert _drift(wind, 1.0) > 0.5


def test_emitter_wind_must_not_be_negative():
    with pytest.raises(ValueError, match="wind"):
        Emitter(wind=-1.0)
