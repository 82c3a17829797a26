"""What the benchmark subcommands share: the seed, the table and JSON output, the scene flags,
and the command line's defaults. No GL at import, so ``ticks`` and the parser load none."""

from __future__ import annotations

import argparse
import functools
import importlib
import json
import statistics
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from engine.atomic import write_text_atomically
from engine.cli import parse_size, positive_int, render_scale

if TYPE_CHECKING:
    from engine.app import App

SEED = 1234
# Defaults the parser shows, here so that building it loads no subcommand's module.
BLOCK_FRAMES = 3  # shadows: measured frames per variant per block, after one unmeasured
# On a shared machine a frame's time swings by several ms, more than the differences
# measured: runs of 60 blocks (180 frames a variant, about a minute for the demo) in one
# period agreed within about a millisecond, where runs of 20 spread over 3 ms.
DEFAULT_BLOCKS = 60
DEFAULT_PAIRS = 150  # pass: frame pairs, one with the pass and one without
DEFAULT_COUNTS = (1000, 10000, 100000)  # ticks: entity counts
DEFAULT_REPEATS = 7  # ticks: timed ticks
# --preset: the scenes' builders, MODULE:FUNC like --scene (the demo's: the framework never
# imports the demo, it names the function that builds the scene).
PRESETS = {"thesis": "game.presets:build_thesis", "forest": "game.presets:build_forest"}
SOAK_CYCLE = 100  # soak: frames after which its churn repeats (checkpoints fall on whole ones)
SOAK_FRAMES = 10_000  # soak: frames run
SOAK_WARMUP = 1_000  # soak: frames before the first checkpoint


def print_table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> None:
    """Aligned columns: names left, numbers right, so runs are easy to compare by eye."""
    widths = [max(len(row[i]) for row in [header, *rows]) for i in range(len(header))]
    for row in [header, *rows]:
        cells = [
            cell.ljust(w) if i == 0 else cell.rjust(w)
            for i, (cell, w) in enumerate(zip(row, widths, strict=True))
        ]
        print("  ".join(cells))


def write_json(path: Path, value: object) -> None:
    """Write results for scripts and CI to compare (atomically); creates the folder if needed."""
    write_text_atomically(path, json.dumps(value, indent=2) + "\n")


def median_difference(a: list[float], b: list[float]) -> float:
    """Median of pairwise differences: a drift of the host's speed moves it less than it
    moves a difference of medians, since each pair was measured close together."""
    return statistics.median(x - y for x, y in zip(a, b, strict=True))


def scene_builder(spec: str) -> Callable[[App], object]:
    """``"package.module:function"`` -> that function; how other scenes (the demo) are benched."""
    module_name, sep, attr = spec.partition(":")
    if not sep or not module_name or not attr:
        raise argparse.ArgumentTypeError(f"bad scene {spec!r}: expected module:function")
    try:
        builder = getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError) as exc:
        raise argparse.ArgumentTypeError(f"cannot load scene {spec!r}: {exc}") from None
    if not callable(builder):
        raise argparse.ArgumentTypeError(f"scene {spec!r} is not callable")
    return builder


def add_scene_flags(command: argparse.ArgumentParser) -> None:
    """The flags every subcommand that renders a scene takes. ``--scene`` defaults to None,
    the built-in scene, which :func:`engine.bench.scene.scene_app` resolves, so that parsing
    loads no GL; ``--preset`` (one of PRESETS, instead of ``--scene``) is resolved by
    :func:`scene_build`."""
    command.add_argument(
        "--size", type=parse_size, default=(1280, 720), metavar="WxH", help="(1280x720)"
    )
    command.add_argument(
        "--moving",
        action="store_true",
        help="walk and turn the camera while measuring (presets move on their own path)",
    )
    which = command.add_mutually_exclusive_group()
    which.add_argument(
        "--scene",
        type=scene_builder,
        default=None,
        metavar="MODULE:FUNC",
        help="a function(app) that builds the scene, e.g. game.scene:build_scene (built-in)",
    )
    which.add_argument(
        "--preset",
        choices=PRESETS,
        default=None,
        help="a benchmark scene (game.presets), its camera on a fixed path",
    )
    command.add_argument(
        "--entities",
        type=positive_int,
        default=None,
        metavar="N",
        help="--preset forest: trees (1000)",
    )
    command.add_argument(
        "--render-scale",
        type=render_scale,
        default=None,
        metavar="S|auto",
        help="the 3D stages' scale of the output size (the default: auto on a CPU rasteriser)",
    )
    command.add_argument("--json", type=Path, metavar="PATH", help="also write the result here")


def check_scene_flags(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """Usage errors between the scene flags: ``--entities`` only with the forest, and no
    ``--moving`` with a preset (its camera has its own path)."""
    if getattr(args, "entities", None) is not None and args.preset != "forest":
        parser.error("argument --entities: only --preset forest takes it")
    if args.preset is not None and args.moving:
        parser.error("argument --moving: a preset moves its camera on its own path")


def scene_build(args: argparse.Namespace) -> Callable[[App], object] | None:
    """The ``build`` a subcommand runs: ``--scene``'s function, ``--preset``'s builder, or
    None (the built-in scene)."""
    if args.preset is None:
        build = args.scene
    else:
        from engine.bench.presets import preset_builder

        build = preset_builder(args.preset, args.entities)
    scale = getattr(args, "render_scale", None)
    return build if scale is None else functools.partial(_build_at_scale, build, scale)


def _build_at_scale(build: Callable[[App], object] | None, scale: float | str, app: App):
    """``build`` (the built-in scene when None), then the scene's render scale set."""
    from engine.bench.scene import build_bench_scene

    built = (build or build_bench_scene)(app)
    app.quality.render_scale = scale
    return built


def alternating_frames(app: App, pairs: int, switch: Callable[[bool], None]) -> dict:
    """Frame times of ``app`` with a variant on and off (``switch(True)`` / ``switch(False)``
    before each frame), in ABBA order so a drifting machine speed touches both alike:
    ``{True: [ms, ...], False: [ms, ...]}``."""
    from engine.stats import FrameStats

    times: dict[bool, list[float]] = {True: [], False: []}
    for pair in range(pairs):
        for on in (True, False) if pair % 2 == 0 else (False, True):
            switch(on)
            app.stats = FrameStats()
            app.run(1)
            times[on].extend(app.stats.frame_ms)
    return times


def ab_summary(times: dict, on: str, off: str) -> dict:
    """Medians of :func:`alternating_frames`' two sides under the names ``on`` and ``off``,
    their ratio, and the median of the pairs' own differences."""
    first, second = statistics.median(times[True]), statistics.median(times[False])
    return {
        "frame_ms": {on: first, off: second},
        "ratio": first / second if second > 0 else float("nan"),
        "paired_cost_ms": median_difference(times[True], times[False]),
    }
