"""Which mesh a caster draws into each shadow cascade."""

import numpy as np

from engine.frame.queue import Batch
from engine.render.passes.shadow import caster_mesh
from tests.helpers import tree_model


def _batch(palettes: np.ndarray | None) -> tuple[Batch, object]:
    part = tree_model().parts[0]
    rows = np.zeros(1, np.int64)
    batch = Batch(part.mesh, part.material, rows, part.matrix, lod_mesh=part.lod_mesh)
    batch.palettes = palettes
    return batch, part


def test_a_still_caster_keeps_its_mesh_in_the_first_cascade_only():
    batch, part = _batch(None)
    assert caster_mesh(batch, 0) is part.mesh
    assert caster_mesh(batch, 1) is part.lod_mesh


def test_a_skinned_caster_draws_its_stand_in_in_every_cascade_unless_stand_ins_are_off():
    batch, part = _batch(np.zeros((1, 2, 3, 4), np.float32))
    assert caster_mesh(batch, 0) is part.lod_mesh
    assert caster_mesh(batch, 1) is part.lod_mesh
    assert caster_mesh(batch, 0, stand_ins=False) is part.mesh
