"""The math and World rules of issue 27, held by scanning the source: no esper private name
anywhere, each quaternion/matrix conversion defined once (in engine/math), and engine.math
standing on numpy alone, so importing it can close no import cycle."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MATH = ROOT / "engine" / "math"
# The conversions that had two or three copies: matrix -> quaternion, quaternion -> matrix,
# TRS -> matrix, matrix -> TRS, axis-angle -> quaternion.
CONVERSION = re.compile(
    r"^_?(decompose|compose_matrices|(quat|quaternion)_(from|of)_(rotation|matrix)"
    r"|(quat|quaternion)_(to_)?matrix|(rotation_)?matrix_from_(quat|quaternion)"
    r"|axis_angle_quat|quat_from_axis_angle|quat)$"
)


def _sources(*folders: str) -> list[Path]:
    return sorted(p for folder in folders for p in (ROOT / folder).rglob("*.py"))


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def test_the_scan_sees_the_tree() -> None:
    names = {p.relative_to(ROOT).as_posix() for p in _sources("engine", "game", "tests")}
    assert {"engine/world.py", "engine/math/quaternions.py", "game/character/gait.py"} <= names


def test_no_module_uses_an_esper_private_name() -> None:
    found = []
    for path in _sources("engine", "game", "tests"):
        for node in ast.walk(_tree(path)):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id == "esper"
                and node.attr.startswith("_")
            ):
                found.append(f"{path.relative_to(ROOT)}:{node.lineno} esper.{node.attr}")
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("esper"):
                found += [
                    f"{path.relative_to(ROOT)}:{node.lineno} from esper import {a.name}"
                    for a in node.names
                    if a.name.startswith("_")
                ]
    assert not found, found


def test_rotation_conversions_are_defined_only_in_engine_math() -> None:
    found = []
    for path in _sources("engine", "game"):
        if MATH in path.parents:
            continue
        for node in _tree(path).body:  # module level: a method may wrap one (Rig._decompose)
            if isinstance(node, ast.FunctionDef) and CONVERSION.match(node.name):
                found.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name}")
    assert not found, f"define these in engine/math and import them: {found}"


def test_engine_math_defines_each_conversion_once() -> None:
    defined: dict[str, list[str]] = {}
    for path in _sources("engine/math"):
        for node in _tree(path).body:
            if isinstance(node, ast.FunctionDef) and CONVERSION.match(node.name):
                defined.setdefault(node.name, []).append(path.name)
    assert {"quat_from_matrix", "quat_to_matrix", "decompose", "compose_matrices"} <= set(defined)
    assert all(len(where) == 1 for where in defined.values()), defined


def test_engine_math_imports_only_numpy_and_itself() -> None:
    """So ``compose_matrices`` (which animation.skeleton and the transform store both use)
    can never again close a cycle back through engine.components."""
    found = []
    for path in _sources("engine/math"):
        for node in ast.walk(_tree(path)):
            if isinstance(node, ast.Import):
                modules = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level:
                modules = [node.module or ""]
            else:
                continue
            found += [
                f"{path.name}: {m}"
                for m in modules
                if m.split(".")[0] not in {"numpy", "math", "collections", "__future__"}
                and not m.startswith("engine.math")
            ]
    assert not found, found
