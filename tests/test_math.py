"""Properties of engine.math's quaternions and transforms, and agreement with the copies
they replaced (the glTF and COLLADA loaders' and the camera's own), kept here as references."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from engine.math.matrices import quat_look_at
from engine.math.quaternions import (
    axis_angle_quat,
    quat_from_axis_angle,
    quat_from_matrix,
    quat_multiply,
    quat_normalize,
    quat_to_matrix,
)
from engine.math.transforms import compose_matrices, decompose

finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)


def _away_from_zero(q: np.ndarray) -> np.ndarray:
    """Rows too short to be a rotation (hypothesis starts from zeros) get w = 1 added,
    rather than being filtered out, which would fail hypothesis's health check."""
    short = np.linalg.norm(q, axis=-1, keepdims=True) <= 0.1
    return np.where(short, q + np.array([0.0, 0.0, 0.0, 1.0]), q)


quats = arrays(np.float64, 4, elements=finite).map(_away_from_zero)
vectors = arrays(np.float64, 3, elements=st.floats(-100.0, 100.0))
scales = arrays(np.float64, 3, elements=st.floats(0.05, 20.0))


def _same_rotation(a: np.ndarray, b: np.ndarray, atol: float = 1e-9) -> bool:
    """q and -q are one rotation."""
    return bool(np.allclose(a, b, atol=atol) or np.allclose(a, -b, atol=atol))


def _old_gltf_quaternion(m: np.ndarray) -> np.ndarray:
    """gltf_animation._quaternion before the move: scalar Shepperd, trace tested first."""
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * np.sqrt(1.0 + trace)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    elif m[0, 0] >= m[1, 1] and m[0, 0] >= m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] >= m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
    return quat_normalize(np.array(q))


def _old_gltf_decompose(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """gltf_animation.decompose before the move: one matrix, SVD nearest rotation."""
    translation = matrix[:3, 3].astype(np.float64)
    basis = matrix[:3, :3].astype(np.float64)
    scale = np.linalg.norm(basis, axis=0)
    if np.linalg.det(basis) < 0.0:
        scale[0] = -scale[0]
    safe = np.where(np.abs(scale) > 1e-12, scale, 1.0)
    u, _, vt = np.linalg.svd(basis / safe)
    rotation = u @ vt
    if np.linalg.det(rotation) < 0.0:
        u[:, -1] = -u[:, -1]
        rotation = u @ vt
    return translation, _old_gltf_quaternion(rotation), scale


def _old_collada_decompose(m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """collada_animation.decompose before the move: the scaled-out basis taken as the
    rotation as it is (no SVD); its quaternion code was the argmax Shepperd that
    quat_from_matrix now is."""
    basis = m[:3, :3]
    scale = np.linalg.norm(basis, axis=0)
    if np.linalg.det(basis) < 0.0:
        scale[0] = -scale[0]
    return m[:3, 3].copy(), quat_from_matrix(basis / scale), scale


def _old_gltf_quaternion_matrix(q: np.ndarray) -> np.ndarray:
    """gltf._quaternion_matrix before the move."""
    norm = float(np.linalg.norm(q))
    x, y, z, w = q / norm if norm > 1e-12 else (0.0, 0.0, 0.0, 1.0)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _old_camera_quaternion(m: np.ndarray) -> np.ndarray:
    """matrices.quat_from_matrix before the move: scalar, trace > 0 tested first, float32."""
    r = m[:3, :3]
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s]
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4, (r[1, 0] - r[0, 1]) / s]
    quat = np.array(q) / np.linalg.norm(q)
    return (quat if quat[3] >= 0 else -quat).astype(np.float32)


def _old_gait_quat(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    half = 0.5 * angle
    return np.array([*(np.asarray(axis, dtype=np.float64) * math.sin(half)), math.cos(half)])


def _trs(t: np.ndarray, q: np.ndarray, s: np.ndarray) -> np.ndarray:
    return compose_matrices(t[None], q[None], s[None], np.float64)[0]


@given(quats)
def test_matrix_to_quaternion_round_trips(q: np.ndarray) -> None:
    unit = q / np.linalg.norm(q)
    back = quat_from_matrix(quat_to_matrix(q))
    assert back[3] >= 0.0
    assert np.isclose(np.linalg.norm(back), 1.0)
    assert _same_rotation(back, unit)
    np.testing.assert_allclose(quat_to_matrix(back), quat_to_matrix(q), atol=1e-12)


@given(st.sampled_from([(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 1.0, 1.0)]))
def test_half_turns_keep_their_axis(axis: tuple[float, float, float]) -> None:
    """A half turn has w = 0 and a trace of -1: the case the trace-only formula loses."""
    q = axis_angle_quat(axis, math.pi)
    assert _same_rotation(quat_from_matrix(quat_to_matrix(q)), q, atol=1e-12)


@given(vectors, quats, scales, st.booleans())
def test_decompose_inverts_compose(
    t: np.ndarray, q: np.ndarray, s: np.ndarray, mirror: bool
) -> None:
    if mirror:
        s = s * [-1.0, 1.0, 1.0]
    dt, dq, ds = decompose(_trs(t, q, s))
    np.testing.assert_allclose(dt, t, atol=1e-9)
    np.testing.assert_allclose(ds, s, rtol=1e-9)
    assert _same_rotation(dq, q / np.linalg.norm(q), atol=1e-7)


@given(vectors, quats, scales, st.booleans())
def test_decompose_agrees_with_the_loaders_old_ones(
    t: np.ndarray, q: np.ndarray, s: np.ndarray, mirror: bool
) -> None:
    if mirror:
        s = s * [1.0, -1.0, 1.0]
    m = _trs(t, q, s)
    new = decompose(m)
    for old in (_old_gltf_decompose(m), _old_collada_decompose(m)):
        np.testing.assert_allclose(new[0], old[0], atol=1e-12)
        np.testing.assert_allclose(new[2], old[2], rtol=1e-12)
        assert _same_rotation(new[1], old[1], atol=1e-7)


@settings(max_examples=25)
@given(arrays(np.float64, (6, 4), elements=finite).map(_away_from_zero))
def test_batches_give_what_one_at_a_time_gives(qs: np.ndarray) -> None:
    batched = quat_from_matrix(quat_to_matrix(qs.reshape(2, 3, 4)))
    assert batched.shape == (2, 3, 4)
    for got, q in zip(batched.reshape(-1, 4), qs, strict=True):
        np.testing.assert_array_equal(got, quat_from_matrix(quat_to_matrix(q)))
    m = compose_matrices(qs[:, :3], qs, np.ones((6, 3)), np.float64)
    t, r, s = decompose(m.reshape(3, 2, 4, 4))
    assert t.shape == (3, 2, 3) and r.shape == (3, 2, 4) and s.shape == (3, 2, 3)
    np.testing.assert_allclose(r.reshape(-1, 4), decompose(m)[1], atol=1e-12)


@given(quats)
def test_matrix_to_quaternion_agrees_with_the_old_copies(q: np.ndarray) -> None:
    m = quat_to_matrix(q)
    new = quat_from_matrix(m)
    assert _same_rotation(new, _old_gltf_quaternion(m), atol=1e-12)
    assert _same_rotation(new.astype(np.float32), _old_camera_quaternion(m), atol=1e-6)


@given(quats)
def test_quaternion_to_matrix_agrees_with_the_gltf_loaders_old_one(q: np.ndarray) -> None:
    np.testing.assert_array_equal(quat_to_matrix(q), _old_gltf_quaternion_matrix(q))


def test_a_zero_quaternion_is_the_identity() -> None:
    np.testing.assert_array_equal(quat_to_matrix(np.zeros(4)), np.eye(3))
    np.testing.assert_array_equal(quat_normalize(np.zeros((2, 4))), [[0, 0, 0, 1]] * 2)


@given(quats, quats)
def test_the_product_composes_rotations(a: np.ndarray, b: np.ndarray) -> None:
    np.testing.assert_allclose(
        quat_to_matrix(quat_multiply(a, b)),
        quat_to_matrix(a) @ quat_to_matrix(b),
        atol=1e-9,
    )
    assert quat_multiply(a.astype(np.float32), b.astype(np.float32)).dtype == np.float32


@given(st.floats(-20.0, 20.0), st.sampled_from([(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]))
def test_axis_angle_agrees_with_the_gaits_old_helper(angle: float, axis) -> None:
    np.testing.assert_array_equal(axis_angle_quat(axis, angle), _old_gait_quat(axis, angle))
    np.testing.assert_allclose(
        quat_from_axis_angle(axis, math.degrees(angle)), _old_gait_quat(axis, angle), atol=1e-6
    )


def test_axis_angle_takes_an_array_of_angles() -> None:
    out = quat_from_axis_angle((0.0, 2.0, 0.0), np.array([0.0, 90.0, 180.0]))
    assert out.dtype == np.float32 and out.shape == (3, 4)
    np.testing.assert_allclose(out[1], [0, math.sqrt(0.5), 0, math.sqrt(0.5)], atol=1e-7)


@pytest.mark.parametrize("target", [(0, 0, -5), (3, 1, 2), (0, -4, 0.01), (-1, 0, 0)])
def test_look_at_rotation_points_minus_z_at_the_target(target) -> None:
    eye = np.array([0.5, 1.0, 0.0])
    q = quat_look_at(eye, target)
    assert q.dtype == np.float32 and q[3] >= 0.0
    forward = -quat_to_matrix(q)[:, 2]
    want = np.asarray(target, float) - eye
    np.testing.assert_allclose(forward, want / np.linalg.norm(want), atol=1e-6)
