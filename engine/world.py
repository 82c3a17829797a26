"""The World: the entity registry of one scene, plus resources and the transform store.

The World keeps its own entities and components (a dict of components per entity, a set of
entities per component type, esper's layout and query order) rather than an esper world:
esper's public API makes an entity one call at a time and answers "which entities hold these
types" only through its (entity, components) lists, rebuilt after every change, which made
placing 100,000 entities 1.7 times as slow and finding the drawn ones after a change over
100 times as slow; and esper keeps its worlds as module-level state that every call would
first switch. Two Worlds (a game and a test's fake world) never share entities. Resources
are singletons keyed by type (Input, Clock, Settings, ActiveCamera...).
"""

from __future__ import annotations

import gc
import itertools
import operator
from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from engine.components.transform import Transform
from engine.transform_store import TransformStore, transform_arrays

if TYPE_CHECKING:
    from engine.picking import RaycastHit

C = TypeVar("C")
R = TypeVar("R")


class _CollectorOff:
    """Tens of thousands of new containers (an entity's dict, a query's tuples) would set off
    the cyclic collector many times over (a third to two thirds of the time at 100,000);
    none of them can form a cycle, so bulk work runs with it paused. A class rather than a
    generator, whose finishing would allocate (and so collect) right after resuming it."""

    def __enter__(self) -> None:
        self.collecting = gc.isenabled()
        gc.disable()

    def __exit__(self, *_: object) -> None:
        if self.collecting:
            gc.enable()


class World:
    """Entities, components and resources of one scene."""

    def __init__(self) -> None:
        self.transforms = TransformStore()
        self._ids = itertools.count(1)
        self._entities: dict[int, dict[type, Any]] = {}
        self._members: dict[type, set[int]] = {}
        self._single_cache: dict[type, list[tuple[int, Any]]] = {}
        self._query_cache: dict[tuple[type, ...], list[tuple[int, tuple[Any, ...]]]] = {}
        self._stale = False  # the caches, cleared at the next query after a change
        self._resources: dict[type, Any] = {}
        self._generations: dict[type, int] = {}

    def _bump(self, component_type: type) -> None:
        self._generations[component_type] = self._generations.get(component_type, 0) + 1

    def generation(self, component_type: type) -> int:
        """Counts adds and removes of ``component_type``, so caches know when to rebuild."""
        return self._generations.get(component_type, 0)

    # entities and components

    def create_entity(self, *components: Any) -> int:
        entity = next(self._ids)
        self._entities[entity] = {}
        self._stale = True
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
        if positions is not None:  # refused before any entity is made
            positions, rotations, scales = transform_arrays(count, positions, rotations, scales)
        if count == 0:
            return np.zeros(0, dtype=np.int64)
        ids = list(itertools.islice(self._ids, count))
        entities = np.array(ids, dtype=np.int64)
        with _CollectorOff():
            self._make(ids, entities, columns, types, positions, rotations, scales)
        return entities

    def _make(self, ids, entities, columns, types, positions, rotations, scales) -> None:
        if positions is not None:
            transforms = self.transforms.attach_many(entities, positions, rotations, scales)
            columns = (transforms, *columns)
            types.insert(0, Transform)
        if not columns:
            dicts = [{} for _ in ids]
        elif len(columns) == 2:
            a, b = types
            dicts = [{a: x, b: y} for x, y in zip(*columns, strict=True)]
        else:
            dicts = [dict(zip(types, row, strict=True)) for row in zip(*columns, strict=True)]
        self._entities.update(zip(ids, dicts, strict=True))
        for kind in types:
            self._members.setdefault(kind, set()).update(ids)
            self._bump(kind)
        self._stale = True

    def delete_entity(self, entity: int) -> None:
        """Remove ``entity`` and all its components at once (KeyError if it does not exist)."""
        components = self._entities.pop(entity)
        for kind, component in components.items():
            self._leave(entity, kind)
            self._on_remove(entity, component)
        self._stale = True

    def entity_exists(self, entity: int) -> bool:
        return entity in self._entities

    def add_component(self, entity: int, component: Any) -> None:
        """Give ``entity`` ``component``, replacing one of the same type (KeyError if the
        entity does not exist)."""
        components = self._entities[entity]
        kind = type(component)
        previous = components.get(kind)
        if previous is not None:
            self._on_remove(entity, previous)
        if isinstance(component, Transform):
            self.transforms.attach(entity, component)
        components[kind] = component
        self._members.setdefault(kind, set()).add(entity)
        self._stale = True
        self._bump(kind)

    def remove_component(self, entity: int, component_type: type[C]) -> C:
        """Take ``component_type`` off ``entity`` and return it (KeyError if it has none)."""
        component = self._entities[entity].pop(component_type)
        self._leave(entity, component_type)
        self._stale = True
        self._on_remove(entity, component)
        return component

    def _leave(self, entity: int, kind: type) -> None:
        members = self._members[kind]
        members.discard(entity)
        if not members:
            del self._members[kind]

    def _on_remove(self, entity: int, component: Any) -> None:
        if isinstance(component, Transform):
            self.transforms.detach(entity, component)
        self._bump(type(component))

    def component(self, entity: int, component_type: type[C]) -> C:
        """``entity``'s ``component_type`` component (KeyError if it has none). One entity's
        component; ``get_component(T)`` (esper's name) is every entity's of a type."""
        return self._entities[entity][component_type]

    def try_component(self, entity: int, component_type: type[C]) -> C | None:
        components = self._entities.get(entity)
        return None if components is None else components.get(component_type)

    def has_component(self, entity: int, component_type: type) -> bool:
        return component_type in self._entities[entity]

    def _fresh(self) -> None:
        if self._stale:
            self._single_cache.clear()
            self._query_cache.clear()
            self._stale = False

    def get_component(self, component_type: type[C]) -> list[tuple[int, C]]:
        """(entity, component) for every entity holding ``component_type``, in no set order.
        The list is shared until the next change: read it, do not modify it."""
        self._fresh()
        cached = self._single_cache.get(component_type)
        if cached is None:
            entities = self._entities
            members = self._members.get(component_type, ())
            with _CollectorOff():
                cached = [(e, entities[e][component_type]) for e in members]
            self._single_cache[component_type] = cached
        return cached

    def get_components(self, *component_types: type) -> list[tuple[int, tuple[Any, ...]]]:
        """(entity, (components...)) for every entity holding all of ``component_types``, in
        no set order; shared until the next change like :meth:`get_component`'s."""
        self._fresh()
        cached = self._query_cache.get(component_types)
        if cached is None:
            cached = self._query_cache[component_types] = self._query(component_types)
        return cached

    def _query(self, component_types: tuple[type, ...]) -> list[tuple[int, tuple[Any, ...]]]:
        """Walk the smallest member set, checking the other types in each entity's dict (the
        walk and order esper's query has), one C-level get of the components per entity."""
        sets = [self._members.get(kind) for kind in component_types]
        if not sets or any(s is None for s in sets):
            return []
        smallest = min(sets, key=len)
        entities = self._entities
        if len(component_types) == 1:
            kind = component_types[0]
            return [(e, (entities[e][kind],)) for e in smallest]
        get = operator.itemgetter(*component_types)
        others = [k for k, s in zip(component_types, sets, strict=True) if s is not smallest]
        with _CollectorOff():
            if len(others) == 1:
                other = others[0]
                return [(e, get(held)) for e in smallest if other in (held := entities[e])]
            needed = frozenset(others)
            return [(e, get(held)) for e in smallest if (held := entities[e]).keys() >= needed]

    def entities_with(self, *component_types: type) -> list[int]:
        """Ids of the entities holding every one of ``component_types``, in no set order:
        a set intersection, without the (entity, components) tuples of ``get_components``."""
        sets = [self._members.get(t) for t in component_types]
        if not sets or any(s is None for s in sets):
            return []
        sets.sort(key=len)
        return list(sets[0].intersection(*sets[1:]))

    def components_of(self, entities: Iterable[int], component_type: type[C]) -> list[C]:
        """The ``component_type`` component of each of ``entities`` (KeyError if one lacks it)."""
        return list(
            map(operator.itemgetter(component_type), map(self._entities.__getitem__, entities))
        )

    def entities(self) -> Iterator[int]:
        return iter(list(self._entities))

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
        """Drop every entity and component at once; the World must not be used afterwards."""
        self._entities.clear()
        self._members.clear()
        self._single_cache.clear()
        self._query_cache.clear()
