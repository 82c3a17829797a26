"""The line DESIGN.md draws: components and systems never touch moderngl or pyglet."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = ("moderngl", "pyglet", "glcontext")


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module.split(".")[0])
    return names


def test_simulation_modules_do_not_import_gl_or_window():
    for folder in ("components", "systems"):
        for path in (ROOT / "engine" / folder).rglob("*.py"):
            assert not _imports(path) & set(FORBIDDEN), f"{path} imports GL/window code"


def test_importing_systems_loads_no_gl_module():
    code = (
        "import sys, engine.components, engine.systems.render, engine.systems.camera, "
        "engine.systems.transform, engine.testing\n"
        f"bad = [m for m in {FORBIDDEN!r} if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
