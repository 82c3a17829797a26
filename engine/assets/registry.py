"""Which loaded objects came from which file, so a changed file can be loaded again into them.

Every loader that reads a file a game may edit while it runs (images, models, fonts) calls
:func:`track` with what it made and how to make it again. The registry holds the objects
weakly: it keeps nothing alive, and an asset the game dropped is never reloaded. A reload
(:func:`reload_file`) loads the file once more the same way and copies the new object's
fields into each old one *in place*, so every material, component and font provider that
holds the old object sees the new data without being told; the caller (engine.reload)
then tells the world what it must rebuild.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import weakref
from collections.abc import Callable
from pathlib import Path
from typing import Any

log = logging.getLogger("engine.assets")

_MIN_PRUNE = 256


@dataclasses.dataclass(slots=True)
class _Entry:
    ref: weakref.ref
    load: Callable[[], Any]
    mtime: tuple[int, int] | None  # the file's (mtime_ns, size) when it was read


_entries: dict[Path, list[_Entry]] = {}
_prune_at = _MIN_PRUNE


def file_stamp(path: Path) -> tuple[int, int] | None:
    """(mtime in ns, size) of ``path``, or None when it is not there: what tells a file
    changed (the size too, as some file systems keep times to a second or a few ms)."""
    try:
        stat = os.stat(path)
    except OSError:
        return None
    return stat.st_mtime_ns, stat.st_size


def _key(path: str | Path) -> Path:
    return Path(os.path.abspath(path))


def track(path: str | Path, obj: Any, load: Callable[[], Any]) -> None:
    """Note that ``obj`` was loaded from ``path`` and that ``load()`` makes it again; the
    stamp is the file's now, so a change made after loading is seen as one."""
    global _prune_at
    key = _key(path)
    _entries.setdefault(key, []).append(_Entry(weakref.ref(obj), load, file_stamp(key)))
    if sum(len(e) for e in _entries.values()) > _prune_at:
        _prune()
        _prune_at = max(_MIN_PRUNE, 2 * sum(len(e) for e in _entries.values()))


def _prune() -> None:
    for key in list(_entries):
        alive = [e for e in _entries[key] if e.ref() is not None]
        if alive:
            _entries[key] = alive
        else:
            del _entries[key]


def tracked_files() -> dict[Path, tuple[int, int] | None]:
    """Every file a live asset came from, with its stamp when first read."""
    _prune()
    return {key: entries[0].mtime for key, entries in _entries.items()}


def loaded_from(path: str | Path) -> list[Any]:
    """The live objects loaded from ``path``."""
    found = (e.ref() for e in _entries.get(_key(path), ()))
    return [obj for obj in found if obj is not None]


def reload_file(path: str | Path) -> list[tuple[Any, Any]]:
    """Load ``path`` again for each live object made from it, and copy the new object's
    fields into the old one. Returns (old object, a shallow copy of it as it was) pairs, for
    the caller to find what held the old parts. Raises what the loader raises (the objects
    are then left as they were), e.g. an AssetError for a file half-written or removed."""
    key = _key(path)
    alive = [(e, e.ref()) for e in _entries.get(key, ())]
    alive = [(e, obj) for e, obj in alive if obj is not None]
    fresh = [e.load() for e, _ in alive]  # all loaded before any is changed
    result = []
    for (_, obj), new in zip(alive, fresh, strict=True):
        result.append((obj, _shallow_copy(obj)))
        replace_in_place(obj, new)
    stamp = file_stamp(key)
    _entries[key] = [_Entry(e.ref, e.load, stamp) for e, _ in alive]
    return result


def _shallow_copy(obj: Any) -> Any:
    copy = object.__new__(type(obj))
    replace_in_place(copy, obj)
    return copy


def replace_in_place(old: Any, new: Any) -> None:
    """Give ``old`` every field of ``new`` (both the same dataclass)."""
    for field in dataclasses.fields(old):
        object.__setattr__(old, field.name, getattr(new, field.name))
