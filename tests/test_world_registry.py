"""World's own entity registry against plain esper: the same ids, answers and query order for
the same operations (esper is the reference the registry replaced), and caches that follow
every change."""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass

import esper
import pytest

from engine.components import Transform
from engine.world import World


@dataclass
class A:
    n: int


@dataclass
class B:
    n: int


@dataclass
class C:
    n: int


_KINDS = (A, B, C)
_QUERIES = [(A,), (B,), (A, B), (B, A), (C, A), (A, B, C)]
_worlds = itertools.count()


class _Esper:
    """Plain esper in a world of its own, immediate deletes: what World answered through."""

    def __init__(self) -> None:
        self.name = f"test-registry-{next(_worlds)}"
        esper.switch_world(self.name)

    def close(self) -> None:
        esper.switch_world("default")
        esper.delete_world(self.name)


def _answers(world: World) -> list:
    out = [list(world.entities())]
    for query in _QUERIES:
        out.append(world.get_components(*query))
        out.append(sorted(world.entities_with(*query)))
    out += [world.get_component(kind) for kind in _KINDS]
    return out


def _esper_answers() -> list:
    out = [list(esper.get_entities())]
    for query in _QUERIES:
        found = esper.get_components(*query)
        out.append(found)
        out.append(sorted(e for e, _ in found))
    out += [esper.get_component(kind) for kind in _KINDS]
    return out


@pytest.mark.parametrize("seed", range(6))
def test_the_registry_answers_as_esper_did(seed: int) -> None:
    rng = random.Random(seed)
    world, reference = World(), _Esper()
    try:
        alive: list[int] = []
        for step in range(300):
            action = rng.random()
            if action < 0.3 or not alive:
                parts = [k(step) for k in rng.sample(_KINDS, rng.randint(0, 3))]
                e = world.create_entity(*parts)
                assert e == esper.create_entity(*parts)
                alive.append(e)
            elif action < 0.4:
                count = rng.randint(0, 40)
                made = world.create_entities(count, [A(step)] * count, [C(step)] * count)
                assert made.tolist() == [esper.create_entity(A(step), C(step)) for _ in made]
                alive += made.tolist()
            elif action < 0.65:
                e, part = rng.choice(alive), rng.choice(_KINDS)(step)
                world.add_component(e, part)
                esper.add_component(e, part)
            elif action < 0.85:
                e, kind = rng.choice(alive), rng.choice(_KINDS)
                if world.has_component(e, kind):
                    assert world.remove_component(e, kind) == esper.remove_component(e, kind)
                else:
                    assert world.try_component(e, kind) is None
            else:
                e = alive.pop(rng.randrange(len(alive)))
                world.delete_entity(e)
                esper.delete_entity(e, immediate=True)
            if step % 7 == 0:
                assert _answers(world) == _esper_answers()
        for e in alive:
            for kind in _KINDS:
                assert world.try_component(e, kind) == esper.try_component(e, kind)
        assert _answers(world) == _esper_answers()
    finally:
        reference.close()


def test_cached_queries_follow_every_change() -> None:
    world = World()
    e = world.create_entity(A(1), B(1))
    assert world.get_components(A, B) == [(e, (A(1), B(1)))]
    world.remove_component(e, B)
    assert world.get_components(A, B) == [] and world.get_component(B) == []
    world.add_component(e, B(2))
    assert world.get_components(B, A) == [(e, (B(2), A(1)))]
    f = world.create_entities(2, [A(3)] * 2)
    assert sorted(x for x, _ in world.get_component(A)) == [e, *f.tolist()]
    world.delete_entity(e)
    assert world.get_components(A, B) == [] and not world.entity_exists(e)


def test_missing_entities_and_components_are_key_errors() -> None:
    world = World()
    e = world.create_entity(A(1))
    with pytest.raises(KeyError):
        world.add_component(e + 1, Transform())
    assert not len(world.transforms)  # refused before a transform row was taken
    with pytest.raises(KeyError):
        world.remove_component(e, B)
    with pytest.raises(KeyError):
        world.component(e, B)
    with pytest.raises(KeyError):
        world.delete_entity(e + 1)
    assert world.try_component(e + 1, A) is None
    assert world.component(e, A) == A(1)


def test_deleting_an_entity_frees_its_transform_row() -> None:
    world = World()
    t = Transform(position=(1, 2, 3))
    e = world.create_entity(t, A(1))
    world.delete_entity(e)
    assert not len(world.transforms) and t.position.tolist() == [1, 2, 3]
    assert world.get_component(Transform) == []
