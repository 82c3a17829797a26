"""A disk cache for generated assets: numpy arrays keyed by what made them.

Procedural textures, terrain and sky maps are deterministic, so a warm start reads them back
instead of generating them again. The key hashes the caller's parameters and the source files
of the generator modules, so editing a generator invalidates its entries by itself.
A broken or unreadable entry is rebuilt; a cache that cannot be written is only logged.

An entry is one file: a magic line, a JSON table of (name, dtype, shape, offset) and the
arrays' raw bytes, 64-byte aligned. A warm start reads ~50 entries; as ``.npz`` (a zip of
``.npy`` members) each array cost a zip member lookup and a header parse, ~0.6 ms apiece and
0.14 s in all; here an entry is one read and a ``frombuffer`` per array.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import struct
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from types import ModuleType

import numpy as np

from engine.assets.mesh import ImageData, MeshData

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
    return cache_dir() / f"{name}-{key}{SUFFIX}"


SUFFIX = ".arrays"
_MAGIC = b"NATURA-ARRAYS-1\n"
_LENGTH = struct.Struct("<I")  # the JSON table's byte length, after the magic
_ALIGN = 64


def _aligned(offset: int) -> int:
    return -(-offset // _ALIGN) * _ALIGN


def _encode(arrays: Arrays) -> tuple[bytes, list[np.ndarray]]:
    """The entry's head (magic, table, padding) and its arrays in order, C-contiguous."""
    table, parts, offset = [], [], 0
    for name, array in arrays.items():
        part = np.asarray(array, order="C")  # ascontiguousarray would make a 0-d array 1-d
        if part.dtype.hasobject:
            raise ValueError(f"cannot cache object array {name!r}")
        table.append([name, part.dtype.str, list(part.shape), offset])
        parts.append(part)
        offset = _aligned(offset + part.nbytes)
    text = json.dumps(table).encode()
    head = _MAGIC + _LENGTH.pack(len(text)) + text
    return head + bytes(_aligned(len(head)) - len(head)), parts


def _decode(buffer: bytearray) -> Arrays:
    """The arrays of an entry read into ``buffer`` (writable views of it, as ``np.load`` gave
    writable arrays); ValueError when it is not a whole entry."""
    if not buffer.startswith(_MAGIC):
        raise ValueError("not an asset cache entry")
    start = len(_MAGIC) + _LENGTH.size
    (length,) = _LENGTH.unpack_from(buffer, len(_MAGIC))
    table = json.loads(bytes(buffer[start : start + length]))
    base = _aligned(start + length)
    arrays = {}
    for name, dtype_text, shape, offset in table:
        dtype = np.dtype(dtype_text)
        count = int(np.prod(shape, dtype=np.int64))
        if dtype.hasobject or base + offset + count * dtype.itemsize > len(buffer):
            raise ValueError(f"entry array {name!r} is broken")
        flat = np.frombuffer(buffer, dtype, count, base + offset)
        arrays[str(name)] = flat.reshape(tuple(shape))
    return arrays


def _read(path: Path) -> Arrays | None:
    try:
        with open(path, "rb") as handle:
            buffer = bytearray(os.fstat(handle.fileno()).st_size)
            if handle.readinto(buffer) != len(buffer):
                return None
        return _decode(buffer)
    except (OSError, KeyError, ValueError, TypeError, struct.error, UnicodeDecodeError):
        return None


def _write(path: Path, arrays: Arrays) -> None:
    """Atomically: a temporary file renamed into place, so a reader never sees half."""
    tmp: str | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
        head, parts = _encode(arrays)
        with os.fdopen(handle, "wb") as out:
            out.write(head)
            for part in parts:
                out.write(part.data)
                out.write(bytes(_aligned(part.nbytes) - part.nbytes))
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
    """Remove entries of the same name left by older parameters or generator code, and by the
    cache's former ``.npz`` format."""
    for suffix in (SUFFIX, ".npz"):
        for stale in keep.parent.glob(f"{name}-*{suffix}"):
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


MESH_ARRAYS = ("positions", "normals", "uvs", "indices", "joints", "weights")


def mesh_arrays(mesh: MeshData, prefix: str) -> Arrays:
    """A mesh as a cache entry's arrays named ``prefix.FIELD`` (its name as ``prefix.name``),
    for generators that cache meshes beside other arrays; ``mesh_from_arrays`` reads it."""
    arrays = {f"{prefix}.name": np.array(mesh.name)}
    for field in MESH_ARRAYS:
        value = getattr(mesh, field)
        if value is not None:
            arrays[f"{prefix}.{field}"] = value
    return arrays


def mesh_from_arrays(arrays: Arrays, prefix: str) -> MeshData:
    """The mesh ``mesh_arrays(mesh, prefix)`` wrote."""
    skin = {f: arrays[f"{prefix}.{f}"] for f in MESH_ARRAYS[4:] if f"{prefix}.{f}" in arrays}
    return MeshData(
        *(arrays[f"{prefix}.{f}"] for f in MESH_ARRAYS[:4]),
        name=str(arrays[f"{prefix}.name"]),
        **skin,
    )
