"""MeshRenderer: what an entity looks like."""

from __future__ import annotations

from dataclasses import dataclass

from engine.assets.mesh import Model


@dataclass(frozen=True, slots=True)
class MeshRenderer:
    """Draws ``model``; frozen so a change is a replacement the render cache can see.

    ``atlas_index`` picks a sub-texture when the material is an atlas; ``cast_shadows`` is read
    by the shadow pass.
    """

    model: Model
    atlas_index: int = 0
    cast_shadows: bool = True
    visible: bool = True
