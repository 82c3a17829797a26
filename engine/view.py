"""The old name of the model viewer, kept for one release: ``python -m engine.view`` still
runs :mod:`engine.viewer` (saying so on stderr), and its names still import from here,
warning once. "view" meant four things; the command is the viewer now."""

import sys

from engine.deprecation import moved

__getattr__ = moved(
    __name__,
    {
        name: f"engine.viewer:{name}"
        for name in ("FIT_MARGIN", "build_view_scene", "clip_bounds", "framing_distance", "main")
    },
)

if __name__ == "__main__":
    from engine.cli import run_cli
    from engine.viewer import main

    print("python -m engine.view is now python -m engine.viewer", file=sys.stderr)
    sys.exit(run_cli(main, "view"))
