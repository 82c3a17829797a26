"""Light sources: emissive surfaces glow in the dark, unlit ones show their colour as it is."""

import numpy as np
import pytest

from engine.assets.mesh import Material
from engine.assets.shapes import box
from engine.components import DirectionalLight, MeshRenderer, Transform
from engine.resources import Environment
from tests.gl_scene import lit_world, model, render

pytestmark = pytest.mark.gl

CENTRE = (64, 64)  # the box fills the middle of the view


def _box_pixel(ctx, sun: bool, **material) -> np.ndarray:
    world = lit_world(sun=sun)
    if not sun:  # night: a sun gone dark (with no light at all the frame keeps a default)
        world.create_entity(DirectionalLight(direction=(-0.5, -1.0, -0.4), color=(0, 0, 0)))
    env = world.resource(Environment)
    env.ambient, env.fog_density = 0.05, 0.0
    crate = model(box(2.0, 2.0, 2.0), (0.2, 0.7, 0.3), **material)
    world.create_entity(Transform(position=(0.0, 1.0, 3.0)), MeshRenderer(crate))
    pixels, _ = render(ctx, world)
    return pixels[CENTRE].astype(int)


def test_an_emissive_box_glows_in_the_dark(ctx):
    dark = _box_pixel(ctx, sun=False)
    glowing = _box_pixel(ctx, sun=False, emissive=(1.0, 0.6, 0.2))
    assert dark.max() < 60  # ambient alone
    assert glowing[0] > 200 and glowing[0] > glowing[1] > glowing[2]  # its own warm light


def test_an_unlit_box_shows_its_colour_by_day_and_night(ctx):
    night = _box_pixel(ctx, sun=False, unlit=True)
    day = _box_pixel(ctx, sun=True, unlit=True)
    np.testing.assert_allclose(night, day, atol=1)
    np.testing.assert_allclose(night, np.array([0.2, 0.7, 0.3]) * 255, atol=3)


def test_emissive_must_be_a_colour():
    with pytest.raises(ValueError, match="emissive"):
        Material(emissive=(1.0, -0.5, 0.0))
    with pytest.raises(ValueError, match="emissive"):
        Material(emissive=(1.0, 0.5))
