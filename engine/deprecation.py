"""Old names kept for one release after a rename: each still works, and warns once (a
DeprecationWarning naming the new home), so a user's script keeps running while it moves.

A module whose names moved or were renamed sets
``__getattr__ = moved(__name__, {"Old": "new.module:New"})``: the old name then gives the new
object itself, so ``isinstance`` and ``app.get_system(Old)`` keep matching.
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable

_warned: set[str] = set()


def warn_once(old: str, new: str) -> None:
    """One DeprecationWarning the first time ``old`` is used: use ``new`` instead."""
    if old in _warned:
        return
    _warned.add(old)
    warnings.warn(
        f"{old} is deprecated and goes in the next release; use {new}",
        DeprecationWarning,
        stacklevel=3,
    )


def moved(module: str, names: dict[str, str]) -> Callable[[str], object]:
    """A module ``__getattr__`` that answers each old name of ``names`` with what its
    ``"package.module:Name"`` now is, warning once; other names raise AttributeError."""

    def __getattr__(name: str) -> object:
        target = names.get(name)
        if target is None:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        new_module, _, new_name = target.partition(":")
        warn_once(f"{module}.{name}", f"{new_module}.{new_name}")
        return getattr(importlib.import_module(new_module), new_name)

    return __getattr__
