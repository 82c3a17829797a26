"""Where the shipped shaders and assets live, found the same way from a clone and from an
installed wheel (not to be confused with engine.assets.paths, which checks the references
inside an asset)."""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_INSTALLED = _PACKAGE / "_data"
_CLONE = _PACKAGE.parent


def _data_dir(name: str) -> Path:
    installed = _INSTALLED / name
    return installed if installed.is_dir() else _CLONE / name


SHADER_DIR: Path = _data_dir("shaders")
ASSET_DIR: Path = _data_dir("assets")
