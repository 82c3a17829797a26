"""Grass drawn on a terrain: blades cover the ground, sway in the wind and stand still in
still air, and the frame's stats count them."""

import numpy as np
import pytest

import engine as ng
from engine.components import Camera, CharacterController, DirectionalLight, Transform
from engine.components.grass import Grass
from engine.components.terrain import Terrain
from engine.math.matrices import quat_from_yaw_pitch
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Clock
from engine.testing import make_world
from engine.wind import Wind
from tests.gl_scene import SIZE, Frames

pytestmark = pytest.mark.gl


def _meadow(grass: bool, wind: Wind | None = None):
    world = make_world(SIZE)
    terrain = Terrain(np.zeros((17, 17)), size=32.0, origin=(-16.0, -16.0))
    world.create_entity(terrain, *([Grass(height=(0.4, 0.6), width=0.08)] if grass else []))
    cam = world.create_entity(
        Transform(position=(0, 1.2, 4), rotation=quat_from_yaw_pitch(0, -20)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    world.create_entity(DirectionalLight(direction=(-0.5, -1.0, -0.4)))
    world.set_resource(QualitySettings(grass_density=40.0, grass_distance=15.0))
    if wind is not None:
        world.set_resource(wind)
    return world


def _shots(ctx, world, times=(2.0, 3.0), warm=12):
    frames = Frames(ctx, world)
    try:
        for _ in range(warm):  # a few frames to make every tile
            frames.render()
        shots = []
        for time in times:
            world.resource(Clock).time = time
            shots.append(frames.render(np.int16))
        return shots
    finally:
        frames.close()


def test_grass_covers_the_ground(ctx):
    bare = _shots(ctx, _meadow(False), times=(2.0,))[0]
    grassy = _shots(ctx, _meadow(True), times=(2.0,))[0]
    changed = np.abs(bare - grassy).max(axis=2) > 10
    assert changed[64:].mean() > 0.2  # much of the ground near the camera


def test_grass_sways_in_the_wind_and_not_in_still_air(ctx):
    still = _shots(ctx, _meadow(True))
    np.testing.assert_array_equal(still[0], still[1])
    windy = _shots(ctx, _meadow(True, Wind(strength=6.0, gustiness=1.0)))
    assert (np.abs(windy[0] - windy[1]).max(axis=2) > 10).sum() > 50


def test_the_stats_count_the_grass_in_view():
    app = ng.App(size=(96, 64), headless=True, strict=True)
    try:
        world = app.world
        world.create_entity(Terrain(np.zeros((17, 17)), size=32.0, origin=(-16, -16)), Grass())
        cam = world.create_entity(
            Transform(position=(0, 1.5, 4), rotation=quat_from_yaw_pitch(0, -20)), Camera()
        )
        app.set_camera(cam)
        app.run(3)
        assert app.stats.grass_blades > 0
        assert app.stats.summary((96, 64))["grass_blades"] == app.stats.grass_blades
    finally:
        app.close()


def test_a_character_pushes_the_grass_aside(ctx):
    """Blades round a character's feet bend away: the frame differs from the same meadow
    with the character's controller gone (its entity still there, not drawn either way)."""
    shots = []
    for walking in (False, True):
        world = _meadow(True)
        parts = [Transform(position=(0.0, 0.0, 0.5))]
        if walking:
            parts.append(CharacterController(radius=0.5))
        world.create_entity(*parts)
        shots.append(_shots(ctx, world, times=(2.0,))[0])
    moved = np.abs(shots[0] - shots[1]).max(axis=2) > 10
    assert moved.sum() > 30
    columns = np.nonzero(moved)[1]
    assert abs(columns.mean() - 64) < 20  # round the character, ahead of the camera
