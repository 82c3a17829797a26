"""``spawn``: a thing in the world in one line, for the common case of a Transform and a
MeshRenderer.

::

    tree = ng.spawn(world, model="tree.obj", texture="bark.png", position=(3, 0, -4), scale=1.2)
    rock = ng.spawn(world, model=box(1, 1, 1), rotation=ng.rotation(yaw=30))  # a MeshData
    lamp = ng.spawn(world, model=lamp_model, position=(0, 2, 0), parent=post)

It is the same ECS underneath: the entity it returns has a Transform and a MeshRenderer (and
any ``components`` given), and is moved, changed or deleted like any other. Models loaded from
a path, and MeshData wrapped into models, are kept per world and per (model, texture), so a
hundred trees spawned from one file share one Model and draw in one instanced call.

A rotation is taken in one form everywhere (``Transform.rotation``, ``spawn``,
``place_instances``): a unit quaternion (x, y, z, w); :func:`rotation` builds one (or N) from
degrees.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from engine.assets.mesh import ImageData, Material, MeshData, Model
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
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
    rotation: tuple[float, float, float, float] | np.ndarray = (0.0, 0.0, 0.0, 1.0),
    scale: float | tuple[float, float, float] | np.ndarray = 1.0,
    parent: int | None = None,
    cast_shadows: bool = True,
) -> int:
    """A new entity drawing ``model`` where the arguments place it; returns the entity.

    ``model``: a model file (OBJ, glTF, COLLADA; loaded once per world), a Model, or a MeshData
    (wrapped once per world). ``texture`` (an image file or ImageData) is given to the parts
    that have none. ``rotation``: a quaternion (x, y, z, w), as a Transform holds it;
    ``ng.rotation(yaw=40)`` makes one from degrees (one number or Euler (x, y, z) degrees
    still work for this release, with a DeprecationWarning). ``scale``: one number or
    (x, y, z). ``parent``: an entity this one moves with. ``components``: more components
    for the entity (an OnTerrain, a script's own).
    """
    renderer = MeshRenderer(_model(world, model, texture), cast_shadows=cast_shadows)
    transform = Transform(
        position=position, rotation=_quaternion(rotation), scale=scale, parent=parent
    )
    return world.create_entity(transform, renderer, *components)


def rotation(
    yaw: float | np.ndarray = 0.0, pitch: float | np.ndarray = 0.0, roll: float | np.ndarray = 0.0
) -> np.ndarray:
    """The quaternion (x, y, z, w) of turning ``roll`` degrees about Z, then ``pitch`` about
    X, then ``yaw`` about Y (Unity's order; a camera's yaw and pitch, a tree's turn is
    ``yaw`` alone): the one rotation form Transform, spawn and place_instances take.

    Arrays of angles (broadcast together) give an (N, 4) array, for ``place_instances``;
    numbers give one quaternion (4,). float32, as a Transform stores it.
    """
    one = all(isinstance(a, (int, float)) for a in (yaw, pitch, roll))
    if one:  # plain numbers: math's functions, a few microseconds where numpy's take 45
        angles = [math.radians(a) for a in (yaw, pitch, roll)]
        finite = all(map(math.isfinite, angles))
        sines, cosines = ([f(a / 2.0) for a in angles] for f in (math.sin, math.cos))
    else:
        angles = np.broadcast_arrays(
            *(np.radians(np.asarray(a, dtype=np.float64)) for a in (yaw, pitch, roll))
        )
        finite = all(np.isfinite(a).all() for a in angles)
        sines, cosines = ([f(a / 2.0) for a in angles] for f in (np.sin, np.cos))
    if not finite:
        raise ValueError(f"rotation angles must be finite, got {yaw!r}, {pitch!r}, {roll!r}")
    (sy, sx, sz), (cy, cx, cz) = sines, cosines
    # (about Y) * (about X) * (about Z), multiplied out.
    parts = [
        cy * sx * cz + sy * cx * sz,
        sy * cx * cz - cy * sx * sz,
        cy * cx * sz - sy * sx * cz,
        cy * cx * cz + sy * sx * sz,
    ]
    return np.array(parts, np.float32) if one else np.stack(parts, axis=-1).astype(np.float32)


def _quaternion(turn: float | tuple[float, ...] | np.ndarray) -> np.ndarray:
    values = np.asarray(turn, dtype=np.float64).reshape(-1)
    if not np.isfinite(values).all():
        raise ValueError(f"rotation must be finite, got {turn!r}")
    if values.size in (1, 3):
        warnings.warn(
            "spawn(rotation=degrees or Euler degrees) is deprecated and goes in the next "
            "release: pass a quaternion, e.g. rotation=ng.rotation(yaw=40)",
            DeprecationWarning,
            stacklevel=3,
        )
        if values.size == 1:
            return rotation(yaw=float(values[0]))
        return rotation(yaw=float(values[1]), pitch=float(values[0]), roll=float(values[2]))
    if values.size == 4:
        length = math.sqrt(float(values @ values))
        if length == 0:
            raise ValueError("a rotation quaternion cannot be all zeros")
        return (values / length).astype(np.float32)
    raise ValueError(
        f"rotation must be a quaternion (x, y, z, w), e.g. ng.rotation(yaw=40), got {turn!r}"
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
