"""The lines DESIGN.md draws (components and systems never touch moderngl or pyglet; the
render side never imports a system; the frame's queue belongs to neither), and the one
uniform writes keep to (only through passes/common)."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = ("moderngl", "pyglet", "glcontext")


def _modules(path: Path) -> set[str]:
    """Every module ``path`` imports, by its full dotted name (lazy imports included)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def _imports(path: Path) -> set[str]:
    return {name.split(".")[0] for name in _modules(path)}


def _imports_under(path: Path, package: str) -> list[str]:
    return sorted(m for m in _modules(path) if m == package or m.startswith(package + "."))


def test_simulation_modules_do_not_import_gl_or_window():
    for folder in ("components", "systems"):
        for path in (ROOT / "engine" / folder).rglob("*.py"):
            assert not _imports(path) & set(FORBIDDEN), f"{path} imports GL/window code"


def test_render_code_imports_no_system():
    for path in (ROOT / "engine" / "render").rglob("*.py"):
        assert not _imports_under(path, "engine.systems"), f"{path} imports a system"


def test_systems_and_the_frame_queue_import_nothing_of_the_render_side():
    for folder in ("components", "systems", "frame"):
        for path in (ROOT / "engine" / folder).rglob("*.py"):
            assert not _imports_under(path, "engine.render"), f"{path} imports engine.render"
    for path in (ROOT / "engine" / "frame").rglob("*.py"):
        assert not _imports_under(path, "engine.systems"), f"{path} imports a system"


def test_the_import_checks_see_imports():
    render = ROOT / "engine" / "render" / "renderer.py"
    assert _imports_under(render, "engine.frame"), "the check no longer sees renderer's imports"
    system = ROOT / "engine" / "systems" / "water.py"
    assert _imports_under(system, "engine.frame")


def test_importing_systems_loads_no_gl_module():
    code = (
        "import sys, engine.components, engine.systems.render, engine.systems.camera, "
        "engine.systems.transform, engine.extraction, engine.frame.builder, engine.testing\n"
        f"bad = [m for m in {FORBIDDEN!r} if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def _uniform_writes(path: Path) -> list[int]:
    """Lines that write a uniform directly: ``x.value = ...``, or ``.write(...)`` on a
    program member (``program[...]`` or a ``member`` variable)."""
    lines = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Assign):
            if any(isinstance(t, ast.Attribute) and t.attr == "value" for t in node.targets):
                lines.append(node.lineno)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            receiver = node.func.value
            direct = isinstance(receiver, ast.Subscript) or (
                isinstance(receiver, ast.Name) and receiver.id == "member"
            )
            if node.func.attr == "write" and direct:
                lines.append(node.lineno)
    return lines


def test_uniforms_are_written_only_through_passes_common():
    # passes/common skips writing what a program holds, which is only right while every
    # uniform write goes through it.
    common = ROOT / "engine" / "render" / "passes" / "common.py"
    assert _uniform_writes(common), "the check no longer sees common.py's own writes"
    for path in (ROOT / "engine").rglob("*.py"):
        if path != common:
            assert not _uniform_writes(path), f"{path} writes uniforms past passes/common"
