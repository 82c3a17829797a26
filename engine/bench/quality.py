"""``quality``: what each quality knob costs a frame, every knob against the defaults in one
App, in alternating blocks of frames (so a drifting machine speed touches both alike).

Each variant is a change to one settings resource (``QualitySettings``, ``ShadowSettings``,
``WaterSettings``); the reference is the same App with none, at a fixed render scale (the
auto scale would move under the variants and hide what they cost). A block's first frame
is not measured: it pays for the switch (a render target made, shadow maps redrawn).
"""

from __future__ import annotations

import statistics
from collections.abc import Callable
from dataclasses import dataclass, replace

from engine.app import App
from engine.bench.core import median_difference
from engine.bench.scene import scene_app
from engine.quality import QualitySettings
from engine.stats import FrameStats
from engine.systems.shadow import ShadowSettings
from engine.systems.water import WaterSettings

QUALITY_BLOCK = 4  # measured frames a block
QUALITY_WARMUP = 8  # frames before any block: compiles, uploads, bakes


@dataclass(frozen=True, slots=True)
class Knob:
    """One variant: a name for the table and the change it makes to a settings resource."""

    name: str
    resource: type
    changes: dict


def knobs(reference_scale: float) -> list[Knob]:
    """The variants measured, each against the defaults at ``reference_scale``."""
    scales = [s for s in (1.0, 0.75, 0.5) if s != reference_scale]
    upscaled = reference_scale < 1.0  # at 1 there is no upscale to vary
    return [
        *(Knob(f"render_scale {s:g}", QualitySettings, {"render_scale": s}) for s in scales),
        *([Knob("upscale bilinear", QualitySettings, {"upscale": "bilinear"})] * upscaled),
        Knob("texture_filter trilinear", QualitySettings, {"texture_filter": "trilinear"}),
        Knob("ground_sharpness 0", QualitySettings, {"ground_sharpness": 0.0}),
        Knob("water_reflections off", QualitySettings, {"water_reflections": False}),
        Knob("lod_fade_fraction 0", QualitySettings, {"lod_fade_fraction": 0.0}),
        Knob("sway off", QualitySettings, {"sway": False}),
        Knob("sway_shadows off", QualitySettings, {"sway_shadows": False}),
        Knob(
            "lod and impostor distances x2",
            QualitySettings,
            {"lod_distance": 90.0, "impostor_distance": 180.0},
        ),
        Knob("bloom", QualitySettings, {"bloom": True}),
        Knob("tone_mapping", QualitySettings, {"tone_mapping": True}),
        Knob("color_grading", QualitySettings, {"color_grading": True}),
        Knob("contrast 1.2", QualitySettings, {"contrast": 1.2}),
        Knob("blur 8", QualitySettings, {"blur": 8.0}),
        Knob(
            "post: bloom, tone mapping, grading",
            QualitySettings,
            {"bloom": True, "tone_mapping": True, "color_grading": True},
        ),
        Knob("shadows off", ShadowSettings, {"enabled": False}),
        Knob("shadow filter_taps 4", ShadowSettings, {"filter_taps": 4}),
        Knob("water reflection_scale 0.5", WaterSettings, {"reflection_scale": 0.5}),
    ]


def run_quality(
    size: tuple[int, int],
    blocks: int,
    build: Callable[[App], object] | None = None,
    reference_scale: float = 1.0,
) -> dict:
    """Every knob's frame-time medians with and without it, their difference and the
    median of the blocks' own differences."""
    app = scene_app(size, build, moving=False)
    try:
        app.quality.render_scale = reference_scale
        app.run(QUALITY_WARMUP)
        defaults = {kind: _resource(app, kind) for kind in (ShadowSettings, WaterSettings)}
        defaults[QualitySettings] = app.quality
        rows = [_measure(app, knob, defaults, blocks) for knob in knobs(reference_scale)]
    finally:
        app.close()
    return {"size": list(size), "reference_scale": reference_scale, "knobs": rows}


def _resource(app: App, kind: type):
    held = app.world.try_resource(kind)
    if held is None:
        held = kind()
        app.world.set_resource(held)
    return held


def _measure(app: App, knob: Knob, defaults: dict, blocks: int) -> dict:
    reference = defaults[knob.resource]
    variant = replace(reference, **knob.changes)
    times: dict[bool, list[float]] = {True: [], False: []}
    for block in range(blocks):
        for on in (True, False) if block % 2 == 0 else (False, True):
            app.world.set_resource(variant if on else reference)
            app.run(1)
            app.stats = FrameStats()
            app.run(QUALITY_BLOCK)
            times[on].append(statistics.median(app.stats.frame_ms))
    app.world.set_resource(reference)
    with_ms, without_ms = statistics.median(times[True]), statistics.median(times[False])
    return {
        "knob": knob.name,
        "frame_ms": {"variant": with_ms, "defaults": without_ms},
        "cost_ms": with_ms - without_ms,
        "paired_cost_ms": median_difference(times[True], times[False]),
    }


QUALITY_COLUMNS = ("variant", "defaults ms", "variant ms", "cost ms", "paired cost ms")


def quality_rows(result: dict) -> list[tuple[str, ...]]:
    return [
        (
            row["knob"],
            f"{row['frame_ms']['defaults']:.1f}",
            f"{row['frame_ms']['variant']:.1f}",
            f"{row['cost_ms']:+.1f}",
            f"{row['paired_cost_ms']:+.1f}",
        )
        for row in result["knobs"]
    ]
