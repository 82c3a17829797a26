"""``pass NAME``: what one render pass costs a frame, from frames alternately with it and
without it in one App."""

from __future__ import annotations

import statistics
from collections.abc import Callable

from engine.app import App
from engine.bench.core import alternating_frames, median_difference
from engine.bench.scene import scene_app
from engine.render.passes import default_passes

PASS_WARMUP = 5  # frames before measuring: shader compiles, uploads, the first bakes
# The post passes draw nothing while their effect is off (the default), so theirs is timed
# by switching the effect in the QualitySettings: with it, without it (the frame then goes
# straight to the output, as it does for a user who leaves it off).
POST_EFFECTS: dict[str, dict[str, object]] = {
    "bloom": {"bloom": True},
    "color": {"tone_mapping": True, "color_grading": True},
    "blur": {"blur": 8.0},
}


def pass_names() -> list[str]:
    """Every render pass a benchmark can switch off, in drawing order."""
    return [p.name for stage in default_passes().values() for p in stage]


def run_pass_cost(
    size: tuple[int, int],
    name: str,
    pairs: int,
    build: Callable[[App], object] | None = None,
    moving: bool = False,
) -> dict:
    """What one render pass costs a frame: frames alternately with the pass and without it
    (ABBA order, in one App), so whatever the pass's work shares with the rest of the frame
    (a CPU rasteriser bins a whole frame's draws and shades each tile while it is in cache)
    is counted as in a real frame. Timing the pass alone between GL finishes, as ``scene
    --passes`` does, would count a flush and cold tiles that a real frame does not pay."""
    app = scene_app(size, build, moving)
    try:
        render_pass = app.renderer.pass_named(name)
        effect = POST_EFFECTS.get(name, {})
        off = {knob: getattr(app.quality, knob) for knob in effect}

        def switch(enabled: bool) -> None:
            render_pass.enabled = enabled
            for knob, value in (effect if enabled else off).items():
                setattr(app.quality, knob, value)

        for enabled in (True, False):  # compile and allocate both sides before measuring
            switch(enabled)
            app.run(PASS_WARMUP)

        times = alternating_frames(app, pairs, switch)
    finally:
        app.close()
    on, off = statistics.median(times[True]), statistics.median(times[False])
    return {
        "pass": name,
        "size": list(size),
        "pairs": pairs,
        "frame_ms": {"with": on, "without": off},
        "cost_ms": on - off,
        "paired_cost_ms": median_difference(times[True], times[False]),
    }


def pass_rows(result: dict) -> list[tuple[str, str]]:
    """A pass's cost as (metric, value) rows for the printed table."""
    name, ms = result["pass"], result["frame_ms"]
    return [
        (f"frame_ms median with {name}", f"{ms['with']:.2f}"),
        (f"frame_ms median without {name}", f"{ms['without']:.2f}"),
        ("cost_ms (difference of medians)", f"{result['cost_ms']:+.2f}"),
        ("cost_ms (median of pair differences)", f"{result['paired_cost_ms']:+.2f}"),
    ]
