"""The World: an isolated esper world plus resources and the transform store.

esper keeps its worlds as module-level contexts; each World owns one under a unique name and
switches to it before every call, so two Worlds (a game and a test's fake world) never share
entities. Resources are singletons keyed by type (Input, Clock, Settings, ActiveCamera...).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from typing import Any, TypeVar

import esper

from engine.components.transform import Transform
from engine.transform_store import TransformStore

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

    def entities(self) -> Iterator[int]:
        self._activate()
        return iter(list(esper.get_entities()))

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
