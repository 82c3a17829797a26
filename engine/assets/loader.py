"""One entry point for model files, so callers need not know which format a path holds."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from engine.assets.collada import load_collada
from engine.assets.gltf import load_gltf
from engine.assets.mesh import ImageData, Model
from engine.assets.obj import load_obj
from engine.errors import AssetError

_LOADERS: dict[str, Callable[[Path], Model]] = {
    ".obj": load_obj,
    ".gltf": load_gltf,
    ".glb": load_gltf,
    ".dae": load_collada,
}
# Formats that name texture files beside the model, which may have gone missing.
_TEXTURE_FILES = {".obj", ".dae"}


def load_model(path: str | Path, missing_texture: ImageData | None = None) -> Model:
    """Load a model by its extension (.obj, .gltf, .glb, .dae; case does not matter).
    ``missing_texture`` stands in for texture files an OBJ or COLLADA model names that are
    not there (by default they are an error naming the file)."""
    path = Path(path)
    loader = _LOADERS.get(path.suffix.lower())
    if loader is None:
        known = ", ".join(sorted(_LOADERS))
        raise AssetError(path, f"unknown model format {path.suffix or '(none)'!r}; use {known}")
    if not path.is_file():
        raise AssetError(path, "model file not found")
    if missing_texture is not None and path.suffix.lower() in _TEXTURE_FILES:
        return loader(path, missing_texture)
    return loader(path)
