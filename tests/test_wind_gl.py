"""Vegetation sways in the wind: with the camera still, its pixels change between frames a
second apart when the wind blows, and stay the same in still air; its shadow moves too."""

import numpy as np
import pytest

from engine.assets.shapes import box
from engine.components import MeshRenderer, Transform
from engine.quality import QualitySettings
from engine.render.shaders import create_program
from engine.resources import Clock
from engine.wind import Wind
from tests.gl_scene import Frames, lit_world, model, top_down_scene

pytestmark = pytest.mark.gl


def _frames_a_second_apart(ctx, wind: Wind | None, sway: float = 0.15, quality=None):
    """Two frames of a tall swaying post, at t = 2 s and 3 s, the camera still."""
    world = lit_world()
    if quality is not None:
        world.set_resource(quality)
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
    first, second = _frames_a_second_apart(ctx, Wind(strength=8.0, gustiness=1.0))
    changed = np.abs(first - second).max(axis=2) > 8
    assert changed.sum() > 10


@pytest.mark.parametrize("wind", [None, Wind(strength=0.0)], ids=["no wind", "calm"])
def test_vegetation_is_still_in_still_air(ctx, wind):
    first, second = _frames_a_second_apart(ctx, wind)
    np.testing.assert_array_equal(first, second)


def test_a_material_that_does_not_sway_is_still_in_the_wind(ctx):
    first, second = _frames_a_second_apart(ctx, Wind(strength=6.0), sway=0.0)
    np.testing.assert_array_equal(first, second)


def test_vegetation_past_the_sway_distance_is_still(ctx):
    far = QualitySettings(sway_distance=2.0)  # the post stands about 8 m from the eye
    first, second = _frames_a_second_apart(ctx, Wind(strength=8.0, gustiness=1.0), quality=far)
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


@pytest.mark.parametrize("sway_shadows", [True, False])
def test_swaying_shadows_redraw_their_cascades_each_frame(ctx, sway_shadows):
    """A post's shadow seen from above: with sway_shadows its cascades are drawn again as
    the wind moves and the shadow moves; without, they are kept and the shadow is still."""
    world, _ = top_down_scene(
        sun=(1.0, -0.6, 0.0), settings=QualitySettings(sway_shadows=sway_shadows)
    )
    world.set_resource(Wind(direction=(0.0, 1.0), strength=8.0, gustiness=1.0))
    post = model(box(0.3, 3.0, 0.3), (0.8, 0.3, 0.2), sway=0.15)
    world.create_entity(Transform(position=(-2.0, 0.0, 0.0)), MeshRenderer(post))
    frames = Frames(ctx, world)
    try:
        shadow = frames.renderer.pass_named("shadow")
        shots = []
        for time in (2.0, 3.0):
            world.resource(Clock).time = time
            shots.append(frames.render(np.int16))
        redrawn = shadow.redrawn
    finally:
        frames.close()
    shadow_side = np.abs(shots[0] - shots[1])[:, 64:].max(axis=2) > 8  # +x of the post's foot
    assert (redrawn > 0) == sway_shadows
    assert (shadow_side.sum() > 10) == sway_shadows
