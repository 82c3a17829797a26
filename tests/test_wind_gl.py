"""Vegetation sways in the wind: with the camera still, its pixels change between frames a
second apart when the wind blows, and stay the same in still air; its shadow moves too."""

import numpy as np
import pytest

from engine.assets.shapes import box
from engine.components import MeshRenderer, Transform
from engine.render.shaders import create_program
from engine.resources import Clock
from engine.wind import Wind
from tests.gl_scene import Frames, lit_world, model

pytestmark = pytest.mark.gl


def _frames_a_second_apart(ctx, wind: Wind | None, sway: float = 0.15, casts: bool = True):
    """Two frames of a tall swaying post, at t = 2 s and 3 s, the camera still."""
    world = lit_world()
    if wind is not None:
        world.set_resource(wind)
    post = model(box(0.4, 4.0, 0.4), (0.3, 0.5, 0.2), sway=sway, flutter=0.01)
    world.create_entity(Transform(position=(0.0, 2.0, 0.0)), MeshRenderer(post))
    frames = Frames(ctx, world)
    try:
        shots = []
        for time in (2.0, 3.0):
            world.resource(Clock).time = time
            shots.append(frames.render(np.int16))
        return shots
    finally:
        frames.close()


def test_vegetation_pixels_change_in_the_wind(ctx):
    first, second = _frames_a_second_apart(ctx, Wind(strength=6.0, gustiness=1.0))
    changed = np.abs(first - second).max(axis=2) > 8
    assert changed.sum() > 20


@pytest.mark.parametrize("wind", [None, Wind(strength=0.0)], ids=["no wind", "calm"])
def test_vegetation_is_still_in_still_air(ctx, wind):
    first, second = _frames_a_second_apart(ctx, wind)
    np.testing.assert_array_equal(first, second)


def test_a_material_that_does_not_sway_is_still_in_the_wind(ctx):
    first, second = _frames_a_second_apart(ctx, Wind(strength=6.0), sway=0.0)
    np.testing.assert_array_equal(first, second)


def test_the_swaying_post_leans_downwind(ctx):
    """Against still air, the post's pixels move towards +X on screen (the wind's way)."""
    still, _ = _frames_a_second_apart(ctx, None)
    windy, _ = _frames_a_second_apart(ctx, Wind(direction=(1.0, 0.0), strength=8.0, gustiness=0))
    top = slice(0, 36)  # the post's upper part, against the sky

    def post_columns(frame):
        dark = frame[top, :, 2] < 120  # the sky is light blue
        return np.flatnonzero(dark.any(axis=0))

    assert post_columns(windy).mean() > post_columns(still).mean() + 1.0


@pytest.mark.parametrize("name", ["entity", "shadow_depth", "impostor"])
def test_sway_variants_compile(ctx, name):
    create_program(ctx, name, defines={"SWAY": 1}).release()
