"""COLLADA files whose lights or cameras pycollada refuses, read without them.

Blender and assimp open a file whose ``<light>`` lacks ``technique_common`` (assimp's
cube_tristrips.dae); pycollada refuses the whole document. The engine draws no COLLADA
lights, cameras or physics, so when pycollada refuses a document that has them, it is read
again with them left out, and the load says so once.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any
from xml.etree import ElementTree

import collada

from engine.assets.lenient import LoadContext
from engine.errors import AssetError

# What the engine never draws from a COLLADA file, so a part of it pycollada refuses is left
# out rather than failing the model.
# Element -> what the warning calls it.
UNUSED = {
    "library_lights": "lights",
    "instance_light": "lights",
    "library_cameras": "cameras",
    "instance_camera": "cameras",
    "library_physics_materials": "physics",
    "library_physics_models": "physics",
    "library_physics_scenes": "physics",
    "instance_physics_scene": "physics",
    "library_force_fields": "force fields",
}


def without_unused(
    data: bytes, path: Path, context: LoadContext, refused: Exception, errors: tuple
) -> Any:
    """The document pycollada ``refused``, read again without what the engine never draws
    (lights, cameras, physics; Blender and assimp open files whose lights pycollada finds
    incomplete), with one warning; still refused, or with nothing to leave out, it is
    malformed."""
    try:
        root = ElementTree.fromstring(data)  # check_xml refused any DOCTYPE or entity
        left_out = _leave_out(root)
        if not left_out:
            raise AssetError(path, f"malformed COLLADA ({type(refused).__name__}: {refused})")
        if root.tag.startswith("{"):  # written back in COLLADA's namespace, unprefixed
            ElementTree.register_namespace("", root.tag[1:].partition("}")[0])
        doc = collada.Collada(io.BytesIO(ElementTree.tostring(root, encoding="utf-8")))
    except (*errors, ElementTree.ParseError) as exc:
        raise AssetError(path, f"malformed COLLADA ({type(exc).__name__}: {exc})") from exc
    context.note(
        f"its {' and '.join(sorted(left_out))} were left out ({refused}): the engine draws no "
        "COLLADA lights, cameras or physics"
    )
    return doc


def _leave_out(root: ElementTree.Element) -> set[str]:
    """Take the unused libraries and their instances out of ``root``; what was taken."""
    left_out = set()
    for parent in root.iter():
        for child in list(parent):
            name = UNUSED.get(child.tag.rsplit("}", 1)[-1])
            if name is not None:
                parent.remove(child)
                left_out.add(name)
    return left_out
