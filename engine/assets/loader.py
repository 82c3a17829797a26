"""One entry point for model files, so callers need not know which format a path holds."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

from engine.assets import registry
from engine.assets.image import load_image
from engine.assets.lenient import LoadContext
from engine.assets.mesh import ImageData, Material, Model
from engine.errors import AssetError

# (module, function) per extension, imported on first use: pygltflib and pycollada take
# ~0.1 s to import, which a program that loads no such file should not pay at start-up.
_READERS: dict[str, tuple[str, str]] = {
    ".obj": ("engine.assets.obj", "read_obj"),
    ".gltf": ("engine.assets.gltf", "read_gltf"),
    ".glb": ("engine.assets.gltf", "read_gltf"),
    ".dae": ("engine.assets.collada", "read_collada"),
}
_WHITE = (1.0, 1.0, 1.0)


def load_model(
    path: str | Path,
    texture: str | Path | ImageData | None = None,
    *,
    strict: bool = False,
    missing_texture: ImageData | None = None,
) -> Model:
    """Load a model by its extension (.obj, .gltf, .glb, .dae; case does not matter).

    ``texture`` (an image file or an ImageData) is given to every part that has none, e.g.
    an OBJ shipped without its MTL; it also stands in for texture files the model names that
    are missing, unless ``missing_texture`` is given for that. Lenient by default, as other
    tools are: a missing MTL file, material or texture loads with a default material or a
    magenta-and-black placeholder, and one warning (logger ``engine.assets``) names the file
    and what was missing, as it does parts that would draw plain white (no texture, white
    material). ``strict=True`` refuses all of that with an AssetError instead. Broken data,
    paths out of the model's folder and sizes over the limits are errors either way.
    """
    path = Path(path)
    where = _READERS.get(path.suffix.lower())
    if where is None:
        known = ", ".join(sorted(_READERS))
        raise AssetError(path, f"unknown model format {path.suffix or '(none)'!r}; use {known}")
    if not path.is_file():
        raise AssetError(path, "model file not found")
    image = texture if isinstance(texture, ImageData) or texture is None else load_image(texture)
    context = LoadContext(path, strict, missing_texture or image)
    reader: Callable[[Path, LoadContext], Model] = getattr(
        importlib.import_module(where[0]), where[1]
    )
    model = reader(path, context)
    if image is not None:
        _give_texture(model, image)
    else:
        _note_plain_white(model, context)
    model = context.finish(model)
    registry.track(
        path,
        model,
        lambda: load_model(path, texture, strict=strict, missing_texture=missing_texture),
    )
    return model


def _give_texture(model: Model, image: ImageData) -> None:
    """Every untextured part gets ``image``; parts that shared a material still share one."""
    textured: dict[int, Material] = {}
    for part in model.parts:
        material = part.material
        if material.texture is None:
            if id(material) not in textured:
                textured[id(material)] = replace(material, texture=image)
            part.material = textured[id(material)]


def _note_plain_white(model: Model, context: LoadContext) -> None:
    """A part with no texture and a white material draws as a white silhouette: usually an
    asset whose material or texture went missing, so the warning says how to give one."""
    white = [
        part.material.name
        for part in model.parts
        if part.material.texture is None and tuple(part.material.base_color[:3]) == _WHITE
    ]
    if white:
        names = ", ".join(sorted(set(white)))
        context.note(
            f"{len(white)} of {len(model.parts)} part(s) have no texture and a white "
            f"material ({names}), so they draw plain white; load_model(..., texture=IMAGE) "
            "gives them one"
        )
