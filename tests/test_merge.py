"""Merged draws: a view's pieces of batches joined where they draw alike (no GL)."""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import Material
from engine.assets.shapes import box, transform_matrix
from engine.batching.instance_culling import InstanceCuller
from engine.batching.merge import DrawMerger, Piece
from engine.frame.queue import Batch

MESH, MATERIAL = box(1.0, 1.0, 1.0), Material(name="crate")
EYE = np.zeros(3)


def _batch(zs, lights=(), mesh=MESH) -> Batch:
    matrices = np.stack([transform_matrix((0.0, 0.0, -z), 0.0, 1.0) for z in zs])
    rows = np.arange(len(zs))
    batch = Batch(mesh, MATERIAL, rows, np.eye(4, dtype=np.float32))
    batch.matrices = matrices.astype(np.float32)
    batch.atlas = np.zeros(len(zs), np.float32)
    batch.centre = np.array([0.0, 0.0, -float(np.mean(zs))], np.float32)
    batch.radius = float(np.ptp(zs)) / 2 + 1.0
    batch.lights = np.array(lights, np.int64)
    batch.version = 1
    return batch


def _merge(merger, pieces, vertex_distance=30.0, lights=2):
    return merger.merge(InstanceCuller(), pieces, EYE, vertex_distance, lights)


def test_pieces_that_draw_alike_become_one_batch_nearest_first_with_their_lights():
    near, far = _batch([20.0, 10.0], lights=(1,)), _batch([50.0, 40.0, 60.0], lights=(0,))
    mask = np.array([True, False, True])
    [drawn] = _merge(DrawMerger(), [Piece(near, gap=5.0), Piece(far, mask, gap=5.0)])
    assert [round(-float(z)) for z in drawn.matrices[:, 2, 3]] == [10, 20, 50, 60]
    assert drawn.lights.tolist() == [0, 1]  # every light that reaches a piece
    assert drawn.mesh is MESH and drawn.instance_count == 4


def test_a_merged_batch_is_kept_while_its_pieces_are_and_refreshed_in_place():
    merger = DrawMerger()
    a, b = _batch([10.0]), _batch([12.0])
    [first] = _merge(merger, [Piece(a), Piece(b)])
    version = first.version
    [again] = _merge(merger, [Piece(a), Piece(b)])
    assert again is first and again.version == version  # nothing to upload
    a.version += 1  # a member moved
    [moved] = _merge(merger, [Piece(a), Piece(b)])
    assert moved is first and moved.version == version + 1  # the same buffer, rewritten


def test_a_whole_batch_alone_is_drawn_as_it_is():
    a = _batch([10.0])
    assert _merge(DrawMerger(), [Piece(a)]) == [a]


def test_levels_fade_bands_shadow_bands_and_skinned_batches_stay_apart():
    a, b, c, d = (_batch([z]) for z in (10.0, 11.0, 12.0, 13.0))
    e, f = _batch([14.0]), _batch([15.0])
    e.palettes = np.zeros((1, 1, 3, 4), np.float32)
    pieces = [
        Piece(a, gap=5.0),
        Piece(b, far=True, gap=5.0),
        Piece(c, fade=(-np.inf, 45.0), gap=5.0),
        Piece(d, gap=50.0),  # past the vertex-shadow distance
        Piece(e, gap=5.0),
        Piece(f, gap=5.0),  # merges with a
    ]
    drawn = _merge(DrawMerger(), pieces)
    assert len(drawn) == 5
    assert sorted(b.instance_count for b in drawn) == [1, 1, 1, 1, 2]


def test_with_more_lights_than_a_draw_takes_pieces_merge_only_with_the_same_lights():
    a, b = _batch([10.0], lights=(0,)), _batch([11.0], lights=(5,))
    assert len(_merge(DrawMerger(), [Piece(a), Piece(b)], lights=8)) == 2
    assert len(_merge(DrawMerger(), [Piece(a), Piece(b)], lights=4)) == 1


def test_a_merge_of_far_pieces_keeps_their_nearest_gap_not_its_wide_bounds():
    """Trees 50 m away on both sides of the eye: the merge's sphere holds the eye, but its
    draw must still be shaded as far (vertex shadows, stand-in tests by the real gap)."""
    ahead, behind = _batch([50.0]), _batch([-50.0])
    [drawn] = _merge(DrawMerger(), [Piece(ahead, gap=49.0), Piece(behind, gap=49.0)])
    assert drawn.instance_count == 2
    assert drawn.radius > 50.0  # the bounds reach past the eye...
    assert drawn.gap == 49.0  # ...the pieces do not


def test_a_whole_batch_alone_at_another_level_is_drawn_at_that_level():
    """A reflection marks whole batches far by its own, nearer, LOD distance."""
    a = _batch([30.0])
    [drawn] = _merge(DrawMerger(), [Piece(a, far=True, gap=29.0)])
    assert drawn is not a and drawn.far and drawn.instance_count == 1
    assert not a.far  # the main view's batch is untouched
