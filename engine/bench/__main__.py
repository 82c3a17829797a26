"""``python -m engine.bench``: the command line. Each subcommand's module is imported only when
that subcommand runs, so ``ticks`` (and a bad flag) loads no GL."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from engine.bench.core import (
    BLOCK_FRAMES,
    DEFAULT_BLOCKS,
    DEFAULT_COUNTS,
    DEFAULT_PAIRS,
    DEFAULT_REPEATS,
    SOAK_CYCLE,
    SOAK_FRAMES,
    SOAK_WARMUP,
    add_scene_flags,
    check_scene_flags,
    print_table,
    scene_build,
    write_json,
)
from engine.cli import CliParser, int_list, non_negative_int, positive_int, run_cli


def build_parser() -> argparse.ArgumentParser:
    """The ``scene``, ``shadows``, ``pass``, ``crowd``, ``particles``, ``startup``, ``soak``
    and ``ticks`` subcommands; bad flags become one-line usage errors. A pass's name is checked in
    :func:`main`, since listing the passes loads GL."""
    parser = CliParser(
        prog="python -m engine.bench",
        description="Benchmark the engine: render a fixed scene, or time systems per tick.",
    )
    commands = parser.add_subparsers(
        dest="command",
        required=True,
        metavar="{scene,shadows,pass,crowd,particles,quality,ticks,startup,soak,compare}",
    )
    scene = commands.add_parser(
        "scene",
        help="render the benchmark scene (or a --preset: thesis, forest vs naive) headless",
    )
    add_scene_flags(scene)
    scene.add_argument(
        "--frames", type=positive_int, default=120, metavar="N", help="frames measured (120)"
    )
    scene.add_argument(
        "--warmup", type=non_negative_int, default=10, metavar="K", help="frames before (10)"
    )
    scene.add_argument("--passes", action="store_true", help="time each render pass (GL sync)")
    scene.add_argument(
        "--screenshot", type=Path, metavar="PATH", help="write the last measured frame here"
    )
    shadows = commands.add_parser(
        "shadows",
        help="what shadows cost a frame: off, on, one cascade and naive, A/B in one run",
    )
    add_scene_flags(shadows)
    shadows.add_argument(
        "--blocks",
        type=positive_int,
        default=DEFAULT_BLOCKS,
        metavar="N",
        help=f"interleaved blocks, {BLOCK_FRAMES} measured frames per variant each"
        f" ({DEFAULT_BLOCKS})",
    )
    cost = commands.add_parser(
        "pass", help="what one render pass costs a frame: frames with and without it, A/B"
    )
    cost.add_argument("name", metavar="NAME", help="the render pass (a wrong name lists them)")
    add_scene_flags(cost)
    cost.add_argument(
        "--pairs",
        type=positive_int,
        default=DEFAULT_PAIRS,
        metavar="N",
        help=f"frame pairs, one with the pass and one without ({DEFAULT_PAIRS})",
    )
    crowd = commands.add_parser(
        "crowd", help="what walking characters cost a frame: walking and still, A/B"
    )
    add_scene_flags(crowd)
    crowd.add_argument(
        "--characters", type=positive_int, default=100, metavar="N", help="crowd size (100)"
    )
    crowd.add_argument(
        "--model",
        default="game.character:build_character",
        metavar="PATH|MODULE:FUNC",
        help="the characters' model, with clips (the demo's hiker)",
    )
    crowd.add_argument(
        "--pairs", type=positive_int, default=DEFAULT_PAIRS, metavar="N", help="frame pairs"
    )
    particles = commands.add_parser(
        "particles", help="what N visible particles cost a frame: with and without, A/B"
    )
    add_scene_flags(particles)
    particles.add_argument(
        "--count", type=positive_int, default=10000, metavar="N", help="live particles (10000)"
    )
    particles.add_argument(
        "--pairs", type=positive_int, default=DEFAULT_PAIRS, metavar="N", help="frame pairs"
    )
    ticks = commands.add_parser("ticks", help="time systems per tick vs naive esper")
    ticks.add_argument(
        "--counts",
        type=int_list,
        default=None,
        metavar="N,N,...",
        help="entity counts, comma-separated (each system's own: transforms "
        f"{','.join(map(str, DEFAULT_COUNTS))}, characters 1,100,1000)",
    )
    ticks.add_argument(
        "--repeats", type=positive_int, default=DEFAULT_REPEATS, metavar="R", help="timed ticks (7)"
    )
    ticks.add_argument("--json", type=Path, metavar="PATH", help="also write the rows here")
    ticks.add_argument(
        "--module",
        action="append",
        default=[],
        metavar="PATH_OR_MODULE",
        help="import this .py file or module first: its register_tick_benchmark rows join the "
        "table (repeatable)",
    )
    ticks.add_argument(
        "--only-module", action="store_true", help="run only the --module benchmarks"
    )
    startup = commands.add_parser(
        "startup", help="launch to first frame: the demo vs Ursina's terrain and trees"
    )
    startup.add_argument(
        "--runs", type=positive_int, default=5, metavar="N", help="timed runs after a warm-up (5)"
    )
    startup.add_argument(
        "--ursina-venv",
        type=Path,
        metavar="DIR",
        help="venv for Ursina, made if missing and kept (default: a temporary one)",
    )
    startup.add_argument("--no-ursina", action="store_true", help="time only the demo")
    startup.add_argument("--json", type=Path, metavar="PATH", help="also write the result here")
    quality = commands.add_parser(
        "quality", help="what each quality knob costs a frame: variant and defaults, A/B"
    )
    add_scene_flags(quality)
    quality.add_argument(
        "--blocks",
        type=positive_int,
        default=6,
        metavar="N",
        help="alternating blocks of 4 measured frames per variant and side (6)",
    )
    compare = commands.add_parser(
        "compare", help="SSIM of two frames' luminance (e.g. two --screenshot PNGs)"
    )
    compare.add_argument("first", type=Path, metavar="A.png")
    compare.add_argument("second", type=Path, metavar="B.png")
    compare.add_argument("--json", type=Path, metavar="PATH", help="also write the result here")
    soak = commands.add_parser(
        "soak",
        help="make and drop models, entities, water and targets for N frames: GL objects "
        "and memory must stay flat",
    )
    soak.add_argument(
        "--frames", type=positive_int, default=SOAK_FRAMES, metavar="N", help="frames run (10000)"
    )
    soak.add_argument(
        "--warmup",
        type=positive_int,
        default=SOAK_WARMUP,
        metavar="K",
        help="frames before the first checkpoint, whole 100-frame cycles (1000)",
    )
    soak.add_argument("--json", type=Path, metavar="PATH", help="also write the result here")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand: print its table, and write its JSON when ``--json`` is given."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if hasattr(args, "preset"):
        check_scene_flags(parser, args)
    if args.command == "scene":
        from engine.bench.scene import run_scene, scene_rows

        if args.preset == "forest":
            from engine.bench.presets import DEFAULT_ENTITIES, run_forest

            entities = args.entities or DEFAULT_ENTITIES
            result: object = run_forest(
                args.size, entities, args.frames, args.warmup, args.passes, args.render_scale
            )
        else:
            build = scene_build(args)
            result = run_scene(
                args.size, args.frames, args.warmup, args.passes, build, args.moving,
                args.screenshot,
            )  # fmt: skip
        print_table(("metric", "value"), scene_rows(result))
    elif args.command == "shadows":
        from engine.bench.shadows import SHADOW_COLUMNS, run_shadows, shadow_rows

        result = run_shadows(args.size, args.blocks, scene_build(args), args.moving)
        print_table(SHADOW_COLUMNS, shadow_rows(result))
    elif args.command == "pass":
        from engine.bench.passes import pass_names, pass_rows, run_pass_cost

        names = pass_names()
        if args.name not in names:
            choices = ", ".join(map(repr, names))
            parser.error(f"argument name: invalid choice: {args.name!r} (choose from {choices})")
        result = run_pass_cost(args.size, args.name, args.pairs, scene_build(args), args.moving)
        print_table(("metric", "value"), pass_rows(result))
    elif args.command == "crowd":
        from engine.bench.crowd import crowd_rows, run_crowd_cost

        result = run_crowd_cost(
            args.size, args.characters, args.pairs, args.model, scene_build(args)
        )
        print_table(("metric", "value"), crowd_rows(result))
    elif args.command == "particles":
        from engine.bench.particle_frames import particle_rows, run_particle_cost

        result = run_particle_cost(args.size, args.count, args.pairs, scene_build(args))
        print_table(("metric", "value"), particle_rows(result))
    elif args.command == "soak":
        if args.warmup % SOAK_CYCLE or args.frames < args.warmup + SOAK_CYCLE:
            parser.error(
                f"argument --warmup: whole cycles of {SOAK_CYCLE} frames, at least one cycle "
                "before --frames"
            )
        from engine.bench.soak import run_soak, soak_rows

        result = run_soak(args.frames, args.warmup)
        print_table(("metric", "start", "end"), soak_rows(result))
    elif args.command == "quality":
        from engine.bench.quality import QUALITY_COLUMNS, quality_rows, run_quality

        scale = args.render_scale if isinstance(args.render_scale, float) else 1.0
        result = run_quality(args.size, args.blocks, scene_build(args), scale)
        print_table(QUALITY_COLUMNS, quality_rows(result))
    elif args.command == "compare":
        from engine.bench.compare import compare_files, compare_rows

        for path in (args.first, args.second):
            if not path.is_file():
                parser.error(f"argument {path}: no such file")
        result = compare_files(args.first, args.second)
        print_table(("metric", "value"), compare_rows(result))
    elif args.command == "startup":
        from engine.bench.startup import run_startup, startup_rows

        result = run_startup(args.runs, args.ursina_venv, not args.no_ursina)
        print_table(("wall to first frame", "median s"), startup_rows(result))
    else:
        from engine.bench.tick_modules import TickModuleError, load_tick_module
        from engine.bench.ticks import TICK_COLUMNS, run_ticks, tick_footer, tick_table

        if args.only_module and not args.module:
            parser.error("argument --only-module: needs a --module")
        names: list[str] = []
        for spec in args.module:
            try:
                names += load_tick_module(spec)
            except TickModuleError as exc:
                parser.error(f"argument --module: {exc}")
        result = run_ticks(args.counts, args.repeats, names if args.only_module else None)
        print_table(TICK_COLUMNS, tick_table(result))
        print(tick_footer())
    if args.json:
        write_json(args.json, result)
    return 1 if args.command == "soak" and not result["flat"] else 0


if __name__ == "__main__":
    sys.exit(run_cli(main, "bench"))
