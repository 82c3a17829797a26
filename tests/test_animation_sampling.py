"""Key-frame sampling (glTF 2.0 samplers) and the vectorised quaternion helpers it rests on."""

import math

import numpy as np
import pytest

from engine.animation import Track, sample, sample_batch, slerp
from engine.animation.quaternions import NLERP_DOT
from engine.math.matrices import quat_from_axis_angle

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])
Y = (0.0, 1.0, 0.0)


def _ref_slerp(q0, q1, u):
    """Textbook slerp, one pair at a time with an explicit angle."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    if np.dot(q0, q1) < 0:
        q1 = -q1
    theta = math.acos(min(1.0, float(np.dot(q0, q1))))
    return (math.sin((1 - u) * theta) * q0 + math.sin(u * theta) * q1) / math.sin(theta)


def _random_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def test_step_holds_the_earlier_key_until_the_next():
    track = Track([0.0, 1.0, 2.0], [[0.0], [10.0], [20.0]], "STEP")
    assert sample(track, 0.0)[0] == 0.0
    assert sample(track, 0.999)[0] == 0.0
    assert sample(track, 1.0)[0] == 10.0
    assert sample(track, 1.5)[0] == 10.0
    assert sample(track, 2.0)[0] == 20.0
    assert sample(track, 5.0)[0] == 20.0


def test_linear_lerps_translation_at_midpoints_and_clamps_outside():
    track = Track([0.0, 2.0, 3.0], [[0.0, 0.0, 0.0], [2.0, 4.0, -6.0], [3.0, 3.0, 3.0]])
    np.testing.assert_array_equal(sample(track, 1.0), [1.0, 2.0, -3.0])
    np.testing.assert_array_equal(sample(track, 2.5), [2.5, 3.5, -1.5])
    np.testing.assert_array_equal(sample(track, -4.0), [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(sample(track, 9.0), [3.0, 3.0, 3.0])
    assert sample(track, 1.0).shape == (3,)


def test_slerp_halfway_to_a_quarter_turn_about_y_is_an_eighth_turn():
    q90 = quat_from_axis_angle(Y, 90.0).astype(np.float64)
    track = Track([0.0, 1.0], [IDENTITY, q90], rotation=True)
    got = sample(track, 0.5)
    np.testing.assert_allclose(got, quat_from_axis_angle(Y, 45.0), atol=1e-6)
    assert abs(np.linalg.norm(got) - 1.0) < 1e-12
    # A plain lerp would give a different (shorter, non-unit before normalising) answer off 0.5.
    np.testing.assert_allclose(sample(track, 0.25), quat_from_axis_angle(Y, 22.5), atol=1e-6)


def test_slerp_takes_the_short_way_when_the_second_quaternion_is_negated():
    q90 = quat_from_axis_angle(Y, 90.0).astype(np.float64)
    for u in (0.1, 0.5, 0.8):
        np.testing.assert_allclose(slerp(IDENTITY, -q90, u), slerp(IDENTITY, q90, u), atol=1e-12)
    np.testing.assert_allclose(slerp(IDENTITY, -q90, 0.5), quat_from_axis_angle(Y, 45.0), atol=1e-6)


def test_nlerp_fast_path_agrees_with_true_slerp_for_nearly_equal_quaternions():
    rng = np.random.default_rng(7)
    q0 = _random_quats(rng, 200)
    axis = rng.normal(size=(200, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    half = rng.uniform(1e-5, 0.03, size=200)  # dot = cos(half) from ~0.99955 to 1
    delta = np.concatenate([axis * np.sin(half)[:, None], np.cos(half)[:, None]], axis=1)
    x0, y0, z0, w0 = q0.T
    x1, y1, z1, w1 = delta.T
    q1 = np.stack(  # q0 * delta: within `half` radians of q0 on the sphere
        [
            w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
            w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
            w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
            w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1,
        ],
        axis=1,
    )
    assert (np.sum(q0 * q1, axis=1) > NLERP_DOT).all()
    u = rng.uniform(size=200)
    got = slerp(q0, q1, u)
    ref = np.array([_ref_slerp(a, b, x) for a, b, x in zip(q0, q1, u, strict=True)])
    np.testing.assert_allclose(got, ref, atol=1e-6)


def test_slerp_matches_an_explicit_angle_reference_over_random_quaternions():
    rng = np.random.default_rng(16)
    q0, q1 = _random_quats(rng, 500), _random_quats(rng, 500)
    u = rng.uniform(size=500)
    got = slerp(q0, q1, u)
    ref = np.array([_ref_slerp(a, b, x) for a, b, x in zip(q0, q1, u, strict=True)])
    np.testing.assert_allclose(got, ref, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(got, axis=1), 1.0, atol=1e-12)
    # Arbitrary leading shapes broadcast: (5, 100, 4) against u (5, 1).
    shaped = slerp(q0.reshape(5, 100, 4), q1.reshape(5, 100, 4), u[:5, None])
    np.testing.assert_allclose(shaped[2, 7], _ref_slerp(q0[207], q1[207], u[2]), atol=1e-9)


def test_cubicspline_with_zero_tangents_hits_keys_and_is_smooth_between():
    v = np.array([[0.0, 1.0], [4.0, -2.0], [5.0, 5.0]])
    zero = np.zeros_like(v)
    track = Track([0.0, 1.0, 3.0], np.stack([zero, v, zero], axis=1), "CUBICSPLINE")
    for time, key in zip((0.0, 1.0, 3.0), v, strict=True):
        np.testing.assert_allclose(sample(track, time), key, atol=1e-12)
    np.testing.assert_allclose(sample(track, 0.5), (v[0] + v[1]) / 2, atol=1e-12)
    np.testing.assert_allclose(sample(track, 2.0), (v[1] + v[2]) / 2, atol=1e-12)
    # Hermite basis at s=0.25 with zero tangents: weights 27/32 and 5/32.
    np.testing.assert_allclose(sample(track, 0.25), v[0] * 27 / 32 + v[1] * 5 / 32, atol=1e-12)
    # glTF's flat (3K, C) accessor layout means the same track.
    flat = Track([0.0, 1.0, 3.0], np.stack([zero, v, zero], axis=1).reshape(9, 2), "CUBICSPLINE")
    np.testing.assert_allclose(sample(flat, 0.25), sample(track, 0.25), atol=0)


def test_cubicspline_with_line_slope_tangents_reproduces_the_line():
    times = np.array([0.0, 0.5, 2.0, 2.25])
    slope, offset = np.array([3.0, -1.0, 0.5]), np.array([1.0, 2.0, -4.0])
    v = offset + times[:, None] * slope
    tangents = np.broadcast_to(slope, v.shape)
    track = Track(times, np.stack([tangents, v, tangents], axis=1), "CUBICSPLINE")
    for t in np.linspace(0.0, 2.25, 37):
        np.testing.assert_allclose(sample(track, t), offset + t * slope, atol=1e-12)


def test_cubicspline_rotation_is_renormalised():
    q0, q1 = IDENTITY, quat_from_axis_angle(Y, 120.0).astype(np.float64)
    zero = np.zeros(4)
    track = Track([0.0, 1.0], [[zero, q0, zero], [zero, q1, zero]], "CUBICSPLINE", rotation=True)
    assert abs(np.linalg.norm(sample(track, 0.5)) - 1.0) < 1e-12
    unnormalised = Track([0.0, 1.0], [[zero, q0, zero], [zero, q1, zero]], "CUBICSPLINE")
    assert np.linalg.norm(sample(unnormalised, 0.5)) < 0.99


def test_a_single_key_is_returned_for_any_time():
    for interp in ("STEP", "LINEAR"):
        track = Track([0.7], [[1.0, 2.0]], interp)
        for t in (-3.0, 0.7, 100.0):
            np.testing.assert_array_equal(sample(track, t), [1.0, 2.0])
    cubic = Track([0.7], [[[9.0], [3.0], [9.0]]], "CUBICSPLINE")
    np.testing.assert_array_equal(sample(cubic, 5.0), [3.0])


@pytest.mark.parametrize(
    ("interpolation", "rotation"),
    [
        ("STEP", False),
        ("LINEAR", False),
        ("LINEAR", True),
        ("CUBICSPLINE", False),
        ("CUBICSPLINE", True),
    ],
)
def test_sample_batch_equals_sampling_each_joint_and_time(interpolation, rotation):
    rng = np.random.default_rng(3)
    joints, keys, n = 50, 6, 7
    times = np.cumsum(rng.uniform(0.1, 1.0, size=keys))
    c = 4 if rotation else 3
    shape = (joints, keys, 3, c) if interpolation == "CUBICSPLINE" else (joints, keys, c)
    values = rng.normal(size=shape)
    if rotation:
        values /= np.linalg.norm(values, axis=-1, keepdims=True)
    t = np.concatenate(
        [[times[0] - 1.0, times[-1] + 1.0, times[2]], rng.uniform(times[0], times[-1], size=n - 3)]
    )
    got = sample_batch(times, values, t, interpolation, rotation)
    assert got.shape == (n, joints, c)
    for j in range(joints):
        track = Track(times, values[j], interpolation, rotation)
        for i in range(n):
            np.testing.assert_allclose(got[i, j], sample(track, t[i]), atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"times": [0.0, 2.0, 1.0]}, "strictly increasing"),
        ({"times": [0.0, 1.0, 1.0]}, "strictly increasing"),
        ({"times": [0.0, float("nan"), 2.0]}, "finite"),
        ({"times": []}, "non-empty"),
        ({"values": np.zeros((2, 3))}, "values shape"),
        ({"values": np.zeros((3, 3, 3))}, "values shape"),
        ({"interpolation": "BEZIER"}, "unknown interpolation"),
        ({"rotation": True}, "quaternions"),
        ({"interpolation": "CUBICSPLINE"}, "values shape"),
    ],
)
def test_bad_input_raises_a_value_error_naming_the_problem(kwargs, message):
    args = {"times": [0.0, 1.0, 2.0], "values": np.zeros((3, 3))} | kwargs
    with pytest.raises(ValueError, match=message):
        Track(**args)


def test_sample_batch_validates_too():
    with pytest.raises(ValueError, match="values shape"):
        sample_batch([0.0, 1.0], np.zeros((2, 3)), [0.5])  # missing the joint axis
    with pytest.raises(ValueError, match="strictly increasing"):
        sample_batch([1.0, 0.0], np.zeros((1, 2, 3)), [0.5])
    with pytest.raises(ValueError, match="sample times must be finite"):
        sample_batch([0.0, 1.0], np.zeros((1, 2, 3)), [float("nan")])


def test_cubicspline_uses_out_tangent_of_the_earlier_key_and_in_tangent_of_the_later():
    # Only b_0 (key 0's out-tangent) and a_1 (key 1's in-tangent) enter; the 100s must not.
    keys = [[[100.0], [0.0], [1.0]], [[-2.0], [0.0], [100.0]]]
    track = Track([0.0, 2.0], keys, "CUBICSPLINE")
    # s = 0.5, td = 2: (s^3 - 2s^2 + s) * td * 1 + (s^3 - s^2) * td * -2 = 0.25 + 0.5
    np.testing.assert_allclose(sample(track, 1.0), [0.75], atol=1e-12)
