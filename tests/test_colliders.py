"""Colliders on fake worlds: shapes from a model's bounds, the grid broad phase against a
brute-force check, trigger events in the step they happen, and rays hitting collider shapes."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.mesh import Model
from engine.assets.shapes import box
from engine.collision import TriggerEvents
from engine.collision.grid import UniformGrid
from engine.collision.shapes import BOX, CAPSULE, world_shapes
from engine.components import MeshRenderer, Terrain, Transform
from engine.components.character import CharacterController
from engine.components.collider import Collider
from engine.systems.base import System
from engine.systems.character import CharacterSystem
from engine.systems.transform import TransformSystem
from engine.testing import make_world, tick


def test_a_collider_with_no_sizes_takes_its_models_bounds_scaled_by_the_entity():
    world = make_world()
    model = Model.single(box(2.0, 4.0, 1.0))
    t = Transform(position=(5.0, 0.0, 0.0), scale=(2.0, 1.0, 1.0))
    rock = world.create_entity(t, MeshRenderer(model), Collider())
    post = world.create_entity(Transform(), MeshRenderer(model), Collider("capsule"))
    bare = world.create_entity(Transform(), Collider("sphere"))
    tick(world, TransformSystem())
    shapes = world_shapes(world, [rock, post, bare])
    assert list(shapes.kind) == [BOX, CAPSULE, 0]
    np.testing.assert_allclose(shapes.half[0], [2.0, 2.0, 0.5])
    np.testing.assert_allclose(shapes.lo[0], [3.0, -2.0, -0.5], atol=1e-6)
    assert shapes.radius[1] == pytest.approx(1.0)  # the wider of x and z
    np.testing.assert_allclose(np.abs(shapes.half_segment[1]), [0.0, 1.0, 0.0], atol=1e-6)
    assert shapes.radius[2] == pytest.approx(0.5)  # no model: the default
    with pytest.raises(ValueError, match="shape"):
        Collider("cone")
    with pytest.raises(ValueError, match="radius"):
        Collider("sphere", radius=-1.0)


def test_the_grid_finds_exactly_the_overlapping_boxes():
    rng = np.random.default_rng(3)
    centre = rng.uniform(-50.0, 50.0, (500, 3))
    half = rng.uniform(0.1, 3.0, (500, 3))
    grid = UniformGrid(centre - half, centre + half, cell=2.5)
    q_centre = rng.uniform(-50.0, 50.0, (40, 3))
    q_half = rng.uniform(0.1, 4.0, (40, 3))
    lo, hi = q_centre - q_half, q_centre + q_half
    query, shape = grid.pairs(lo, hi)
    found = set(zip(query.tolist(), shape.tolist(), strict=True))
    s_lo, s_hi = centre - half, centre + half
    brute = {
        (q, s)
        for q in range(40)
        for s in range(500)
        if all(s_lo[s, a] <= hi[q, a] and s_hi[s, a] >= lo[q, a] for a in (0, 2))
    }
    assert found == brute and len(brute) > 20
    assert len(found) == len(query)  # each pair once


class _Recorder(System):
    """Reads the TriggerEvents after the CharacterSystem in the same step."""

    stage = "game"

    def __init__(self) -> None:
        self.seen: list[tuple[str, tuple[int, int], float]] = []

    def update(self, world, dt) -> None:
        events = world.resource(TriggerEvents)
        ((walker, _),) = world.get_component(CharacterController)
        x = float(world.component(walker, Transform).position[0])
        self.seen += [("enter", pair, x) for pair in events.entered]
        self.seen += [("exit", pair, x) for pair in events.exited]


def test_triggers_report_enter_and_exit_once_in_the_step_they_happen():
    world = make_world()
    world.create_entity(Terrain(heights=np.zeros((9, 9), np.float32), size=64.0, origin=(-32, -32)))
    fire = world.create_entity(
        Transform(position=(5.0, 0.0, 0.0)), Collider("sphere", 1.5, trigger=True)
    )
    controller = CharacterController(radius=0.3)
    walker = world.create_entity(Transform(), controller)
    recorder = _Recorder()
    systems = [CharacterSystem(), recorder, TransformSystem()]
    for _ in range(int(8.0 * 60)):
        controller.move((1.0, 0.0, 0.0))
        tick(world, systems, dt=1 / 60)
    kinds = [(kind, pair) for kind, pair, _ in recorder.seen]
    assert kinds == [("enter", (fire, walker)), ("exit", (fire, walker))]
    enter_x, exit_x = recorder.seen[0][2], recorder.seen[1][2]
    step = 1.4 / 60
    assert 3.2 < enter_x <= 3.2 + step + 1e-4  # the first step it overlapped
    assert 6.8 - 1e-4 <= exit_x < 6.8 + step + 1e-4  # the first step it was out
    assert world.resource(TriggerEvents).inside == set()
    assert float(world.component(walker, Transform).position[0]) > 10.0  # it never blocked


def test_a_ray_hits_a_colliders_shape_and_passes_through_triggers():
    world = make_world()
    wall = world.create_entity(
        Transform(position=(0.0, 0.0, -10.0)), Collider("box", size=(4, 4, 2))
    )
    world.create_entity(Transform(position=(0.0, 0.0, -5.0)), Collider("sphere", 1.0, trigger=True))
    ball = world.create_entity(Transform(position=(3.0, 0.0, -6.0)), Collider("sphere", 1.0))
    hit = world.raycast((0.0, 0.0, 0.0), (0.0, 0.0, -1.0))
    assert hit.entity == wall and hit.distance == pytest.approx(9.0)
    np.testing.assert_allclose(hit.normal, [0.0, 0.0, 1.0], atol=1e-9)
    hit = world.raycast((3.0, 0.0, 0.0), (0.0, 0.0, -1.0))
    assert hit.entity == ball and hit.distance == pytest.approx(5.0)
    np.testing.assert_allclose(hit.normal, [0.0, 0.0, 1.0], atol=1e-9)
    assert world.raycast((3.0, 0.0, -6.0), (1.0, 0.0, 0.0)) is None  # from inside: passed out
    assert world.raycast((3.0, 0.0, -9.0), (0.0, 0.0, -1.0)) is None  # the ball behind the ray
    world.component(ball, Transform).position = (3.0, 0.0, -8.0)  # moved: the rays see it there
    assert world.raycast((3.0, 0.0, 0.0), (0.0, 0.0, -1.0)).distance == pytest.approx(7.0)
    world.delete_entity(ball)
    assert world.raycast((3.0, 0.0, 0.0), (0.0, 0.0, -1.0)) is None


def test_a_collider_stands_for_its_mesh_and_a_capsule_is_hit_on_its_side_and_cap():
    world = make_world()
    thin = Model.single(box(0.2, 0.2, 0.2))
    # A mushroom's mesh is small; its collider is what a click or ray finds.
    mushroom = world.create_entity(
        Transform(position=(0.0, 0.0, -4.0)), MeshRenderer(thin), Collider("sphere", 0.5)
    )
    hit = world.raycast((0.0, 0.4, 0.0), (0.0, 0.0, -1.0))
    assert hit.entity == mushroom and hit.distance == pytest.approx(4.0 - 0.3)
    trunk = Collider("capsule", radius=0.5, height=4.0, center=(0.0, 2.0, 0.0))
    tree = world.create_entity(Transform(position=(10.0, 0.0, 0.0)), trunk)
    side = world.raycast((0.0, 1.0, 0.0), (1.0, 0.0, 0.0))
    assert side.entity == tree and side.distance == pytest.approx(9.5)
    top = world.raycast((10.0, 10.0, 0.0), (0.0, -1.0, 0.0))
    assert top.entity == tree and top.distance == pytest.approx(6.0)
    np.testing.assert_allclose(top.normal, [0.0, 1.0, 0.0], atol=1e-9)


def test_the_static_cache_is_kept_through_unrelated_entities_and_rebuilt_for_its_own():
    """A one-shot (a footstep's sound) made and deleted keeps the built cache; a collider's
    model swapped, a collider added or one moved rebuilds it."""
    from engine.collision.statics import StaticColliders

    world = make_world()
    small, big = Model.single(box(1.0, 1.0, 1.0)), Model.single(box(4.0, 1.0, 4.0))
    rock = world.create_entity(Transform(position=(3.0, 0.0, 0.0)), MeshRenderer(small), Collider())
    tick(world, TransformSystem())
    statics = StaticColliders(CharacterController)
    statics.refresh(world)
    built = statics.solid
    one_shot = world.create_entity(Transform(position=(9.0, 0.0, 9.0)))
    world.create_entity(Transform(), MeshRenderer(small))  # drawn, no collider
    tick(world, TransformSystem())
    statics.refresh(world)
    world.delete_entity(one_shot)
    statics.refresh(world)
    assert statics.solid is built
    world.add_component(rock, MeshRenderer(big))
    statics.refresh(world)
    assert statics.solid is not built
    np.testing.assert_allclose(statics.solid.shapes.half[0], [2.0, 0.5, 2.0])
    built = statics.solid
    world.component(rock, Transform).position[0] = 6.0
    tick(world, TransformSystem())
    statics.refresh(world)
    assert statics.solid is not built
    np.testing.assert_allclose(statics.solid.shapes.lo[0], [4.0, -0.5, -2.0], atol=1e-6)
