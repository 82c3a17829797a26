import dataclasses
import math

import numpy as np
import pytest

from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.components import Camera, MeshRenderer, Transform
from engine.extraction import default_extraction
from engine.instances import place_instances
from engine.resources import ActiveCamera
from engine.systems.transform import TransformSystem
from engine.testing import extract, make_world, tick


def _mesh(height: float = 1.0) -> MeshData:
    return MeshData(
        positions=[[0, 0, 0], [1, 0, 0], [0, height, 0]],
        normals=[[0, 0, 1]] * 3,
        uvs=[[0, 0], [1, 0], [0, 1]],
        indices=[0, 1, 2],
    )


def _model() -> Model:
    """Two parts, the second lifted inside the model, so part matrices are exercised."""
    lift = np.eye(4, dtype=np.float32)
    lift[1, 3] = 2.0
    return Model([ModelPart(_mesh(), Material()), ModelPart(_mesh(2.0), Material(), matrix=lift)])


def _arrays(n: int, seed: int = 0, spread: float = 150.0):
    rng = np.random.default_rng(seed)
    positions = rng.uniform(-spread, spread, (n, 3))
    positions[:, 1] = rng.uniform(-1, 1, n)
    rotations = rng.normal(size=(n, 4))
    rotations /= np.linalg.norm(rotations, axis=1, keepdims=True)
    scales = rng.uniform(0.5, 2.0, (n, 3))
    atlas = rng.integers(0, 4, n)
    return positions, rotations, scales, atlas


def _world():
    world = make_world()
    cam = world.create_entity(Transform(position=(0, 2, 0)), Camera(far=1000))
    world.resource(ActiveCamera).entity = cam
    return world


def _batches_by_key(world, schedule=None):
    """Every batch (in view or not), keyed by what it draws and where."""
    schedule = schedule or default_extraction()
    extract(world, schedule)
    render = next(s for s in schedule.systems if type(s).__name__ == "BatchSystem")
    return render._batches


def test_placed_instances_equal_one_by_one_placement():
    model = _model()
    positions, rotations, scales, atlas = _arrays(500)
    one = _world()
    singles = [
        one.create_entity(
            Transform(position=p, rotation=r, scale=s), MeshRenderer(model, atlas_index=int(a))
        )
        for p, r, s, a in zip(positions, rotations, scales, atlas, strict=True)
    ]
    bulk = _world()
    placed = place_instances(bulk, model, positions, rotations, scales, atlas_index=atlas)
    assert placed.dtype == np.int64 and placed.tolist() == singles
    tick(one, TransformSystem())
    tick(bulk, TransformSystem())
    for a, b in zip(singles, placed.tolist(), strict=True):
        ta, tb = one.component(a, Transform), bulk.component(b, Transform)
        np.testing.assert_array_equal(ta.world_matrix, tb.world_matrix)
        assert bulk.component(b, MeshRenderer) == one.component(a, MeshRenderer)
    batches_one, batches_bulk = _batches_by_key(one), _batches_by_key(bulk)
    assert len(batches_one) > 4  # several cells, two parts
    assert batches_one.keys() == batches_bulk.keys()
    for key, first in batches_one.items():
        second = batches_bulk[key]
        assert second.instance_count == first.instance_count
        np.testing.assert_array_equal(second.rows, first.rows)
        np.testing.assert_array_equal(second.atlas, first.atlas)
        np.testing.assert_array_equal(second.matrices, first.matrices)
        assert second.radius == pytest.approx(first.radius)
    q_one, q_bulk = extract(one), extract(bulk)
    assert q_one.draw_calls == q_bulk.draw_calls
    assert sorted(b.instance_count for b in q_one.batches) == sorted(
        b.instance_count for b in q_bulk.batches
    )


def test_batch_matrices_are_world_times_part_matrix():
    model = _model()
    positions, rotations, scales, _ = _arrays(50, seed=2, spread=10.0)
    world = _world()
    placed = place_instances(world, model, positions, rotations, scales)
    tick(world, TransformSystem())
    batches = _batches_by_key(world)
    store = world.transforms
    for (_, index, _, _), batch in batches.items():
        want = store.world[batch.rows] @ model.parts[index].matrix
        np.testing.assert_allclose(batch.matrices, want, atol=1e-5)
    assert sum(b.instance_count for b in batches.values()) == 2 * len(placed)


def test_defaults_scalar_scales_and_shared_renderers():
    model = _model()
    world = _world()
    positions = np.array([[0.0, 0, -5], [1, 0, -5], [2, 0, -5]])
    placed = place_instances(world, model, positions, scales=np.array([1.0, 2.0, 3.0]))
    tick(world, TransformSystem())
    t = world.component(int(placed[1]), Transform)
    np.testing.assert_array_equal(t.rotation, [0, 0, 0, 1])
    np.testing.assert_array_equal(t.scale, [2, 2, 2])
    np.testing.assert_array_equal(t.world_position, [1, 0, -5])
    renderers = [world.component(int(e), MeshRenderer) for e in placed]
    assert renderers[0] is renderers[1] is renderers[2]  # frozen, so shared
    assert renderers[0].atlas_index == 0 and renderers[0].cast_shadows
    more = place_instances(world, model, positions, scales=0.5, atlas_index=3, cast_shadows=False)
    r = world.component(int(more[0]), MeshRenderer)
    assert r.atlas_index == 3 and not r.cast_shadows
    np.testing.assert_array_equal(world.component(int(more[2]), Transform).scale, [0.5] * 3)
    batches = _batches_by_key(world).values()
    assert any(not b.casts_shadows and b.instance_count == 3 for b in batches)
    assert place_instances(world, model, np.zeros((0, 3))).shape == (0,)


def test_placed_transforms_write_through_to_the_store():
    world = _world()
    placed = place_instances(world, _model(), np.zeros((4, 3)))
    t = world.component(int(placed[2]), Transform)
    t.position[0] = 7.0
    t.parent = int(placed[0])
    assert world.transforms.position[world.transforms.row_of(int(placed[2])), 0] == 7.0
    world.component(int(placed[0]), Transform).position = (0, 1, 0)
    tick(world, TransformSystem())
    np.testing.assert_allclose(t.world_position, [7, 1, 0])


def test_deleting_one_placed_entity():
    model = _model()
    world = _world()
    positions = np.array([[x, 0.0, -10.0] for x in range(10)])
    placed = place_instances(world, model, positions)
    tick(world, TransformSystem())
    schedule = default_extraction()
    before = _batches_by_key(world, schedule)
    assert [b.instance_count for b in before.values()] == [10, 10]
    gone = int(placed[3])
    row = world.transforms.row_of(gone)
    world.delete_entity(gone)
    assert not world.entity_exists(gone)
    tick(world, TransformSystem())
    after = _batches_by_key(world, schedule)
    assert [b.instance_count for b in after.values()] == [9, 9]
    batch = next(iter(after.values()))
    assert row not in batch.rows.tolist()
    xs = sorted(batch.matrices[:, 0, 3].tolist())
    assert xs == [0, 1, 2, 4, 5, 6, 7, 8, 9]
    # the freed row is reused; the rest keep theirs
    again = world.create_entity(Transform(position=(3, 0, -10)), MeshRenderer(model))
    assert world.transforms.row_of(again) == row
    tick(world, TransformSystem())
    assert [b.instance_count for b in _batches_by_key(world, schedule).values()] == [10, 10]


def test_render_system_rebuilds_after_adding_and_removing():
    model = _model()
    world = _world()
    schedule = default_extraction()
    first = place_instances(world, model, np.array([[x, 0.0, -10.0] for x in range(5)]))
    tick(world, TransformSystem())
    batches = _batches_by_key(world, schedule)
    assert [b.instance_count for b in batches.values()] == [5, 5]
    kept = next(iter(batches.values()))
    # one by one into the same cell: the same batches grow
    single = world.create_entity(Transform(position=(9, 0, -10)), MeshRenderer(model))
    place_instances(world, model, np.array([[20.0, 0, -10]]))
    tick(world, TransformSystem())
    batches = _batches_by_key(world, schedule)
    assert [b.instance_count for b in batches.values()] == [7, 7]
    # another cell: new batches beside
    far = place_instances(world, model, np.array([[500.0, 0, -10], [501.0, 0, -10]]))
    tick(world, TransformSystem())
    batches = _batches_by_key(world, schedule)
    assert sorted(b.instance_count for b in batches.values()) == [2, 2, 7, 7]
    # hiding one, changing one's atlas cell, removing a renderer
    hidden = int(first[0])
    renderer = world.component(hidden, MeshRenderer)
    world.add_component(hidden, dataclasses.replace(renderer, visible=False))
    world.add_component(int(first[1]), dataclasses.replace(renderer, atlas_index=2))
    world.remove_component(single, MeshRenderer)
    for entity in far.tolist():
        world.delete_entity(entity)
    tick(world, TransformSystem())
    batches = _batches_by_key(world, schedule)
    assert [b.instance_count for b in batches.values()] == [5, 5]
    batch = next(iter(batches.values()))
    assert batch is not kept
    rows = batch.rows.tolist()
    assert rows == sorted(rows)
    store = world.transforms
    assert store.row_of(hidden) not in rows
    assert batch.atlas[rows.index(store.row_of(int(first[1])))] == 2
    assert sorted(batch.matrices[:, 0, 3].tolist()) == [1, 2, 3, 4, 20]
    # no change: the same batch objects come back
    assert all(
        a is b
        for a, b in zip(batches.values(), _batches_by_key(world, schedule).values(), strict=True)
    )


def test_generations_move_once_per_bulk_placement():
    world = _world()
    before = (world.generation(Transform), world.generation(MeshRenderer))
    place_instances(world, _model(), np.zeros((1000, 3)))
    assert (world.generation(Transform), world.generation(MeshRenderer)) == (
        before[0] + 1,
        before[1] + 1,
    )
    assert len(world.get_components(Transform, MeshRenderer)) == 1000


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"positions": np.zeros((4, 2))}, "positions"),
        ({"positions": np.zeros(12)}, "positions"),
        ({"positions": np.full((4, 3), np.nan)}, "positions"),
        ({"rotations": np.zeros((3, 4))}, "rotations"),
        ({"rotations": np.zeros((4, 3))}, "rotations"),
        ({"scales": np.ones((4, 2))}, "scales"),
        ({"scales": np.ones(5)}, "scales"),
        ({"scales": np.ones((4, 3, 1))}, "scales"),
        ({"atlas_index": np.zeros(3, dtype=int)}, "atlas_index"),
        ({"atlas_index": np.zeros((4, 1), dtype=int)}, "atlas_index"),
        ({"atlas_index": np.full(4, 0.5)}, "atlas_index"),
        ({"atlas_index": -1}, "atlas_index"),
    ],
)
def test_bad_arrays_are_refused_by_name(kwargs, name):
    world = _world()
    arguments = {"positions": np.zeros((4, 3)), **kwargs}
    entities = len(list(world.entities()))
    with pytest.raises(ValueError, match=name):
        place_instances(world, _model(), **arguments)
    assert len(list(world.entities())) == entities  # nothing half made
    assert len(world.transforms) == entities


def test_create_entities_checks_its_columns():
    world = _world()
    model = _model()
    with pytest.raises(ValueError, match="column 0 has 2"):
        world.create_entities(3, [MeshRenderer(model)] * 2)
    with pytest.raises(ValueError, match="positions="):
        world.create_entities(1, [Transform()])
    with pytest.raises(ValueError, match="mixes"):
        world.create_entities(2, [MeshRenderer(model), Transform()])
    with pytest.raises(ValueError, match="count"):
        world.create_entities(-1)
    with pytest.raises(ValueError, match="need positions"):
        world.create_entities(1, [MeshRenderer(model)], scales=np.ones(1))
    # components without transforms, and entities with nothing
    plain = world.create_entities(2, [MeshRenderer(model)] * 2)
    assert not world.has_component(int(plain[0]), Transform)
    empty = world.create_entities(3)
    assert all(world.entity_exists(int(e)) for e in empty)
    assert world.create_entity() == int(empty[-1]) + 1  # ids carry on from the bulk ones


def test_place_instances_refuses_what_is_not_a_model_or_numbers_as_a_mesh_renderer_does():
    with pytest.raises(TypeError, match="Model"):
        place_instances(_world(), _mesh(), np.zeros((1, 3)))
    with pytest.raises(TypeError, match="atlas_index must hold integers"):
        place_instances(_world(), _model(), np.zeros((2, 3)), atlas_index=np.array(["a", "b"]))


def test_the_old_atlas_keyword_still_works_and_warns():
    world = _world()
    with pytest.warns(DeprecationWarning, match="atlas_index="):
        placed = place_instances(world, _model(), np.zeros((2, 3)), atlas=np.array([1, 2]))
    cells = [world.component(int(e), MeshRenderer).atlas_index for e in placed]
    assert cells == [1, 2]
    with pytest.raises(TypeError, match="not both"):
        place_instances(world, _model(), np.zeros((1, 3)), atlas_index=1, atlas=1)


def test_a_hundred_thousand_instances_place_and_batch():
    """Speed is the placement row of ``engine.bench ticks``; this checks the result."""
    world = _world()
    n = 100_000
    rng = np.random.default_rng(1)
    positions = rng.uniform(-300, 300, (n, 3))
    yaw = rng.uniform(0, 2 * math.pi, n)
    rotations = np.stack([np.zeros(n), np.sin(yaw / 2), np.zeros(n), np.cos(yaw / 2)], 1)
    placed = place_instances(world, _model(), positions, rotations, rng.uniform(0.8, 1.2, n))
    assert len(placed) == n
    tick(world, TransformSystem())
    batches = _batches_by_key(world)
    assert sum(b.instance_count for b in batches.values()) == 2 * n
