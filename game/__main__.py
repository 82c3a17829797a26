"""python -m game: play the nature demo in a window, or headless with a screenshot and stats."""

from __future__ import annotations

import argparse
import gc
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from engine.app import App, display_available
from engine.atomic import write_text_atomically
from engine.cli import (
    CliParser,
    float_between,
    non_negative_int,
    parse_size,
    render_scale,
    run_cli,
)
from engine.reload import DevSettings
from engine.systems.audio import AudioSettings
from engine.systems.daynight import set_time
from engine.weather import STATES
from game.controls import TimeControls
from game.interface import add_interface
from game.look import use_demo_look
from game.scene import START_HOURS, build_scene, start_weather
from game.terrain import DEFAULT_RESOLUTION

TERRAIN_SIZES = (17, 4097)  # vertices along a side

HEADLESS_FRAMES = 60
DEFAULT_OUT = Path("out")


def _parser() -> CliParser:
    parser = CliParser(prog="python -m game", description=__doc__)
    parser.add_argument(
        "--headless", action="store_true", help="no window (automatic without a display)"
    )
    parser.add_argument("--frames", type=non_negative_int, help="stop after N frames")
    parser.add_argument("--size", type=parse_size, default=(1280, 720), help="WIDTHxHEIGHT")
    parser.add_argument("--seed", type=int, default=0, help="world generation seed")
    parser.add_argument("--screenshot", type=Path, help="PNG of the last frame")
    parser.add_argument("--stats", type=Path, help="JSON frame statistics")
    parser.add_argument(
        "--record",
        type=Path,
        metavar="DIR",
        help=f"headless: write every frame as DIR/frame-0001.png, ... "
        f"(--frames of them, {HEADLESS_FRAMES})",
    )
    parser.add_argument(
        "--terrain-size",
        type=_terrain_size,
        default=DEFAULT_RESOLUTION,
        metavar="N",
        help=f"terrain vertices along a side, {TERRAIN_SIZES[0]}-{TERRAIN_SIZES[1]} "
        f"({DEFAULT_RESOLUTION}); the land's extent stays the same",
    )
    parser.add_argument(
        "--render-scale",
        type=render_scale,
        metavar="S|auto",
        help="the 3D scene's scale of the window (auto: holds 30 fps on a CPU rasteriser)",
    )
    parser.add_argument(
        "--dev",
        action="store_true",
        help="hot reload: changed shader, texture, model and font files are picked up as "
        "the game runs, F5 reloads at once",
    )
    parser.add_argument(
        "--time-of-day",
        type=float_between(0.0, 24.0),
        metavar="H",
        help=f"starting hour, 0-24 ({START_HOURS:g})",
    )
    parser.add_argument(
        "--weather",
        choices=STATES,
        help="starting weather, already settled (clear); R and the Weather button change it",
    )
    parser.add_argument(
        "--volume",
        type=float_between(0.0, 1.0),
        default=1.0,
        metavar="V",
        help="master sound volume, 0-1 (1); M mutes and unmutes while playing",
    )
    parser.add_argument(
        "--no-post",
        action="store_true",
        help="without the demo's bloom and colour grading (the engine's plain frame)",
    )
    return parser


def _terrain_size(text: str) -> int:
    low, high = TERRAIN_SIZES
    if text.strip().isdigit() and low <= int(text) <= high:
        return int(text)
    raise argparse.ArgumentTypeError(f"expected an integer from {low} to {high}, got {text!r}")


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    headless = args.headless or args.record is not None or not display_available()
    frames = args.frames
    screenshot, stats_path = args.screenshot, args.stats
    if args.record is not None:
        frames = HEADLESS_FRAMES if frames is None else frames
    elif headless and frames is None:
        frames = HEADLESS_FRAMES
        screenshot = screenshot or DEFAULT_OUT / "demo.png"
        stats_path = stats_path or DEFAULT_OUT / "stats.json"
    app = App(size=args.size, title="Natura: nature demo", headless=headless)
    try:
        build_scene(app, seed=args.seed, terrain_size=args.terrain_size)
        if not args.no_post:
            use_demo_look(app.quality)
        if args.time_of_day is not None:
            set_time(app.world, args.time_of_day)
        if args.weather is not None:
            start_weather(app.world, args.weather)
        if args.render_scale is not None:
            app.quality.render_scale = args.render_scale
        if args.dev:
            app.world.set_resource(DevSettings(hot_reload=True))
        app.world.resource(AudioSettings).volume = args.volume
        app.add_system(TimeControls())
        add_interface(app, seed=args.seed, terrain_size=args.terrain_size)
        if args.record is not None:
            _record(app, args.record, frames)
        else:
            app.run(frames=frames)
        if screenshot is not None:
            print(f"screenshot: {app.screenshot(screenshot)}")
        if stats_path is not None:
            _write_stats(app, stats_path)
    finally:
        app.close()
    return 0


def record_name(index: int) -> str:
    """The file of the ``index``-th recorded frame, from 1: ``frame-0001.png``."""
    return f"frame-{index:04d}.png"


def _record(app: App, folder: Path, frames: int) -> None:
    """Run ``frames`` frames one at a time, saving each as it was drawn."""
    for index in range(1, frames + 1):
        app.run(1)
        app.screenshot(folder / record_name(index))
    if frames:
        print(f"recorded: {folder / record_name(1)} ... {record_name(frames)} ({frames} frames)")
    else:
        print("recorded: no frames (--frames 0)")


def _write_stats(app: App, path: Path) -> None:
    summary = app.stats.summary(app.size)
    summary["display"] = "window" if app.window is not None else "headless"
    audio = app.world.try_resource(AudioSettings)
    summary["voices"] = audio.voices if audio is not None else []
    write_text_atomically(path, json.dumps(summary, indent=2))
    frame = summary["frame_ms"]
    print(
        f"stats: {path} ({summary['frames']} frames, median {frame['median']:.1f} ms, "
        f"p95 {frame['p95']:.1f} ms, {summary['draw_calls']} draws, "
        f"{summary['triangles']} triangles)"
    )


def _exit(status: int) -> NoReturn:
    """End the program. The interpreter's finalization then collects garbage over every object
    the run made, all still alive: 90-150 ms after a one-frame run (2 cores). Frozen, they are
    skipped; nothing runs after this to want them collected."""
    gc.freeze()
    sys.exit(status)


if __name__ == "__main__":
    _exit(run_cli(main, "game"))
