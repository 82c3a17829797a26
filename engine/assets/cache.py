"""A disk cache for generated assets: numpy arrays keyed by what made them.

Procedural textures, terrain and sky maps are deterministic, so a warm start reads them back
instead of generating them again. The key hashes the caller's parameters and the source files
of the generator modules, so editing a generator invalidates its entries by itself.
A broken or unreadable entry is rebuilt; a cache that cannot be written is only logged.
"""

from __future__ import annotations

import hashlib
import logging
import os
import tempfile
import zipfile
from collections.abc import Callable, Iterable
from pathlib import Path
from types import ModuleType

import numpy as np

from engine.assets.mesh import ImageData

log = logging.getLogger("engine.cache")
Arrays = dict[str, np.ndarray]


def cache_dir() -> Path:
    """``$NATURA_CACHE_DIR``, else ``$XDG_CACHE_HOME/natura``, else ``~/.cache/natura``."""
    explicit = os.environ.get("NATURA_CACHE_DIR")
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "natura"


def _fingerprint(modules: Iterable[ModuleType]) -> str:
    digest = hashlib.sha1()
    for module in modules:
        source = getattr(module, "__file__", None)
        digest.update(Path(source).read_bytes() if source else module.__name__.encode())
    return digest.hexdigest()


def cache_path(name: str, params: object, sources: Iterable[ModuleType] = ()) -> Path:
    """Where the entry for ``name`` made with ``params`` by ``sources`` lives."""
    key = hashlib.sha1(repr(params).encode() + _fingerprint(sources).encode()).hexdigest()[:16]
    return cache_dir() / f"{name}-{key}.npz"


def _read(path: Path) -> Arrays | None:
    try:
        with np.load(path, allow_pickle=False) as data:
            return {name: data[name] for name in data.files}
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        return None


def _write(path: Path, arrays: Arrays) -> None:
    """Atomically: a temporary file renamed into place, so a reader never sees half."""
    tmp: str | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
        with os.fdopen(handle, "wb") as out:
            np.savez(out, **arrays)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        log.warning("cannot write the asset cache in %s: %s", path.parent, exc)
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)


def cached_arrays(
    name: str,
    params: object,
    build: Callable[[], Arrays],
    sources: Iterable[ModuleType] = (),
    valid: Callable[[Arrays], bool] | None = None,
    enabled: bool = True,
) -> Arrays:
    """``build()``'s arrays, read from the cache when an entry for the same inputs is there.

    ``valid`` checks an entry read back (shapes, dtypes); one that fails is rebuilt.
    """
    if not enabled:
        return build()
    path = cache_path(name, params, sources)
    arrays = _read(path) if path.is_file() else None
    if arrays is not None and (valid is None or valid(arrays)):
        return arrays
    arrays = build()
    _write(path, arrays)
    _prune(path, name)
    return arrays


def _prune(keep: Path, name: str) -> None:
    """Remove entries of the same name left by older parameters or generator code."""
    for stale in keep.parent.glob(f"{name}-*.npz"):
        if stale != keep and stale.stem[len(name) + 1 :].isalnum():
            stale.unlink(missing_ok=True)


def cached_image(
    name: str, build: Callable[[], ImageData], sources: Iterable[ModuleType] = ()
) -> ImageData:
    """A generated image, through the cache; its ``source`` names the cache entry's key."""
    made: list[ImageData] = []

    def arrays() -> Arrays:
        made.append(build())
        return {"pixels": made[-1].pixels}

    def valid(entry: Arrays) -> bool:
        pixels = entry.get("pixels")
        return pixels is not None and pixels.ndim == 3 and pixels.shape[2] == 4

    pixels = cached_arrays(name, (), arrays, sources, valid)["pixels"]
    return made[0] if made else ImageData(np.ascontiguousarray(pixels, np.uint8), f"<{name}>")
