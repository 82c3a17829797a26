"""Level-of-detail budgets and statistical occlusion: the dense forest's two savings."""

import math

import numpy as np

from engine.batching.coverage import COVERAGE_LAYERS, hidden_behind_nearer
from engine.batching.detail import EDGE_STEP, budgeted_edges
from engine.math.matrices import look_at, perspective
from engine.quality import QualitySettings

SIZE = (320, 180)
FULL, COARSE = QualitySettings().full_detail_budget, QualitySettings().stand_in_budget


def _screen():
    projection = perspective(60.0, SIZE[0] / SIZE[1], 0.1, 1000.0)
    view = look_at(np.zeros(3), np.array([0.0, 0.0, -1.0]))
    return (projection @ view).astype(np.float64), float(projection[1, 1]), SIZE


def test_a_sparse_view_keeps_the_configured_distances():
    gap = np.linspace(0.0, 300.0, FULL // 2)
    assert budgeted_edges(gap, 60.0, 120.0, FULL, COARSE) == (60.0, 120.0)
    assert budgeted_edges(gap, math.inf, math.inf, FULL, COARSE) == (math.inf, math.inf)


def test_a_dense_view_draws_its_meshes_nearer_in_steps():
    rng = np.random.default_rng(1)
    gap = np.sqrt(rng.uniform(0.0, 300.0**2, 200_000))  # even over a disc: dense near
    lod, impostor = budgeted_edges(gap, 60.0, 120.0, FULL, COARSE)
    assert lod < 60.0 and impostor < 120.0
    assert lod % EDGE_STEP == 0 and impostor % EDGE_STEP == 0
    assert impostor >= lod + EDGE_STEP
    assert np.sum(gap < lod) <= FULL  # about the budget, never more
    assert np.sum(gap < impostor) <= FULL + COARSE


def test_instances_behind_a_wall_of_nearer_ones_are_hidden_and_the_first_rows_are_not():
    depths = np.arange(10.0, 410.0, 1.0)  # one tree a metre straight ahead, nearest first
    centres = np.column_stack([np.zeros_like(depths), np.zeros_like(depths), -depths])
    radii = np.full(len(depths), 3.0)
    hidden = hidden_behind_nearer(centres, radii, depths - 3.0, *_screen())
    assert not hidden[: int(COVERAGE_LAYERS)].any()  # nothing hides the first few
    assert hidden[-100:].all()  # far behind many layers


def test_a_lone_far_instance_and_off_screen_ones_stay():
    centres = np.array([[0.0, 0.0, -300.0], [500.0, 0.0, -10.0], [0.0, 0.0, 10.0]])
    radii = np.array([3.0, 3.0, 3.0])
    gap = np.linalg.norm(centres, axis=1) - radii
    assert not hidden_behind_nearer(centres, radii, gap, *_screen()).any()
