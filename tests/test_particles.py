"""Particles on a fake world, no GL: spawning, ageing, motion, the atlas and the draws."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.assets.mesh import ImageData
from engine.components import Camera, Transform
from engine.components.particles import Emitter
from engine.particles.curves import Curve
from engine.particles.state import GRAVITY
from engine.resources import ActiveCamera
from engine.simulation import SimulationSchedule
from engine.systems.base import System
from engine.systems.particle_draws import ParticleRenderSystem, atlas_frames, particle_rows
from engine.systems.particles import ParticleSystem
from engine.systems.transform import TransformSystem
from engine.testing import extract, make_world, tick

DT = 0.1


def _run(emitter: Emitter, steps: int, dt: float = DT, transform: Transform | None = None):
    world = make_world()
    entity = world.create_entity(emitter, *([transform] if transform else []))
    tick(world, ParticleSystem(), dt=dt, steps=steps)
    return world, entity


@pytest.mark.parametrize(
    ("rate", "steps", "expected"), [(10.0, 10, 10), (2.5, 10, 2), (0.3, 10, 0)]
)
def test_spawn_counts_follow_the_rate_carrying_fractions(rate, steps, expected):
    emitter = Emitter(rate=rate, lifetime=(100.0, 100.0))
    _run(emitter, steps)
    assert emitter.count == expected
    assert emitter.state.carry == pytest.approx(rate * steps * DT - expected)


def test_fractional_rates_add_up_over_many_steps():
    emitter = Emitter(rate=7.3, lifetime=(1e3, 1e3), max_particles=10_000)
    _run(emitter, 600, dt=1 / 60)
    assert emitter.count == math.floor(7.3 * 10 + 1e-9)


def test_a_burst_spawns_at_once_and_max_particles_caps():
    emitter = Emitter(rate=0.0, burst=25, lifetime=(10.0, 10.0), max_particles=20)
    world, _ = _run(emitter, 1)
    assert emitter.count == 20 and emitter.burst == 0
    tick(world, ParticleSystem(), dt=DT, steps=3)
    assert emitter.count == 20  # no more bursts, none dead


def test_particles_die_at_their_lifetime():
    emitter = Emitter(rate=0.0, burst=5, lifetime=(0.25, 0.25))
    world, _ = _run(emitter, 1)
    tick(world, ParticleSystem(), dt=DT, steps=2)  # aged 0.2
    assert emitter.count == 5
    tick(world, ParticleSystem(), dt=DT, steps=1)  # aged 0.3 > 0.25
    assert emitter.count == 0


def test_motion_follows_velocity_gravity_and_drag_exactly():
    emitter = Emitter(
        rate=0.0,
        burst=3,
        lifetime=(10.0, 10.0),
        speed=(2.0, 2.0),
        cone=0.0,
        direction=(1.0, 0.0, 0.0),
        gravity=0.5,
        drag=0.8,
    )
    world, _ = _run(emitter, 1)
    velocity = np.array([2.0, 0.0, 0.0])
    position = np.zeros(3)
    for _ in range(5):
        tick(world, ParticleSystem(), dt=DT)
        velocity = velocity + np.array([0.0, -GRAVITY * 0.5 * DT, 0.0])
        velocity = velocity * math.exp(-0.8 * DT)
        position = position + velocity * DT
    np.testing.assert_allclose(emitter.state.alive("position"), [position] * 3, atol=1e-5)
    np.testing.assert_allclose(emitter.state.alive("velocity"), [velocity] * 3, atol=1e-5)


def test_directions_stay_in_the_cone_and_volumes_hold_their_spawns():
    cone = Emitter(rate=0.0, burst=500, cone=30.0, direction=(0.0, 0.0, 2.0), max_particles=500)
    _run(cone, 1)
    v = cone.state.alive("velocity")
    angles = np.degrees(np.arccos(v[:, 2] / np.linalg.norm(v, axis=1)))
    assert angles.max() <= 30.0 + 1e-3 and angles.max() > 20.0
    box = Emitter(rate=0.0, burst=500, volume="box", extent=(1.0, 0.0, 2.0), max_particles=500)
    _run(box, 1, transform=Transform(position=(10.0, 0.0, 0.0)))
    p = box.state.alive("position")
    assert np.all(np.abs(p[:, 0] - 10.0) <= 1.0) and np.all(np.abs(p[:, 2]) <= 2.0)
    assert p[:, 2].max() > 1.5
    ball = Emitter(rate=0.0, burst=500, volume="sphere", extent=(0.5, 0, 0), max_particles=500)
    _run(ball, 1)
    assert np.linalg.norm(ball.state.alive("position"), axis=1).max() <= 0.5 + 1e-6


def test_particles_stay_behind_a_moving_emitter():
    world = make_world()
    emitter = Emitter(rate=10.0, lifetime=(100.0, 100.0), speed=(0.0, 0.0))
    transform = Transform()
    world.create_entity(emitter, transform)
    for x in range(5):
        transform.position = (float(x), 0.0, 0.0)
        tick(world, ParticleSystem(), dt=DT)
    np.testing.assert_allclose(emitter.state.alive("position")[:, 0], [0, 1, 2, 3, 4], atol=1e-6)


class _Carry(System):
    """A game script moving the emitter's parent one metre along x every step."""

    def __init__(self, parent: Transform) -> None:
        self.parent = parent

    def update(self, world, dt):
        x = float(self.parent.position[0]) + 1.0
        self.parent.position = (x, 0.0, 0.0)


def test_a_parented_emitter_spawns_where_its_parent_is_this_step():
    # The transform stage must run before the particle stage, or a child emitter spawns
    # where its parent was a step ago (the unparented one never lagged: it is composed).
    world = make_world()
    parent = Transform()
    carrier = world.create_entity(parent)
    emitter = Emitter(rate=10.0, lifetime=(100.0, 100.0), speed=(0.0, 0.0))
    world.create_entity(emitter, Transform(parent=carrier))
    scheduler = SimulationSchedule()
    for system in (_Carry(parent), ParticleSystem(), TransformSystem()):
        scheduler.add(system)
    for _ in range(4):
        scheduler.step(world, DT)
    np.testing.assert_allclose(emitter.state.alive("position")[:, 0], [1, 2, 3, 4], atol=1e-6)


def test_a_turned_emitter_turns_its_direction():
    from engine.math.matrices import quat_from_axis_angle

    emitter = Emitter(rate=0.0, burst=1, cone=0.0, speed=(1.0, 1.0))
    _run(emitter, 1, transform=Transform(rotation=quat_from_axis_angle((0, 0, 1), 90.0)))
    np.testing.assert_allclose(emitter.state.alive("velocity")[0], [-1.0, 0.0, 0.0], atol=1e-6)


def test_the_same_seed_gives_the_same_particles():
    runs = []
    for seed in (3, 3, 4):
        emitter = Emitter(
            rate=50.0, seed=seed, lifetime=(5.0, 5.0), volume="sphere", extent=(1, 0, 0)
        )
        _run(emitter, 20)
        runs.append(emitter.state.alive("position").copy())
    np.testing.assert_array_equal(runs[0], runs[1])
    assert runs[0].shape == runs[2].shape and not np.allclose(runs[0], runs[2])


def test_atlas_frames_and_blends_at_given_ages():
    index, blend = atlas_frames(np.array([0.0, 0.1, 0.5, 0.99, 1.0]), 4)
    np.testing.assert_allclose(index, [0, 0, 2, 3, 3])
    np.testing.assert_allclose(blend, [0.0, 0.4, 0.0, 0.0, 0.0])
    index, blend = atlas_frames(np.array([0.3]), 16)
    assert index[0] == 4 and blend[0] == pytest.approx(0.8)


def test_rows_carry_size_and_colour_over_life():
    emitter = Emitter(
        rate=0.0,
        burst=1,
        lifetime=(1.0, 1.0),
        size=(2.0, 2.0),
        size_over_life=Curve.keys((0.0, 1.0), (1.0, 0.0)),
        color_over_life=Curve.keys((0.0, (1, 1, 1, 1)), (1.0, (1, 0, 0, 0))),
        rotation=(90.0, 90.0),
    )
    world, _ = _run(emitter, 1)
    tick(world, ParticleSystem(), dt=0.25, steps=1)
    (row,) = particle_rows(emitter)
    assert row[3] == pytest.approx(1.5)  # size 2 at 3/4 of 1
    np.testing.assert_allclose(row[5:9], [1.0, 0.75, 0.75, 0.75])
    assert row[4] == pytest.approx(math.pi / 2)


def _viewed(*emitters: tuple[Emitter, tuple[float, float, float]]):
    world = make_world()
    camera = world.create_entity(Transform(position=(0.0, 1.0, 10.0)), Camera())
    world.resource(ActiveCamera).entity = camera
    for emitter, position in emitters:
        world.create_entity(emitter, Transform(position=position))
    tick(world, TransformSystem())
    tick(world, ParticleSystem(), dt=DT, steps=5)
    return world


def test_alpha_particles_and_draws_come_back_to_front():
    near = Emitter(rate=0.0, burst=50, speed=(0.0, 5.0), cone=180.0, max_particles=50)
    far = Emitter(rate=0.0, burst=5, blend="additive", lit=False)
    behind = Emitter(rate=0.0, burst=5)
    world = _viewed((near, (0, 1, 0)), (far, (0, 1, -20)), (behind, (0, 1, 30)))
    queue = extract(world)
    assert [d.additive for d in queue.particles] == [True, False]  # far first; behind culled
    rows = queue.particles[1].instances
    distance = np.linalg.norm(rows[:, 0:3] - np.array([0.0, 1.0, 10.0]), axis=1)
    assert np.all(np.diff(distance) <= 1e-5) and len(rows) == 50


def test_water_reflections_ask_for_particles_from_their_own_camera():
    from engine.components import WaterSurface
    from engine.extraction import ExtractionSchedule
    from engine.systems.view import ViewSystem
    from engine.systems.water import WaterSystem

    emitter = Emitter(rate=0.0, burst=10)
    world = _viewed((emitter, (0.0, 1.0, -5.0)))
    world.create_entity(WaterSurface(size=20.0, height=0.0, centre=(0.0, -5.0)))
    schedule = ExtractionSchedule([ViewSystem(), ParticleRenderSystem(), WaterSystem()])
    queue = extract(world, schedule)
    (level,) = queue.water.levels
    (mirrored,) = level.reflection.particles
    assert mirrored.count == 10


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rate": -1.0}, "rate"),
        ({"size": (-1.0, 1.0)}, "size"),
        ({"lifetime": (0.0, 0.0)}, "lifetime"),
        ({"lifetime": (2.0, 1.0)}, "lifetime"),
        ({"max_particles": -5}, "max_particles"),
        ({"burst": -1}, "burst"),
        ({"blend": "screen"}, "blend"),
        ({"cone": 200.0}, "cone"),
        ({"volume": "torus"}, "volume"),
        ({"atlas": (2, 2)}, "needs a texture"),
        ({"atlas": (3, 2), "texture": ImageData(np.zeros((64, 64, 4), np.uint8))}, "divide"),
        ({"texture": "fire.png"}, "ImageData"),
    ],
)
def test_bad_emitters_are_refused_naming_the_value(kwargs, message):
    with pytest.raises((ValueError, TypeError), match=message):
        Emitter(**kwargs)


def test_bad_curves_are_refused():
    with pytest.raises(ValueError, match="increase"):
        Curve.keys((0.5, 1.0), (0.2, 0.0))
    with pytest.raises(ValueError, match="channel"):
        Emitter(size_over_life=Curve.constant(1.0, 1.0))


def test_lit_particles_take_the_hour_and_glowing_ones_do_not():
    from engine.frame.particles import ParticleDraw
    from engine.frame.queue import Lights, RenderQueue
    from engine.render.passes.particles import light_of

    rows = np.zeros((1, 11), np.float32)
    smoke = ParticleDraw(None, (1, 1), False, True, rows, 1.0)
    fire = ParticleDraw(None, (1, 1), True, False, rows, 1.0)
    noon = RenderQueue(lights=Lights(sun_color=np.ones(3, np.float32), ambient=0.4))
    night = RenderQueue(lights=Lights(sun_color=np.zeros(3, np.float32), ambient=0.05))
    assert max(light_of(night, smoke)) < 0.2 * min(light_of(noon, smoke))
    assert light_of(night, fire) == light_of(noon, fire) == (1.0, 1.0, 1.0)
