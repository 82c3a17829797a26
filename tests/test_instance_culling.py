"""Per-instance culling for secondary views: which instances, which sub-batches, what order."""

import numpy as np

from engine.assets.shapes import box
from engine.batching.instance_culling import InstanceCuller
from engine.frame.queue import Batch
from engine.math.frustum import frustum_planes
from engine.math.matrices import orthographic

MESH = box(1, 1, 1)  # bounding sphere radius sqrt(3)/2 about its centre


def _row(xs, z=0.0) -> Batch:
    """A batch of unit boxes along x at depth ``z``."""
    xs = np.asarray(xs, dtype=np.float64)
    matrices = np.tile(np.eye(4, dtype=np.float32), (len(xs), 1, 1))
    matrices[:, 0, 3], matrices[:, 2, 3] = xs, z
    batch = Batch(MESH, None, np.arange(len(xs)), np.eye(4), matrices, np.zeros(len(xs)))
    batch.centre = np.array([xs.mean(), 0.0, z], np.float32)
    batch.radius, batch.version = float(np.ptp(xs) / 2 + 1), 1
    return batch


def _view(half: float = 10.0) -> np.ndarray:
    """A box view of x, y in [-half, half] looking down -z from z = 50 over 100 m."""
    view = np.eye(4, dtype=np.float32)
    view[2, 3] = -50.0
    return frustum_planes(orthographic(-half, half, -half, half, 0.0, 100.0) @ view)


def test_each_batch_is_kept_whole_cut_to_a_sub_batch_or_dropped():
    inside, split, outside = _row([0, 2, 4]), _row([5, 9, 15, 30]), _row([40, 44])
    picked = InstanceCuller().cull(1, _view(), [inside, split, outside], np.zeros(3), 0.0, 0.0)
    assert inside in picked and len(picked) == 2
    sub = next(b for b in picked if b is not inside)
    assert sub.instance_count == 2 and sorted(sub.matrices[:, 0, 3]) == [5, 9]
    assert not sub.casts_shadows  # sub-batches are only ever drawn into secondary views


def test_picked_batches_come_nearest_first():
    rows = [_row([8], z=-5), _row([-1], z=3), _row([4], z=0)]
    picked = InstanceCuller().cull(1, _view(), rows, np.zeros(3), 0.0, 0.0)
    assert [float(b.centre[0]) for b in picked] == [-1.0, 4.0, 8.0]


def test_instances_under_the_pixel_limit_are_dropped():
    row = _row([1, 9])
    eye = np.array([0.0, 0.0, 0.0])
    # Seen from the origin, the box at 1 m spans far more pixels than the one at 9 m.
    radius = np.sqrt(3) / 2
    pixels = 100.0
    sizes = radius / np.array([1.0, 9.0]) * pixels
    picked = InstanceCuller().cull(1, _view(), [row], eye, pixels, float(sizes.mean()))
    assert len(picked) == 1 and picked[0].instance_count == 1
    assert float(picked[0].matrices[0, 0, 3]) == 1.0


def test_sub_batches_are_kept_while_the_selection_holds_and_dropped_with_it():
    culler, row = InstanceCuller(), _row([5, 9, 15, 30])
    first = culler.cull(1, _view(), [row], np.zeros(3), 0.0, 0.0)[0]
    assert culler.cull(1, _view(), [row], np.zeros(3), 0.0, 0.0)[0] is first  # no re-upload
    assert culler.cull(1, _view(40.0), [row], np.zeros(3), 0.0, 0.0) == [row]  # all in view
    assert (1, row.id) not in culler.subsets
