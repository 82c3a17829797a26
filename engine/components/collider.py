"""Collider: the shape an entity blocks (or, as a trigger, senses) moving characters with."""

from __future__ import annotations

import math
from dataclasses import dataclass

SHAPES = ("sphere", "capsule", "box")


@dataclass(frozen=True, slots=True)
class Collider:
    """A solid (or trigger) shape on its entity, in the entity's model space.

    ``shape`` is ``"sphere"`` (``radius``), ``"capsule"`` (upright along the entity's Y:
    ``radius`` and ``height``, caps included) or ``"box"`` (``size``: full x, y, z
    extents). ``center`` is the shape's middle in model space. Anything left None comes
    from the box round the entity's model (its MeshRenderer), so ``Collider()`` on a rock
    is the rock's bounds; with no model the defaults are a 0.5 m radius, a 1 m height and
    a 1 m cube, centred on the origin. The entity's world matrix places and scales the shape.

    Frozen, so a change is a replacement (``world.add_component(e, Collider(...))``) the
    collision system's cache sees. A ``trigger`` blocks nothing: the CharacterSystem reports
    characters entering and leaving it in the :class:`engine.collision.TriggerEvents`
    resource. Solid colliders stop CharacterControllers, and ``world.raycast`` and
    ``app.pick`` hit them (as well as the entity's mesh: whichever is nearer); rays pass
    through triggers.
    """

    shape: str = "box"
    radius: float | None = None
    height: float | None = None
    size: tuple[float, float, float] | None = None
    center: tuple[float, float, float] | None = None
    trigger: bool = False

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise ValueError(f"Collider shape must be one of {SHAPES}, got {self.shape!r}")
        for name in ("radius", "height"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f"Collider {name} must be a positive number, got {value!r}")
        for name in ("size", "center"):
            value = getattr(self, name)
            if value is None:
                continue
            if len(value) != 3 or not all(math.isfinite(v) for v in value):
                raise ValueError(f"Collider {name} must be three finite numbers, got {value!r}")
            object.__setattr__(self, name, tuple(float(v) for v in value))
        if self.size is not None and min(self.size) <= 0:
            raise ValueError(f"Collider size must be positive, got {self.size!r}")
