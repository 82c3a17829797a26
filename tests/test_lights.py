import numpy as np
import pytest

from engine.frame.queue import Batch, Lights
from engine.lights import VISIBLE_LIGHT, assign_lights, light_range
from tests.helpers import triangle_model


def test_light_range_is_where_brightness_falls_to_visible_level():
    color = np.array([[2.0, 1.0, 0.5]])
    attenuation = np.array([[1.0, 0.09, 0.032]])
    d = light_range(color, attenuation)[0]
    c, lin, q = attenuation[0]
    assert 2.0 / (c + lin * d + q * d * d) == pytest.approx(VISIBLE_LIGHT, rel=1e-4)


def test_light_range_without_falloff_is_infinite_and_dim_light_is_zero():
    assert np.isinf(light_range([[1, 1, 1]], [[1, 0, 0]])[0])
    assert light_range([[0.001, 0, 0]], [[1, 0, 0]])[0] == 0


def test_assign_lights_respects_range_and_limit():
    part = triangle_model().parts[0]
    batch = Batch(part.mesh, part.material, np.zeros(1, np.int64), np.eye(4))
    batch.centre, batch.radius = np.zeros(3, np.float32), 1.0
    lights = Lights(
        point_positions=np.array([[x, 0, 0] for x in (2, 50, 5, 3, 4, 6)], np.float32),
        point_colors=np.ones((6, 3), np.float32),
        point_attenuation=np.tile([1, 0.5, 0.5], (6, 1)).astype(np.float32),
    )
    lights.point_range = light_range(lights.point_colors, lights.point_attenuation)
    assign_lights([batch], lights)
    assert batch.lights.tolist() == [0, 3, 4, 2]  # nearest four; the one at 50 m never counts
