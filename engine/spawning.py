"""``spawn``: a thing in the world in one line, for the common case of a Transform and a
MeshRenderer.

::

    tree = ng.spawn(world, model="tree.obj", texture="bark.png", position=(3, 0, -4), scale=1.2)
    rock = ng.spawn(world, model=box(1, 1, 1), rotation=30)  # a MeshData, turned 30 degrees
    lamp = ng.spawn(world, model=lamp_model, position=(0, 2, 0), parent=post)

It is the same ECS underneath: the entity it returns has a Transform and a MeshRenderer (and
any ``components`` given), and is moved, changed or deleted like any other. Models loaded from
a path, and MeshData wrapped into models, are kept per world and per (model, texture), so a
hundred trees spawned from one file share one Model and draw in one instanced call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from engine.assets.mesh import ImageData, Material, MeshData, Model
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.math.matrices import quat_from_axis_angle, quat_multiply
from engine.world import World

ModelLike = str | Path | Model | MeshData
TextureLike = str | Path | ImageData


@dataclass(slots=True)
class SpawnedModels:
    """Resource: the Models ``spawn`` made from paths and meshes in this world, by what they
    were made from, so spawning the same thing again shares them."""

    models: dict[tuple, tuple[object, Model]] = field(default_factory=dict)


def spawn(
    world: World,
    model: ModelLike,
    *components: Any,
    texture: TextureLike | None = None,
    position: tuple[float, float, float] | np.ndarray = (0.0, 0.0, 0.0),
    rotation: float | tuple[float, ...] | np.ndarray = (0.0, 0.0, 0.0, 1.0),
    scale: float | tuple[float, float, float] | np.ndarray = 1.0,
    parent: int | None = None,
    cast_shadows: bool = True,
) -> int:
    """A new entity drawing ``model`` where the arguments place it; returns the entity.

    ``model``: a model file (OBJ, glTF, COLLADA; loaded once per world), a Model, or a MeshData
    (wrapped once per world). ``texture`` (an image file or ImageData) is given to the parts
    that have none. ``rotation``: a quaternion (x, y, z, w), Euler degrees (x, y, z), turned in
    Unity's order (about Z, then X, then Y), or one number, degrees about Y (a tree's turn).
    ``scale``: one number or (x, y, z). ``parent``: an entity this one moves with.
    ``components``: more components for the entity (an OnTerrain, a script's own).
    """
    renderer = MeshRenderer(_model(world, model, texture), cast_shadows=cast_shadows)
    transform = Transform(
        position=position, rotation=_quaternion(rotation), scale=scale, parent=parent
    )
    return world.create_entity(transform, renderer, *components)


def _quaternion(rotation: float | tuple[float, ...] | np.ndarray) -> np.ndarray:
    values = np.asarray(rotation, dtype=np.float64).reshape(-1)
    if not np.isfinite(values).all():
        raise ValueError(f"rotation must be finite, got {rotation!r}")
    if values.size == 1:
        return quat_from_axis_angle((0.0, 1.0, 0.0), float(values[0]))
    if values.size == 3:
        x, y, z = (float(v) for v in values)
        about_y = quat_from_axis_angle((0.0, 1.0, 0.0), y)
        about_x = quat_from_axis_angle((1.0, 0.0, 0.0), x)
        about_z = quat_from_axis_angle((0.0, 0.0, 1.0), z)
        return quat_multiply(quat_multiply(about_y, about_x), about_z)
    if values.size == 4:
        length = math.sqrt(float(values @ values))
        if length == 0:
            raise ValueError("a rotation quaternion cannot be all zeros")
        return (values / length).astype(np.float32)
    raise ValueError(
        f"rotation must be degrees about Y, Euler degrees (x, y, z) or a quaternion "
        f"(x, y, z, w), got {rotation!r}"
    )


def _model(world: World, model: ModelLike, texture: TextureLike | None) -> Model:
    if isinstance(model, Model) and texture is None:
        return model
    if not isinstance(model, (str, Path, Model, MeshData)):
        raise TypeError(
            f"spawn draws a model file path, a Model or a MeshData, got {type(model).__name__}"
        )
    cache = world.try_resource(SpawnedModels)
    if cache is None:
        cache = SpawnedModels()
        world.set_resource(cache)
    source = str(Path(model).resolve()) if isinstance(model, (str, Path)) else id(model)
    tex_key = str(Path(texture).resolve()) if isinstance(texture, (str, Path)) else id(texture)
    key = (source, tex_key)
    found = cache.models.get(key)
    if found is not None:
        return found[1]
    image = _image(texture)
    if isinstance(model, (str, Path)):
        from engine.assets.loader import load_model

        made = load_model(model, texture=image)
    elif isinstance(model, MeshData):
        made = Model.single(model, Material(texture=image))
    else:
        made = _textured(model, image)
    # The key object is held with the model: an id() is only unique while its object lives.
    cache.models[key] = ((model, texture), made)
    return made


def _image(texture: TextureLike | None) -> ImageData | None:
    if texture is None or isinstance(texture, ImageData):
        return texture
    if isinstance(texture, (str, Path)):
        from engine.assets.image import load_image

        return load_image(texture)
    raise TypeError(f"texture must be an image path or an ImageData, got {type(texture).__name__}")


def _textured(model: Model, image: ImageData | None) -> Model:
    """A copy of ``model`` whose untextured parts show ``image`` (the original untouched)."""
    if image is None:
        return model
    materials: dict[int, Material] = {}
    parts = []
    for part in model.parts:
        material = part.material
        if material.texture is None:
            if id(material) not in materials:
                materials[id(material)] = replace(material, texture=image)
            material = materials[id(material)]
        parts.append(replace(part, material=material))
    return replace(model, parts=parts)
