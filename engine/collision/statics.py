"""The static colliders of a world, cached with their grids, and moving upright bodies
through them.

:class:`StaticColliders` keeps every Collider that is not on a mover (solid ones and
triggers apart) as world shapes, footprints and a :class:`UniformGrid` each, rebuilt only
when a Collider, Transform or MeshRenderer is added or removed, or one of their entities'
world matrices changed. :meth:`StaticColliders.move` takes movers from where they stand to
where they want to go: candidates from the grid round each mover's swept box, then pushed out
of the solid footprints in numpy over all pairs, and the tops it may step onto.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.collision.footprints import Footprints, push_out, separation
from engine.collision.grid import UniformGrid, cell_size
from engine.collision.shapes import WorldShapes, collider_entities, world_shapes
from engine.components.collider import Collider
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.world import World

MOVER_REACH = 1.0  # metres: the grid's cells are at least twice this


@dataclass(slots=True)
class ShapeSet:
    """Shapes of one kind (solid or trigger) with their footprints and grid."""

    shapes: WorldShapes
    foot: Footprints
    grid: UniformGrid

    @classmethod
    def of(cls, shapes: WorldShapes) -> ShapeSet:
        cell = cell_size(shapes.lo, shapes.hi, MOVER_REACH)
        return cls(shapes, Footprints.of(shapes), UniformGrid(shapes.lo, shapes.hi, cell))


@dataclass(slots=True)
class Moved:
    """Where movers ended (xz (M, 2)) and the highest top under each they may stand on
    (-inf where none)."""

    xz: np.ndarray
    support: np.ndarray


class StaticColliders:
    """The world's static colliders (those on no entity of ``mover_type``)."""

    def __init__(self, mover_type: type | None = None) -> None:
        self.mover_type = mover_type
        self.solid: ShapeSet | None = None
        self.triggers: ShapeSet | None = None
        self._key: tuple = ()
        self._rows = np.zeros(0, np.int64)
        self._tick = -1
        self._models: tuple = ()  # each collider entity's model (id), as last built

    def _same_colliders(self, world: World, key: tuple, entities: list[int]) -> bool:
        """Whether ``entities`` are the colliders last built, on the same rows and models,
        under a ``key`` that differs from the last only in the Transform and MeshRenderer
        generations; remembers their models for the next call."""
        rows = world.transforms.rows_of(entities)
        last = self._key
        models = self._models
        if not last or key[2] != last[2]:  # renderers came or went: the models may differ
            drawn = dict(world.get_component(MeshRenderer))
            models = tuple(id(drawn[e].model) if e in drawn else 0 for e in entities)
        same = (
            bool(last)
            and (key[0], *key[3:]) == (last[0], *last[3:])
            and np.array_equal(rows, self._rows)
            and models == self._models
        )
        self._models = models
        return same

    def refresh(self, world: World) -> None:
        """Rebuild the cache if colliders came, went or moved since the last build. An
        entity made or deleted elsewhere (a one-shot sound) moves the Transform and
        MeshRenderer generations too; then the colliders' entities and rows (and, where
        renderers came or went, their models) are compared first, before the whole rebuild
        (14 ms for the demo's forest)."""
        store = world.transforms
        key = tuple(world.generation(t) for t in (Collider, Transform, MeshRenderer))
        if self.mover_type is not None:
            key += (world.generation(self.mover_type),)
        moved = len(self._rows) and int(store.changed_tick[self._rows].max()) > self._tick
        if key == self._key and not moved:
            return
        if key != self._key:
            store.update()  # world matrices for colliders added since the last step
        entities = collider_entities(world, self.mover_type)
        same = self._same_colliders(world, key, entities)
        self._key = key
        if same and not moved:
            return
        shapes = world_shapes(world, entities)
        self._rows = store.rows_of(entities)
        self._tick = store.tick
        solid = np.flatnonzero(~shapes.trigger)
        trigger = np.flatnonzero(shapes.trigger)
        self.solid = ShapeSet.of(shapes.take(solid)) if len(solid) else None
        self.triggers = ShapeSet.of(shapes.take(trigger)) if len(trigger) else None

    def move(
        self,
        start: np.ndarray,
        goal: np.ndarray,
        feet: np.ndarray,
        radius: np.ndarray,
        height: np.ndarray,
        step: np.ndarray,
    ) -> Moved:
        """Movers from ``start`` to ``goal`` (xz, (M, 2)) with bodies of ``radius`` from
        ``feet`` to ``feet + height``: pushed out of what they may not step over (a top
        higher than ``feet + step``), and each one's highest top it may stand on."""
        support = np.full(len(goal), -np.inf)
        if self.solid is None:
            return Moved(goal.copy(), support)
        s = self.solid
        mover, shape = self._candidates(s, start, goal, feet, radius, height)
        top, bottom = s.foot.top[shape], s.foot.bottom[shape]
        blocking = (top > feet[mover] + step[mover]) & (bottom < feet[mover] + height[mover])
        xz = push_out(s.foot, mover, shape, goal, radius, blocking)
        distance, _ = separation(s.foot, shape, xz[mover])
        under = ~blocking & (distance <= 1e-9) & (top <= feet[mover] + step[mover])
        np.maximum.at(support, mover[under], top[under])
        return Moved(xz, support)

    def overlapping(
        self, xz: np.ndarray, feet: np.ndarray, radius: np.ndarray, height: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """(mover row, trigger entity) for each trigger each body overlaps."""
        if self.triggers is None:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        t = self.triggers
        mover, shape = self._candidates(t, xz, xz, feet, radius, height)
        distance, _ = separation(t.foot, shape, xz[mover])
        inside = (
            (distance < radius[mover])
            & (t.foot.bottom[shape] < feet[mover] + height[mover])
            & (t.foot.top[shape] > feet[mover])
        )
        return mover[inside], t.shapes.entity[shape[inside]]

    @staticmethod
    def _candidates(s: ShapeSet, start, goal, feet, radius, height):
        lo = np.empty((len(goal), 3))
        hi = np.empty((len(goal), 3))
        lo[:, [0, 2]] = np.minimum(start, goal) - radius[:, None]
        hi[:, [0, 2]] = np.maximum(start, goal) + radius[:, None]
        lo[:, 1], hi[:, 1] = feet, feet + height
        return s.grid.pairs(lo, hi)
