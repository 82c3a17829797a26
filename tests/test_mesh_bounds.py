import numpy as np
import pytest

from engine.assets.mesh import MeshData


def _mesh(positions):
    n = len(positions)
    return MeshData(positions, np.zeros((n, 3)), np.zeros((n, 2)), np.arange(n - n % 3))


def test_bounds_are_worked_out_once_and_again_for_new_positions():
    mesh = _mesh(np.array([[0, 0, 0], [2, 0, 0], [0, 4, 0]], np.float32))
    centre, radius = mesh.bounds()
    assert np.allclose(centre, [1, 2, 0]) and radius == pytest.approx(np.sqrt(5))
    assert mesh.bounds()[0] is centre  # shared, not recomputed
    with pytest.raises(ValueError):
        centre += 1  # so read-only
    mesh.positions = np.array([[0, 0, 0], [0, 0, 6], [0, 0, 0]], np.float32)
    assert np.allclose(mesh.bounds()[0], [0, 0, 3]) and mesh.bounds()[1] == pytest.approx(3)


def test_an_empty_mesh_has_a_point_for_bounds():
    centre, radius = _mesh(np.zeros((0, 3), np.float32)).bounds()
    assert radius == 0.0 and not centre.any()
