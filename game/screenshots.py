"""python -m game.screenshots [DIR]: the README's pictures of the demo, rendered headless.

The demo as it starts (the player on the path, the campfire, the interface without its help
panel) at dawn, noon, dusk and midnight, each after a few frames so the fire has grown and
the shadows settled. ``make screenshots`` runs it into ``docs/``.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from engine.app import App
from engine.cli import CliParser, parse_size, positive_int, run_cli
from engine.systems.daynight import set_time
from game.interface import add_interface
from game.scene import build_scene

HOURS = (6.0, 12.0, 18.0, 0.0)
DEFAULT_DIR = Path("docs")
SETTLE_FRAMES = 45


def shoot(out: Path, size: tuple[int, int], frames: int, seed: int = 0) -> list[Path]:
    """One PNG per hour of HOURS, named ``demo-HH.png``; their paths."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for hours in HOURS:
        app = App(size=size, headless=True)
        try:
            build_scene(app, seed=seed)
            add_interface(app, seed=seed, help_seconds=0)
            set_time(app.world, hours)
            app.run(frames)
            written.append(app.screenshot(out / f"demo-{int(hours):02d}.png"))
        finally:
            app.close()
    return written


def main(argv: Sequence[str] | None = None) -> int:
    parser = CliParser(prog="python -m game.screenshots", description=__doc__)
    parser.add_argument("out", type=Path, nargs="?", default=DEFAULT_DIR, help="(docs)")
    parser.add_argument("--size", type=parse_size, default=(960, 540), metavar="WxH")
    parser.add_argument("--frames", type=positive_int, default=SETTLE_FRAMES, metavar="N")
    args = parser.parse_args(argv)
    for path in shoot(args.out, args.size, args.frames):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(run_cli(main, "screenshots"))
