"""The dynamic render scale: it holds the frame budget in steps, without swinging, and leaves
a fixed scale (and a GPU) alone. No GL: frame times are fed by hand."""

from __future__ import annotations

import itertools

import pytest

from engine.quality import QualitySettings, parse_render_scale
from engine.resolution import COOLDOWN, SCALE_STEP, WARMUP, DynamicResolution

AUTO = QualitySettings()  # auto, 33.3 ms


def run(controller: DynamicResolution, cost, frames: int, settings=AUTO) -> list[float]:
    """Frames whose time is ``cost(scale)``; the scale each was drawn at."""
    scales = []
    for _ in range(frames):
        scale = controller.scale(settings, software=True)
        scales.append(scale)
        controller.observe(cost(scale), settings, software=True)
    return scales


def pixel_bound(full_ms: float, fixed_ms: float = 0.0):
    return lambda scale: fixed_ms + full_ms * scale * scale


def test_a_slow_frame_comes_down_in_steps_to_the_budget_and_stays():
    controller = DynamicResolution()
    scales = run(controller, pixel_bound(60.0), 200)
    assert scales[0] == 1.0
    steps = {round(b - a, 6) for a, b in itertools.pairwise(scales) if a != b}
    assert steps == {-SCALE_STEP}  # one step at a time, never up
    final = scales[-1]
    assert 60.0 * final**2 <= AUTO.frame_budget_ms  # under budget...
    assert 60.0 * (final + SCALE_STEP) ** 2 > AUTO.frame_budget_ms  # ...at the highest such
    assert len(set(scales[-100:])) == 1  # and it stays there


def test_it_waits_out_the_warmup_and_a_cooldown_before_moving():
    controller = DynamicResolution()
    scales = run(controller, pixel_bound(200.0), WARMUP + COOLDOWN)
    assert set(scales) == {1.0}
    assert run(controller, pixel_bound(200.0), 1) == [1.0 - SCALE_STEP]


def test_it_never_goes_below_the_minimum():
    controller = DynamicResolution()
    scales = run(controller, pixel_bound(500.0, fixed_ms=50.0), 300)
    assert min(scales) == AUTO.min_render_scale == scales[-1]
    settings = QualitySettings(min_render_scale=0.7)
    assert min(run(DynamicResolution(), pixel_bound(500.0), 300, settings)) == 0.75


def test_a_cheap_frame_climbs_back_to_full_scale():
    controller = DynamicResolution()
    run(controller, pixel_bound(100.0), 200)
    assert controller.current < 1.0
    scales = run(controller, pixel_bound(10.0), 200)
    assert scales[-1] == 1.0


def test_no_swing_between_two_scales_that_straddle_the_budget():
    """Frames that do not shrink with the pixels (a main-thread-bound scene): the pixel model
    promises the next scale up fits, the measurement across the move says it does not."""
    controller = DynamicResolution()
    cost = pixel_bound(14.0, fixed_ms=22.0)  # 36 ms at 1.0, 33.9 at 0.875, 31.9 at 0.75
    scales = run(controller, cost, 400)
    changes = sum(a != b for a, b in itertools.pairwise(scales))
    assert changes <= 4
    assert len(set(scales[-200:])) == 1


def test_a_fixed_scale_and_a_gpu_are_left_alone():
    fixed = QualitySettings(render_scale=0.75)
    assert set(run(DynamicResolution(), pixel_bound(300.0), 100, fixed)) == {0.75}
    controller = DynamicResolution()
    for _ in range(100):
        assert controller.scale(AUTO, software=False) == 1.0
        controller.observe(300.0, AUTO, software=False)


@pytest.mark.parametrize("text", ["0", "1.5", "-1", "fast", "nan"])
def test_bad_render_scales_are_refused_by_name(text):
    with pytest.raises(ValueError, match=r"render.scale"):
        parse_render_scale(text)


def test_render_scales_parse():
    assert parse_render_scale("auto") == "auto"
    assert parse_render_scale("0.5") == 0.5
    with pytest.raises(ValueError, match=r"render.scale"):
        QualitySettings(render_scale=2.0)


def test_the_command_lines_take_a_render_scale_and_refuse_a_bad_one():
    import argparse

    from engine.bench.__main__ import build_parser
    from engine.cli import render_scale

    assert render_scale("AUTO") == "auto"
    with pytest.raises(argparse.ArgumentTypeError, match="render_scale"):
        render_scale("3")
    args = build_parser().parse_args(["scene", "--render-scale", "0.75", "--screenshot", "x.png"])
    assert args.render_scale == 0.75 and str(args.screenshot) == "x.png"


def test_the_environment_sets_the_default_render_scale(monkeypatch):
    from engine.quality import RENDER_SCALE_ENV, default_quality

    monkeypatch.setenv(RENDER_SCALE_ENV, "0.625")
    assert default_quality().render_scale == 0.625
    monkeypatch.setenv(RENDER_SCALE_ENV, "auto")
    assert default_quality().render_scale == "auto"
    monkeypatch.setenv(RENDER_SCALE_ENV, "huge")
    with pytest.raises(ValueError, match=RENDER_SCALE_ENV):
        default_quality()
    monkeypatch.delenv(RENDER_SCALE_ENV)
    assert default_quality() == QualitySettings()
