"""The lines the design card draws (its "One frame" and "Layout" sections; the README's "The
frame, and adding a system and its pass" says the same to users), checked so they stay:
components and systems never touch moderngl or pyglet; the render side never imports a
system; the frame's queue belongs to neither and imports no component or terrain module; no
engine modules import each other in a circle at import time; the engine never imports the
demo; every System lives in engine/systems; no module assigns another module's constant; and
uniform writes go only through passes/common."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = ("moderngl", "pyglet", "glcontext")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


ENGINE = {_module_name(p): p for p in (ROOT / "engine").rglob("*.py")}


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


def _type_checking(node: ast.AST) -> bool:
    test = node.test if isinstance(node, ast.If) else None
    return isinstance(test, ast.Name | ast.Attribute) and ast.unparse(test).endswith(
        "TYPE_CHECKING"
    )


def _import_time(body: list[ast.stmt]):
    """The import statements that run when the module is imported: its top level, and
    inside top-level if/try blocks, but not functions (lazy) or ``if TYPE_CHECKING``."""
    for node in body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        elif isinstance(node, ast.If) and not _type_checking(node):
            yield from _import_time(node.body)
            yield from _import_time(node.orelse)
        elif isinstance(node, ast.Try):
            for block in (node.body, node.orelse, node.finalbody, *(h.body for h in node.handlers)):
                yield from _import_time(block)


def _ancestors(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


def import_graph() -> dict[str, set[str]]:
    """Engine module -> the engine modules importing it runs first. Importing ``a.b.c`` runs
    ``a`` and ``a.b`` too, except the importer's own packages (already running); ``from p
    import x`` runs ``p`` even where ``x`` is a submodule."""
    graph = {}
    for name, path in ENGINE.items():
        own = set(_ancestors(name))
        targets = set()
        for node in _import_time(ast.parse(path.read_text()).body):
            if isinstance(node, ast.Import):
                targets.update(alias.name for alias in node.names)
            else:
                assert node.level == 0, f"{path}: the engine imports absolutely"
                targets.add(node.module)
                targets.update(f"{node.module}.{alias.name}" for alias in node.names)
        reached = set()
        for target in targets:
            reached.add(target)
            reached.update(a for a in _ancestors(target) if a not in own)
        graph[name] = {t for t in reached if t in ENGINE and t != name}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` as a path that ends where it starts, or None."""
    done: set[str] = set()
    path: list[str] = []
    on_path: set[str] = set()

    def visit(node: str) -> list[str] | None:
        path.append(node)
        on_path.add(node)
        for nxt in sorted(graph.get(node, ())):
            if nxt in on_path:
                return [*path[path.index(nxt) :], nxt]
            if nxt not in done and (found := visit(nxt)):
                return found
        on_path.discard(path.pop())
        done.add(node)
        return None

    for start in sorted(graph):
        if start not in done and (found := visit(start)):
            return found
    return None


def test_no_engine_modules_import_each_other_in_a_circle():
    graph = import_graph()
    assert find_cycle(graph) is None, " -> ".join(find_cycle(graph) or ())


def test_the_cycle_check_sees_cycles():
    graph = import_graph()
    assert "engine.frame.queue" in graph["engine.frame.builder"]  # a plain import
    assert "engine.components" in graph["engine.transform_store"]  # its package runs first
    assert "engine.sky" not in graph["engine.sky.cycle"]  # its own package is already running
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_the_engine_never_imports_the_demo():
    for path in ENGINE.values():
        assert not _imports_under(path, "game"), f"{path} imports the demo"


def test_the_frame_imports_no_component_or_terrain_module():
    # The queue is plain data: a component or a terrain module in it would carry live world
    # state into a frame that passes read after the world moved on.
    for path in (ROOT / "engine" / "frame").rglob("*.py"):
        runtime = set()
        for node in _import_time(ast.parse(path.read_text()).body):
            if isinstance(node, ast.Import):
                runtime.update(alias.name for alias in node.names)
            elif node.module:
                runtime.add(node.module)
        for banned in ("engine.components", "engine.terrain", "engine.systems"):
            bad = [m for m in runtime if m == banned or m.startswith(banned + ".")]
            assert not bad, f"{path} imports {bad}"


def _system_classes(path: Path) -> list[str]:
    return [
        node.name
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.ClassDef)
        and any(ast.unparse(b).split(".")[-1] in ("System", "ExtractionSystem") for b in node.bases)
    ]


def test_every_engine_system_lives_in_engine_systems():
    # engine/bench's scenes are scripts, like the demo's: their small systems stay with them.
    assert _system_classes(ROOT / "engine" / "systems" / "batches.py") == ["BatchSystem"]
    for path in (ROOT / "engine").rglob("*.py"):
        if path.is_relative_to(ROOT / "engine" / "systems"):
            continue
        if path.is_relative_to(ROOT / "engine" / "bench"):
            continue
        assert not _system_classes(path), f"{path} defines {_system_classes(path)}"


def _constants_assigned_from_outside(path: Path) -> list[str]:
    """``module.CONSTANT = ...`` (or ``+=``) where ``module`` is a name an import bound:
    another module's constant set from this one."""
    tree = ast.parse(path.read_text())
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported.update(alias.asname or alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            imported.update(alias.asname or alias.name for alias in node.names)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign | ast.AugAssign | ast.AnnAssign):
            for target in node.targets if isinstance(node, ast.Assign) else [node.target]:
                if not isinstance(target, ast.Attribute) or not target.attr.isupper():
                    continue
                root = target.value
                while isinstance(root, ast.Attribute):
                    root = root.value
                if isinstance(root, ast.Name) and root.id in imported:
                    found.append(f"{path}:{node.lineno}: {ast.unparse(target)}")
    return found


def test_no_module_sets_another_modules_constant(tmp_path):
    # Settings live in a resource systems read each frame (the design card's "Settings").
    sample = tmp_path / "sample.py"
    sample.write_text("import engine.quality as q\nfrom engine import quality\nq.LIMIT = 1\n"
                      "quality.OTHER += 2\nlocal = object()\nlocal.FINE = 3\n")  # fmt: skip
    assert [f.split(": ")[1] for f in _constants_assigned_from_outside(sample)] == [
        "q.LIMIT",
        "quality.OTHER",
    ]
    for folder in ("engine", "game", "examples"):
        for path in (ROOT / folder).rglob("*.py"):
            assert not _constants_assigned_from_outside(path)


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
        "import sys, engine.components, engine.systems.batches, engine.systems.camera, "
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


def test_no_file_holds_a_merge_conflict_marker():
    # A merge resolved in the code but not in the README once landed with its markers.
    suffixes = {".py", ".md", ".toml", ".glsl", ".vert", ".frag", ".txt"}
    folders = [ROOT / name for name in ("engine", "game", "tests", "examples", "shaders", "docs")]
    paths = [p for p in ROOT.iterdir() if p.is_file()]
    paths += [p for folder in folders if folder.is_dir() for p in folder.rglob("*")]
    found = []
    for path in (p for p in paths if p.suffix in suffixes):
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if line.startswith(("<<<<<<< ", ">>>>>>> ")) or line == "=======":
                found.append(f"{path.relative_to(ROOT)}:{number}")
    assert not found, found


def test_no_test_module_imports_another():
    # Shared helpers live in fixture modules (tests/helpers.py, gui_harness.py, gl_scene.py,
    # documents.py, fuzzing.py, conftest.py), so a test module can change without breaking
    # the others.
    found = []
    for path in (ROOT / "tests").glob("test_*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            found += [f"{path.name}: {n}" for n in names if n.startswith("tests.test_")]
    assert not found, found
