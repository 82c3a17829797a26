"""``python -m game.character OUT.glb``: write the hiker as a binary glTF file."""

import sys

from engine.cli import run_cli
from game.character import main

if __name__ == "__main__":
    sys.exit(run_cli(main, "character"))
