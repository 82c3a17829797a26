"""Render scale on a headless context: the 3D stages drawn smaller and brought up to the
output size look like the full-size frame, and the GUI drawn after is the same pixels."""

from __future__ import annotations

import numpy as np
import pytest

from engine.bench.compare import ssim
from engine.components import GuiButton, GuiNode, TextLabel
from engine.extraction import default_extraction
from engine.gui.layout import Place
from engine.quality import FrameQuality
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.resources import Environment
from engine.systems.transform import TransformSystem
from engine.testing import extract, make_world, tick
from tests.gl_scene import add_ball, add_boxes, add_lamp, lit_world

pytestmark = pytest.mark.gl

SIZE = (256, 192)


def _frames(ctx, world, qualities) -> list[np.ndarray]:
    """The same world drawn once at each quality, by one renderer into one target."""
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    schedule = default_extraction()
    try:
        frames = []
        for quality in qualities:
            schedule.run_input(world)
            renderer.render(schedule.run(world), target.fbo, quality)
            frames.append(read_pixels(target.fbo))
        assert ctx.error == "GL_NO_ERROR"
        return frames
    finally:
        target.release()
        renderer.release()


def _scene():
    world = lit_world()
    add_boxes(world)
    add_ball(world)
    add_lamp(world)
    tick(world, TransformSystem())
    return world


def test_a_scaled_frame_is_output_size_and_keeps_the_picture(ctx):
    full, half, plain = _frames(
        ctx, _scene(), [FrameQuality(1.0), FrameQuality(0.5), FrameQuality(0.5, sharpen=False)]
    )
    assert half.shape == full.shape == (SIZE[1], SIZE[0], 3)
    assert not np.array_equal(half, full)  # drawn smaller, so not the same pixels
    assert ssim(half, full) > 0.8
    assert ssim(plain, full) > 0.8
    # sharpening raises the local contrast a bilinear upscale loses
    assert (
        np.abs(np.diff(half.astype(int), axis=1)).mean()
        > np.abs(np.diff(plain.astype(int), axis=1)).mean()
    )


def test_the_gui_is_drawn_at_output_size_whatever_the_scale(ctx):
    world = make_world(SIZE)
    world.resource(Environment).fog_color = (0.2, 0.3, 0.4)
    world.create_entity(GuiNode(Place(10, 10, 200, 30)), TextLabel("Render scale 0.5", size_px=20))
    world.create_entity(GuiNode(Place(10, 60, 120, 32)), GuiButton("Shadows"))
    full, half, low = _frames(ctx, world, [FrameQuality(1.0), FrameQuality(0.5), FrameQuality(0.3)])
    assert (full != full[-1, -1]).any(axis=-1).sum() > 500  # the GUI drew
    np.testing.assert_array_equal(half, full)
    np.testing.assert_array_equal(low, full)


def test_the_scaled_target_goes_when_the_scale_returns_to_one(ctx):
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    world = _scene()
    try:
        renderer.render(extract(world), target.fbo, FrameQuality(1.0))
        renderer.render(extract(world), target.fbo, FrameQuality(0.5))
        renderer.render(extract(world), target.fbo, FrameQuality(0.5, sharpen=False))
        before = renderer.gl_objects.counts()  # every program the frames use compiled
        renderer.render(extract(world), target.fbo, FrameQuality(1.0))
        assert renderer.gl_objects.counts() != before  # the scaled target went
        renderer.render(extract(world), target.fbo, FrameQuality(0.5))
        assert renderer.outputs.scene is not None
        assert renderer.outputs.scene.size == (128, 96)
        renderer.render(extract(world), target.fbo, FrameQuality(0.75))
        assert renderer.outputs.scene.size == (192, 144)
        renderer.render(extract(world), target.fbo, FrameQuality(1.0))
        assert renderer.outputs.scene is None
        renderer.render(extract(world), target.fbo, FrameQuality(0.5, sharpen=False))
        assert renderer.gl_objects.counts() == before
    finally:
        target.release()
        renderer.release()


def test_the_app_draws_at_the_auto_scale_and_screenshots_at_output_size(tmp_path):
    from PIL import Image

    from engine.app import App
    from engine.quality import QualitySettings

    app = App(size=SIZE, headless=True)
    try:
        world = app.world
        world.set_resource(QualitySettings(render_scale="auto"))
        app.resolution.current = 0.5  # as if the controller had come down to it
        expected = 0.5 if app.software else 1.0
        assert app.render_scale == expected
        app.run(2)
        assert list(app.stats.render_scale) == [expected, expected]
        shot = Image.open(app.screenshot(tmp_path / "frame.png"))
        assert shot.size == SIZE
        assert app.stats.summary(app.size)["render_scale"]["median"] == expected
    finally:
        app.close()


def test_a_bad_knob_written_at_run_time_is_reported_once_and_the_frames_go_on(caplog):
    import logging

    from engine.app import App

    app = App(size=(64, 48), headless=True)
    strict = App(size=(64, 48), headless=True, strict=True)
    try:
        app.quality.render_scale = "fast"  # a field written after the settings were made
        app.quality.upscale = "lanczos"
        with caplog.at_level(logging.ERROR, logger="engine"):
            app.run(3)
        assert list(app.stats.render_scale) == [1.0] * 3  # the defaults (scale 1 in tests)
        (error,) = app.stats.errors
        assert "render_scale" in error and len(caplog.records) == 1
        strict.quality.render_scale = "fast"
        with pytest.raises(ValueError, match="render_scale"):
            strict.run(1)
    finally:
        app.close()
        strict.close()
