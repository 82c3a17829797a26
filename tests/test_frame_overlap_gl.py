"""A frame is drawn in two parts (the opaque scene; then, after the next frame's simulation
and extraction, the water, particles, upscale and GUI): whoever reads a frame reads it
whole, and the split draws the same pixels as one call."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from engine.app import App
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.testing import extract
from tests.gl_scene import SIZE, add_boxes, add_lamp, app_scene, lit_world

pytestmark = pytest.mark.gl


def test_a_frame_read_after_frame_is_whole_and_as_run_draws_it(tmp_path):
    stepped, ran = (
        app_scene(App(size=SIZE, headless=True)),
        app_scene(App(size=SIZE, headless=True)),
    )
    try:
        stepped.frame(stepped.fixed.step)
        stepped.frame(stepped.fixed.step)  # the second frame's GUI not yet drawn
        ran.run(2)
        a = np.asarray(Image.open(stepped.screenshot(tmp_path / "a.png")))
        b = np.asarray(Image.open(ran.screenshot(tmp_path / "b.png")))
        np.testing.assert_array_equal(a, b)
        assert (a[4:24, 4:80] != a[-1, -1]).any()  # the label drew
        assert stepped.stats.draw_calls == ran.stats.draw_calls > 0
    finally:
        stepped.close()
        ran.close()


def test_the_two_parts_draw_what_render_draws(ctx):
    world = lit_world()
    add_boxes(world)
    add_lamp(world)
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    try:
        with pytest.raises(RuntimeError, match="draw_opaque"):
            renderer.draw_rest(extract(world), target.fbo)
        renderer.render(extract(world), target.fbo)
        whole = read_pixels(target.fbo)
        queue = extract(world)
        renderer.draw_opaque(queue, target.fbo)
        renderer.draw_rest(queue, target.fbo)
        np.testing.assert_array_equal(read_pixels(target.fbo), whole)
        assert ctx.error == "GL_NO_ERROR"
    finally:
        target.release()
        renderer.release()
