"""``python -m engine.terrain.bench``: time terrain generation at a few resolutions.

For each size N (vertices along a side) it times, as medians over the repeats: the heights
alone (:meth:`HeightGenerator.grid`, the seed's default octaves), a whole Terrain (heights
with their apron and normals, :func:`terrain_from_function`), and splitting it into chunk
meshes (:func:`build_chunks`). Deterministic for the seed, so numbers from two commits compare.
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from engine.cli import CliParser, int_list, positive_int, run_cli
from engine.terrain.build import terrain_from_function
from engine.terrain.chunks import build_chunks
from engine.terrain.generator import HeightGenerator
from engine.terrain.grid import axis

DEFAULT_SIZES = (256, 1024)
LAND = 400.0  # metres along a side


def _median_ms(work: Callable[[], object], repeats: int) -> float:
    work()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times)


def run(sizes: Sequence[int], repeats: int, seed: int = 0) -> list[dict]:
    """One row per size: milliseconds for heights, the whole terrain, and its chunks."""
    generator = HeightGenerator(seed=seed, amplitude=14.6, scale=3.0)
    rows = []
    for n in sizes:
        xs = axis(-LAND / 2, LAND, n)
        terrain = terrain_from_function(generator.grid, n, LAND, (-LAND / 2, -LAND / 2))
        rows.append(
            {
                "size": n,
                "heights_ms": _median_ms(lambda xs=xs: generator.grid(xs, xs), repeats),
                "terrain_ms": _median_ms(
                    lambda n=n: terrain_from_function(
                        generator.grid, n, LAND, (-LAND / 2, -LAND / 2)
                    ),
                    repeats,
                ),
                "chunks_ms": _median_ms(lambda t=terrain: build_chunks(t), repeats),
                "chunks": len(build_chunks(terrain)),
                "repeats": repeats,
            }
        )
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    parser = CliParser(prog="python -m engine.terrain.bench", description=__doc__)
    parser.add_argument(
        "--sizes",
        type=int_list,
        default=list(DEFAULT_SIZES),
        metavar="N,N,...",
        help="vertices along a side, comma-separated (256,1024)",
    )
    parser.add_argument("--repeats", type=positive_int, default=5, metavar="R", help="(5)")
    parser.add_argument("--json", type=Path, metavar="PATH", help="also write the rows here")
    args = parser.parse_args(argv)
    for n in args.sizes:
        if n < 2:
            parser.error(f"sizes must be at least 2, got {n}")
    rows = run(args.sizes, args.repeats)
    from engine.bench.core import print_table, write_json

    header = ("size", "heights ms", "terrain ms", "chunks ms", "chunks")
    cells = [
        (
            f"{r['size']}x{r['size']}",
            f"{r['heights_ms']:.1f}",
            f"{r['terrain_ms']:.1f}",
            f"{r['chunks_ms']:.1f}",
            str(r["chunks"]),
        )
        for r in rows
    ]
    print_table(header, cells)
    print("median ms over the repeats; terrain = heights with their apron + normals")
    if args.json:
        write_json(args.json, rows)
    return 0


if __name__ == "__main__":
    sys.exit(run_cli(main, "terrain.bench"))
