"""Writing files so that nothing half-written is ever left behind.

Everything the engine and the demo save (screenshots, recorded frames, stats, benchmark
results) goes through :func:`write_atomically`: the bytes go to a temporary file in the same
folder, which is renamed over the target only once complete (``os.replace``, atomic on one
file system). An exception, a full disk or a killed process mid-write leaves the old file (or
none), never a truncated PNG or JSON that a later run chokes on. (No fsync: surviving a power
cut is not worth a disk flush per recorded frame.)
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO


def write_atomically(path: str | Path, write: Callable[[BinaryIO], object]) -> Path:
    """Call ``write(file)`` on a temporary file beside ``path``, then rename it to ``path``
    (its folder made if missing); on any error the temporary file is removed and the error
    raised, ``path`` untouched. Returns ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as out:
            write(out)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


def write_bytes_atomically(path: str | Path, data: bytes) -> Path:
    """``path.write_bytes(data)``, atomically."""
    return write_atomically(path, lambda out: out.write(data))


def write_text_atomically(path: str | Path, text: str, encoding: str = "utf-8") -> Path:
    """``path.write_text(text)``, atomically (``\\n`` line ends on every platform)."""
    return write_bytes_atomically(path, text.encode(encoding))
