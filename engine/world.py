"""The World: an isolated esper world plus resources and the transform store.

esper keeps its worlds as module-level contexts; each World owns one under a unique name and
switches to it (a string compare when it is already current) before every call, so two Worlds
(a game and a test's fake world) never share entities. Only esper's public API is used, so any
esper 3.x works. Resources are singletons keyed by type (Input, Clock, Settings, ActiveCamera...).
"""

from __future__ import annotations

import gc
import itertools
from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any, TypeVar

import esper
import numpy as np

from engine.components.transform import Transform
from engine.transform_store import TransformStore, transform_arrays

if TYPE_CHECKING:
    from engine.picking import RaycastHit

C = TypeVar("C")
R = TypeVar("R")
_names = itertools.count(1)


class World:
    """Entities, components and resources of one scene."""

    def __init__(self) -> None:
        self.name = f"engine-world-{next(_names)}"
        self.transforms = TransformStore()
        self._resources: dict[type, Any] = {}
        self._generations: dict[type, int] = {}
        self._activate()

    def _activate(self) -> None:
        if esper.current_world != self.name:
            esper.switch_world(self.name)

    def _bump(self, component_type: type) -> None:
        self._generations[component_type] = self._generations.get(component_type, 0) + 1

    def generation(self, component_type: type) -> int:
        """Counts adds and removes of ``component_type``, so caches know when to rebuild."""
        return self._generations.get(component_type, 0)

    # entities and components

    def create_entity(self, *components: Any) -> int:
        self._activate()
        entity = esper.create_entity()
        for component in components:
            self.add_component(entity, component)
        return entity

    def create_entities(
        self,
        count: int,
        *columns: Sequence[Any],
        positions: Any = None,
        rotations: Any = None,
        scales: Any = None,
    ) -> np.ndarray:
        """``count`` entities at once; entity ``i`` gets ``column[i]`` of each column (a
        sequence of ``count`` components of one type; sharing one frozen component, ``[c] *
        count``, is fine) and, when ``positions`` (N, 3) is given, a Transform bound to a row
        written from ``positions``, ``rotations`` (N, 4 or None) and ``scales`` (N, 3, N or
        None). Each component type's generation moves once. Returns the entity ids (int64).

        The same entities ``create_entity`` would make, with the Python per entity cut to
        a dict and a Transform object: placing 100,000 takes about a tenth of a second.
        """
        if isinstance(count, bool) or int(count) != count or count < 0:
            raise ValueError(f"count must be a non-negative integer, got {count!r}")
        count = int(count)
        types = []
        for index, column in enumerate(columns):
            if len(column) != count:
                raise ValueError(f"column {index} has {len(column)} components, expected {count}")
            kinds = set(map(type, column))
            if len(kinds) > 1:
                names = sorted(k.__name__ for k in kinds)
                raise ValueError(f"column {index} mixes component types {names}")
            kind = kinds.pop() if kinds else type(None)
            if kind is Transform:
                raise ValueError("pass Transforms as positions=, rotations=, scales= arrays")
            if kind in types and count:
                raise ValueError(f"two columns of {kind.__name__}")
            types.append(kind)
        if positions is None and (rotations is not None or scales is not None):
            raise ValueError("rotations and scales need positions")
        self._activate()
        if positions is not None:  # refused before any entity is made
            positions, rotations, scales = transform_arrays(count, positions, rotations, scales)
        if count == 0:
            return np.zeros(0, dtype=np.int64)
        # Tens of thousands of new containers would set off the cyclic collector many
        # times over (a third of the time at 100,000); none of them can form a cycle.
        collecting = gc.isenabled()
        gc.disable()
        try:
            ids = self._make(count, columns, types, positions, rotations, scales)
        finally:
            if collecting:
                gc.enable()
        return np.array(ids, dtype=np.int64)

    def _make(self, count, columns, types, positions, rotations, scales) -> list[int]:
        """Transform rows first (their Transforms are a column), then one esper
        ``create_entity`` per row of components, then the rows named by the new ids."""
        rows: list[int] = []
        if positions is not None:
            rows, transforms = self.transforms.reserve_many(count, positions, rotations, scales)
            columns = (transforms, *columns)
            types.insert(0, Transform)
        create = esper.create_entity
        ids = list(map(create, *columns)) if columns else [create() for _ in range(count)]
        if rows:
            self.transforms.bind_rows(rows, ids)
        for kind in types:
            self._bump(kind)
        return ids

    def delete_entity(self, entity: int) -> None:
        self._activate()
        for component in esper.components_for_entity(entity):
            self._on_remove(entity, component)
        esper.delete_entity(entity, immediate=True)

    def entity_exists(self, entity: int) -> bool:
        self._activate()
        return esper.entity_exists(entity)

    def add_component(self, entity: int, component: Any) -> None:
        self._activate()
        previous = esper.try_component(entity, type(component))
        if previous is not None:
            self._on_remove(entity, previous)
        if isinstance(component, Transform):
            self.transforms.attach(entity, component)
        esper.add_component(entity, component)
        self._bump(type(component))

    def remove_component(self, entity: int, component_type: type[C]) -> C:
        self._activate()
        component = esper.remove_component(entity, component_type)
        self._on_remove(entity, component)
        return component

    def _on_remove(self, entity: int, component: Any) -> None:
        if isinstance(component, Transform):
            self.transforms.detach(entity, component)
        self._bump(type(component))

    def component(self, entity: int, component_type: type[C]) -> C:
        self._activate()
        return esper.component_for_entity(entity, component_type)

    def try_component(self, entity: int, component_type: type[C]) -> C | None:
        self._activate()
        return esper.try_component(entity, component_type)

    def has_component(self, entity: int, component_type: type) -> bool:
        self._activate()
        return esper.has_component(entity, component_type)

    def get_component(self, component_type: type[C]) -> list[tuple[int, C]]:
        self._activate()
        return esper.get_component(component_type)

    def get_components(self, *component_types: type) -> list[tuple[int, tuple[Any, ...]]]:
        self._activate()
        return esper.get_components(*component_types)

    def entities_with(self, *component_types: type) -> list[int]:
        """Ids of the entities holding every one of ``component_types``, in no set order."""
        self._activate()
        if len(component_types) == 1:
            return [entity for entity, _ in esper.get_component(component_types[0])]
        return [entity for entity, _ in esper.get_components(*component_types)]

    def components_of(self, entities: Iterable[int], component_type: type[C]) -> list[C]:
        """The ``component_type`` component of each of ``entities`` (KeyError if one lacks it)."""
        self._activate()
        return list(map(esper.component_for_entity, entities, itertools.repeat(component_type)))

    def entities(self) -> Iterator[int]:
        self._activate()
        return iter(list(esper.get_entities()))

    # queries

    def raycast(
        self,
        origin: Sequence[float] | np.ndarray,
        direction: Sequence[float] | np.ndarray,
        max_distance: float = 1000.0,
        terrain: bool = True,
        entities: bool = True,
    ) -> RaycastHit | None:
        """The nearest thing the ray from ``origin`` along ``direction`` meets within
        ``max_distance``: a terrain's ground or an entity's mesh, as a
        :class:`engine.picking.RaycastHit` (``entity`` None for the ground, ``point``,
        ``distance``, ``normal``); None when nothing is hit. See :func:`engine.picking.raycast`.
        """
        from engine.picking import raycast

        return raycast(self, origin, direction, max_distance, terrain, entities)

    # resources

    def set_resource(self, resource: Any) -> None:
        self._resources[type(resource)] = resource

    def resource(self, resource_type: type[R]) -> R:
        try:
            return self._resources[resource_type]
        except KeyError:
            raise KeyError(f"world has no {resource_type.__name__} resource") from None

    def try_resource(self, resource_type: type[R]) -> R | None:
        return self._resources.get(resource_type)

    def close(self) -> None:
        """Drop the esper context; the World must not be used afterwards."""
        if esper.current_world == self.name:
            esper.switch_world("default")
        if self.name in esper.list_worlds():
            esper.delete_world(self.name)
