"""Quaternions (x, y, z, w, the order glTF and Transform store them), one home for each.

Every function takes arrays of any leading shape (..., 4) or (..., 3, 3) and does one numpy
pass, so a loader decomposing thousands of animation keys or a skeleton posing hundreds of
joints needs no Python loop; a single quaternion is just the case with no leading shape.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def quat_normalize(q: np.ndarray) -> np.ndarray:
    """Unit quaternions of ``q`` (..., 4); a zero quaternion becomes the identity, not NaN."""
    q = np.asarray(q, dtype=np.float64)
    norm = np.linalg.norm(q, axis=-1, keepdims=True)
    identity = np.zeros_like(q)
    identity[..., 3] = 1.0
    tiny = norm <= 1e-12
    return np.where(tiny, identity, q / np.where(tiny, 1.0, norm))


def axis_angle_quat(axis: Sequence[float] | np.ndarray, radians: float | np.ndarray) -> np.ndarray:
    """Quaternions (..., 4), float64, turning ``radians`` (a number or an array) about
    ``axis`` (normalised here). The one axis-angle builder; the degrees form that Transforms
    are given is :func:`quat_from_axis_angle`."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    half = np.asarray(radians, dtype=np.float64)[..., None] / 2.0
    return np.concatenate([a * np.sin(half), np.cos(half)], axis=-1)


def quat_from_axis_angle(
    axis: Sequence[float] | np.ndarray, angle_deg: float | np.ndarray
) -> np.ndarray:
    """Quaternion (x, y, z, w), float32 as a Transform stores it, rotating by ``angle_deg``
    about ``axis``; an array of angles gives (..., 4)."""
    return axis_angle_quat(axis, np.radians(angle_deg)).astype(np.float32)


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton products a * b (..., 4), broadcast: rotate by b, then by a. The result keeps
    the inputs' precision (float32 at least). One pair, what cameras and spawning multiply
    per call, takes a scalar path: the stacked one costs twice as much for a single product."""
    a = np.asarray(a)
    b = np.asarray(b)
    dtype = np.result_type(a, b, np.float32)
    a = a.astype(dtype, copy=False)
    b = b.astype(dtype, copy=False)
    if a.ndim == 1 and b.ndim == 1:
        ax, ay, az, aw = a
        bx, by, bz, bw = b
        stack = np.array
    else:
        ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
        bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
        stack = _stack_last
    return stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        dtype=dtype,
    )


def _stack_last(parts: list[np.ndarray], dtype: np.dtype) -> np.ndarray:
    return np.stack(parts, axis=-1).astype(dtype, copy=False)


def write_rotation(q: np.ndarray, out: np.ndarray) -> None:
    """Write the rotation matrices of quaternions ``q`` (..., 4; normalised here, a zero one
    giving the identity) into ``out[..., :3, :3]``: the shared core of
    :func:`quat_to_matrix` and ``compose_matrices``, which fill a 4x4 in place."""
    q = q / np.maximum(np.linalg.norm(q, axis=-1, keepdims=True), 1e-12)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out[..., 0, 0] = 1 - 2 * (y * y + z * z)
    out[..., 0, 1] = 2 * (x * y - z * w)
    out[..., 0, 2] = 2 * (x * z + y * w)
    out[..., 1, 0] = 2 * (x * y + z * w)
    out[..., 1, 1] = 1 - 2 * (x * x + z * z)
    out[..., 1, 2] = 2 * (y * z - x * w)
    out[..., 2, 0] = 2 * (x * z - y * w)
    out[..., 2, 1] = 2 * (y * z + x * w)
    out[..., 2, 2] = 1 - 2 * (x * x + y * y)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3), float64, of quaternions (..., 4), normalised first."""
    q = np.asarray(q, dtype=np.float64)
    out = np.empty((*q.shape[:-1], 3, 3))
    write_rotation(q, out)
    return out


def quat_from_matrix(r: np.ndarray) -> np.ndarray:
    """Unit quaternions (..., 4), float64, w >= 0, of rotation matrices (..., 3, 3) or the
    top-left of (..., 4, 4). Shepperd's method: each is worked out from whichever of w, x, y,
    z is largest, so no division by a vanishing term loses precision (half turns included)."""
    r = np.asarray(r, dtype=np.float64)[..., :3, :3]
    m00, m11, m22 = r[..., 0, 0], r[..., 1, 1], r[..., 2, 2]
    d21 = r[..., 2, 1] - r[..., 1, 2]
    d02 = r[..., 0, 2] - r[..., 2, 0]
    d10 = r[..., 1, 0] - r[..., 0, 1]
    s01 = r[..., 0, 1] + r[..., 1, 0]
    s02 = r[..., 0, 2] + r[..., 2, 0]
    s12 = r[..., 1, 2] + r[..., 2, 1]
    candidates = np.stack(
        [
            np.stack([d21, d02, d10, 1.0 + m00 + m11 + m22], axis=-1),
            np.stack([1.0 + m00 - m11 - m22, s01, s02, d21], axis=-1),
            np.stack([s01, 1.0 - m00 + m11 - m22, s12, d02], axis=-1),
            np.stack([s02, s12, 1.0 - m00 - m11 + m22, d10], axis=-1),
        ]
    )
    pick = np.argmax(np.stack([m00 + m11 + m22, m00, m11, m22]), axis=0)
    q = np.take_along_axis(candidates, pick[None, ..., None], axis=0)[0]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., 3:] < 0.0, -q, q)
