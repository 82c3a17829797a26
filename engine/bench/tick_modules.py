"""A user's own tick benchmarks: ``python -m engine.bench ticks --module PATH_OR_MODULE``.

The module is imported before the table is run, so the benchmarks it registers with
``engine.bench.ticks.register_tick_benchmark`` become rows beside the engine's
(``--only-module``: instead of them). PATH_OR_MODULE is a ``.py`` file (its folder goes on
``sys.path`` first, so it can import its neighbours) or a dotted module name importable from
where the command runs.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

from engine.bench.ticks import TICK_MODULES, tick_benchmarks


class TickModuleError(ValueError):
    """The module named could not be loaded, or registered no tick benchmark."""


def _import(spec: str) -> ModuleType:
    path = Path(spec)
    if spec.endswith(".py") or path.is_file():
        if not path.is_file():
            raise TickModuleError(f"{spec}: no such file")
        path = path.resolve()
        folder = str(path.parent)
        if folder not in sys.path:
            sys.path.insert(0, folder)
        name = f"tick_bench_{path.stem}"
        found = importlib.util.spec_from_file_location(name, path)
        if found is None or found.loader is None:
            raise TickModuleError(f"{spec}: not a Python module")
        module = importlib.util.module_from_spec(found)
        sys.modules[name] = module
        try:
            found.loader.exec_module(module)
        except BaseException:
            sys.modules.pop(name, None)
            raise
        return module
    return importlib.import_module(spec)


def load_tick_module(spec: str) -> list[str]:
    """Import ``spec`` (a path or a module name) and return the names of the tick
    benchmarks it registered. Raises TickModuleError, naming the module and what went
    wrong, where it cannot be imported or registers none."""
    tick_benchmarks()  # the engine's rows first, so a user's row cannot take one's name
    try:
        module = _import(spec)
    except TickModuleError:
        raise
    except Exception as exc:  # a missing module, or one that fails as it is imported
        raise TickModuleError(f"cannot import {spec!r}: {type(exc).__name__}: {exc}") from exc
    names = [name for name, source in TICK_MODULES.items() if source == module.__name__]
    if not names:
        raise TickModuleError(
            f"{spec!r} registers no tick benchmark: decorate a function "
            "fn(count, repeats) with engine.bench.ticks.register_tick_benchmark(name)"
        )
    return names
