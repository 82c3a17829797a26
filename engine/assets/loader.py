"""One entry point for model files, so callers need not know which format a path holds."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from engine.assets.collada import load_collada
from engine.assets.gltf import load_gltf
from engine.assets.mesh import Model
from engine.assets.obj import load_obj
from engine.errors import AssetError

_LOADERS: dict[str, Callable[[Path], Model]] = {
    ".obj": load_obj,
    ".gltf": load_gltf,
    ".glb": load_gltf,
    ".dae": load_collada,
}


def load_model(path: str | Path) -> Model:
    """Load a model by its extension (.obj, .gltf, .glb, .dae; case does not matter)."""
    path = Path(path)
    loader = _LOADERS.get(path.suffix.lower())
    if loader is None:
        known = ", ".join(sorted(_LOADERS))
        raise AssetError(path, f"unknown model format {path.suffix or '(none)'!r}; use {known}")
    if not path.is_file():
        raise AssetError(path, "model file not found")
    return loader(path)
