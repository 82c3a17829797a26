"""MeshRenderer: what an entity looks like."""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from pathlib import Path

from engine.assets.mesh import MeshData, Model


@dataclass(frozen=True, slots=True)
class MeshRenderer:
    """Draws ``model``; frozen so a change is a replacement the render cache can see.

    ``model`` is a Model (loaded, generated, or ``Model.single(mesh, material)``); a bare
    MeshData is wrapped into a one-part Model of its own with the default material.
    Entities draw in one instanced call only when they share one Model, so for many copies
    of a mesh, make the Model once and pass it to each. Anything else is refused here, with
    what to pass, rather than when the frame is drawn.

    ``atlas_index`` picks a sub-texture when the material is an atlas; ``cast_shadows`` is read
    by the shadow pass.
    """

    model: Model
    atlas_index: int = 0
    cast_shadows: bool = True
    visible: bool = True

    def __post_init__(self) -> None:
        model = self.model
        if isinstance(model, MeshData):
            object.__setattr__(self, "model", Model.single(model))
        elif not isinstance(model, Model):
            hint = (
                f"load it first: ng.load_model({str(model)!r}), or ng.spawn(world, model=...)"
                if isinstance(model, (str, Path))
                else "a Model (ng.load_model(path), Model.single(mesh, material)) or a MeshData"
            )
            raise TypeError(f"MeshRenderer draws a Model, got {type(model).__name__}: {hint}")
        index = self.atlas_index
        if type(index) is not int:
            index = _whole(index)
            object.__setattr__(self, "atlas_index", index)
        if index < 0:
            raise ValueError(f"MeshRenderer atlas_index must be >= 0, got {index}")


def _whole(value: object) -> int:
    """An atlas index as an int, by the rule the engine's counts and indices follow
    (place_instances, create_entities, terrain resolutions): what is not a number at all
    is a TypeError; a number that is not whole, or a bool, a ValueError."""
    if not isinstance(value, numbers.Real):
        raise TypeError(f"MeshRenderer atlas_index must be an integer, got {value!r}")
    if isinstance(value, bool) or not float(value).is_integer():
        raise ValueError(f"MeshRenderer atlas_index must be a whole number >= 0, got {value!r}")
    return int(value)
