"""The post stage on a headless context: each effect drawn only when switched on, bloom
glowing round a bright emitter at night, blur softening, grading following the hour."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.shapes import box
from engine.components import DirectionalLight, MeshRenderer, Transform
from engine.errors import ShaderError
from engine.extraction import default_extraction
from engine.quality import FrameQuality, QualitySettings
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.resources import Environment, TimeOfDay
from engine.systems.transform import TransformSystem
from engine.testing import tick
from tests.gl_scene import SIZE, add_ball, add_boxes, add_lamp, lit_world, model

pytestmark = pytest.mark.gl

POST_PASSES = ("bloom", "color", "blur")


def _day() -> object:
    world = lit_world()
    add_boxes(world)
    add_ball(world)
    add_lamp(world)
    tick(world, TransformSystem())
    return world


def _night() -> object:
    """A dark ground and, in the middle of the view, a small glowing cube."""
    world = lit_world(sun=False)
    world.create_entity(DirectionalLight(direction=(-0.5, -1.0, -0.4), color=(0, 0, 0)))
    env = world.resource(Environment)
    env.ambient, env.fog_density, env.fog_color = 0.05, 0.0, (0.02, 0.02, 0.04)
    ember = model(box(0.6, 0.6, 0.6), (1.0, 0.7, 0.3), unlit=True)
    world.create_entity(Transform(position=(0.0, 1.2, 2.0)), MeshRenderer(ember))
    tick(world, TransformSystem())
    return world


def _draw(ctx, world, settings: QualitySettings, scale: float = 1.0, renderer=None):
    """The frame and its draw count, ``world`` seen with ``settings``."""
    world.set_resource(settings)
    own = renderer is None
    renderer = renderer or Renderer(ctx)
    target, schedule = RenderTarget(ctx, SIZE), default_extraction()
    try:
        schedule.run_input(world)
        stats = renderer.render(schedule.run(world), target.fbo, FrameQuality(scale))
        assert ctx.error == "GL_NO_ERROR"
        return read_pixels(target.fbo).astype(int), stats.draw_calls
    finally:
        target.release()
        if own:
            renderer.release()


@pytest.mark.parametrize("scale", [1.0, 0.5])
def test_with_every_effect_off_the_frame_and_its_draws_are_todays(ctx, scale):
    renderer = Renderer(ctx)
    try:
        plain, plain_draws = _draw(ctx, _day(), QualitySettings(), scale, renderer)
        for name in POST_PASSES:  # today's frame: without the post passes at all
            renderer.remove_pass(name)
        today, today_draws = _draw(ctx, _day(), QualitySettings(), scale, renderer)
    finally:
        renderer.release()
    np.testing.assert_array_equal(plain, today)
    assert plain_draws == today_draws


@pytest.mark.parametrize(
    ("knob", "draws"),
    [
        ({"bloom": True}, 8),
        ({"tone_mapping": True}, 1),
        ({"color_grading": True}, 1),
        ({"contrast": 1.3}, 1),
        ({"blur": 6.0}, 4),
        ({"contrast": 1.3, "blur": 6.0}, 5),
    ],
)
def test_each_effect_draws_only_when_on(ctx, knob, draws):
    """Its own draws at scale 1: the colour pass draws into the output (bloom: 7 and the
    composite); the blur's 3 leave a half-size frame, which the upscale brings up."""
    _, off = _draw(ctx, _day(), QualitySettings())
    _, on = _draw(ctx, _day(), QualitySettings(**knob))
    assert on - off == draws


def _ring(pixels: np.ndarray, near: bool = False) -> float:
    """Mean luminance in a ring round the frame's centre, outside the ember itself (``near``:
    its inner few pixels)."""
    h, w = pixels.shape[:2]
    y, x = np.mgrid[:h, :w]
    r = np.hypot(y - h * 0.5, x - w * 0.5)
    lum = pixels @ np.array([0.2126, 0.7152, 0.0722])
    return float(lum[(r > 10) & (r < (14 if near else 22))].mean())


@pytest.mark.parametrize("scale", [1.0, 0.5])
def test_bloom_raises_the_luminance_round_a_bright_emitter_at_night(ctx, scale):
    """At scale 1 and below it (the upscale reads the effects' frame)."""
    off, _ = _draw(ctx, _night(), QualitySettings(), scale)
    on, _ = _draw(ctx, _night(), QualitySettings(bloom=True), scale)
    assert _ring(on) > _ring(off) + 1.5  # the whole ring, most of it far from the ember
    assert _ring(on, near=True) > _ring(off, near=True) + 3.0
    corner = (slice(0, 10), slice(0, 10))
    assert np.abs(on[corner] - off[corner]).max() <= 2  # far from the light: the same


def test_blur_lowers_local_contrast(ctx):
    sharp, _ = _draw(ctx, _day(), QualitySettings())
    soft, _ = _draw(ctx, _day(), QualitySettings(blur=8.0))
    assert np.abs(np.diff(soft, axis=1)).mean() < 0.75 * np.abs(np.diff(sharp, axis=1)).mean()
    assert abs(soft.mean() - sharp.mean()) < 6  # blurred, not darkened


def test_contrast_spreads_the_frame_about_mid_grey(ctx):
    plain, _ = _draw(ctx, _day(), QualitySettings())
    strong, _ = _draw(ctx, _day(), QualitySettings(contrast=1.5))
    assert strong.std() > plain.std() * 1.2


def test_grading_changes_with_the_hour(ctx):
    frames = {}
    for hour in (0.0, 12.0, 18.0):
        world = _day()
        world.set_resource(TimeOfDay(hours=hour, paused=True))
        frames[hour], _ = _draw(ctx, world, QualitySettings(color_grading=True))
    night, noon, sunset = (frames[h].reshape(-1, 3).mean(axis=0) for h in (0.0, 12.0, 18.0))
    assert night[2] - night[0] > noon[2] - noon[0] + 5  # night: bluer
    assert sunset[0] - sunset[2] > noon[0] - noon[2] + 5  # sunset: warmer


def test_tone_mapping_exposure_brightens(ctx):
    dim, _ = _draw(ctx, _day(), QualitySettings(tone_mapping=True, exposure=0.5))
    bright, _ = _draw(ctx, _day(), QualitySettings(tone_mapping=True, exposure=2.0))
    assert bright.mean() > dim.mean() + 20


def test_a_broken_post_shader_is_a_shader_error_naming_its_file(ctx, tmp_path):
    from engine.data_dirs import SHADER_DIR

    for path in SHADER_DIR.iterdir():
        (tmp_path / path.name).write_text(path.read_text())
    broken = (SHADER_DIR / "post_color.frag").read_text().replace("vec3 c =", "vec3 c = nope +")
    (tmp_path / "post_color.frag").write_text(broken)
    renderer = Renderer(ctx)
    renderer.strict = True
    renderer.shaders.shader_dir = tmp_path
    try:
        with pytest.raises(ShaderError, match=r"post_color\.frag") as raised:
            _draw(ctx, _day(), QualitySettings(contrast=1.2), renderer=renderer)
    finally:
        renderer.release()
    assert raised.value.path.endswith("post_color.frag") and raised.value.line is not None


def test_the_post_targets_outlive_a_switch_and_go_once_the_effects_stay_off(ctx):
    """Switching an effect on and off keeps its targets (no full-size target made each
    time); left off for POST_KEEP_FRAMES, what it made is released."""
    from engine.render.post_targets import POST_KEEP_FRAMES

    renderer = Renderer(ctx)
    world = _day()
    try:
        _draw(ctx, world, QualitySettings(), renderer=renderer)
        plain = _targets(renderer)
        _draw(ctx, world, QualitySettings(bloom=True, blur=4.0), renderer=renderer)
        with_post = _targets(renderer)
        assert with_post[0] > plain[0] + 4  # the 3D frame's, the spare, bloom's, blur's
        _draw(ctx, world, QualitySettings(), renderer=renderer)
        assert _targets(renderer) == with_post  # kept over the switch
        for _ in range(POST_KEEP_FRAMES):
            _draw(ctx, world, QualitySettings(), renderer=renderer)
        assert _targets(renderer) == plain
    finally:
        renderer.release()


def _targets(renderer) -> tuple[int, int]:
    counts = renderer.gl_objects.counts()
    return counts.get("texture", 0), counts.get("framebuffer", 0)
