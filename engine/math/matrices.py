"""Camera matrices and orientations, column-vector convention (clip = P @ V @ M @ p)."""

from __future__ import annotations

import math

import numpy as np

# The quaternion builders live in engine.math.quaternions; many callers name them from here.
from engine.math.quaternions import quat_from_axis_angle, quat_from_matrix, quat_multiply

__all__ = [
    "forward_from_yaw_pitch",
    "look_at",
    "orthographic",
    "perspective",
    "quat_from_axis_angle",
    "quat_from_matrix",
    "quat_from_yaw_pitch",
    "quat_look_at",
    "quat_multiply",
    "view_from_world",
    "yaw_pitch_from_quat",
]


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """OpenGL perspective projection (depth -1..1)."""
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    m = np.zeros((4, 4), dtype=np.float32)
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def orthographic(
    left: float, right: float, bottom: float, top: float, near: float, far: float
) -> np.ndarray:
    m = np.eye(4, dtype=np.float32)
    m[0, 0] = 2.0 / (right - left)
    m[1, 1] = 2.0 / (top - bottom)
    m[2, 2] = -2.0 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray | None = None) -> np.ndarray:
    """View matrix of a camera at ``eye`` looking at ``target``."""
    eye = np.asarray(eye, dtype=np.float64)
    up = np.array([0.0, 1.0, 0.0]) if up is None else np.asarray(up, dtype=np.float64)
    forward = np.asarray(target, dtype=np.float64) - eye
    forward /= max(np.linalg.norm(forward), 1e-12)
    if abs(float(np.dot(forward, up))) > 0.999:
        up = np.array([0.0, 0.0, 1.0])
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = right, true_up, -forward
    m[:3, 3] = -m[:3, :3] @ eye
    return m.astype(np.float32)


def quat_look_at(
    eye: np.ndarray, target: np.ndarray, up: tuple[float, float, float] = (0.0, 1.0, 0.0)
) -> np.ndarray:
    """Rotation (x, y, z, w) that turns an object at ``eye`` so its -Z (where a camera looks)
    points at ``target`` and its +Y leans towards ``up``. Looking straight along ``up`` the
    roll is taken from world +Z instead; ``eye == target`` is refused."""
    forward = np.asarray(target, dtype=np.float64) - np.asarray(eye, dtype=np.float64)
    length = np.linalg.norm(forward)
    if not length > 1e-9:
        raise ValueError(f"cannot look at {tuple(map(float, target))} from the same place")
    forward /= length
    up_v = np.asarray(up, dtype=np.float64)
    if not np.linalg.norm(up_v) > 0:
        raise ValueError(f"up must be a non-zero vector, got {up!r}")
    up_v = up_v / np.linalg.norm(up_v)
    if abs(float(np.dot(forward, up_v))) > 0.999:
        up_v = np.array([0.0, 0.0, 1.0]) if abs(forward[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    right = np.cross(forward, up_v)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    return quat_from_matrix(np.column_stack([right, true_up, -forward])).astype(np.float32)


def yaw_pitch_from_quat(q: np.ndarray) -> tuple[float, float]:
    """The yaw and pitch (degrees) whose :func:`quat_from_yaw_pitch` looks the way ``q``
    does (its roll dropped): the inverse of :func:`forward_from_yaw_pitch`."""
    x, y, z, w = (float(v) for v in q)
    # The rotated -Z axis: the third column of the rotation matrix, negated.
    fx = -(2.0 * (x * z + w * y))
    fy = -(2.0 * (y * z - w * x))
    fz = -(1.0 - 2.0 * (x * x + y * y))
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, fy))))
    yaw = math.degrees(math.atan2(-fx, -fz))
    return yaw, pitch


def quat_from_yaw_pitch(yaw_deg: float, pitch_deg: float) -> np.ndarray:
    """Rotation of a camera that turned ``yaw`` about world Y, then ``pitch`` about its X."""
    return quat_multiply(
        quat_from_axis_angle((0.0, 1.0, 0.0), yaw_deg),
        quat_from_axis_angle((1.0, 0.0, 0.0), pitch_deg),
    )


def forward_from_yaw_pitch(yaw_deg: float, pitch_deg: float) -> np.ndarray:
    """Unit view direction for yaw/pitch in degrees (yaw 0, pitch 0 looks down -Z)."""
    yaw, pitch = math.radians(yaw_deg), math.radians(pitch_deg)
    return np.array(
        [-math.sin(yaw) * math.cos(pitch), math.sin(pitch), -math.cos(yaw) * math.cos(pitch)],
        dtype=np.float32,
    )


def view_from_world(world: np.ndarray) -> np.ndarray:
    """View matrix of a camera whose world matrix is ``world`` (scale ignored)."""
    rot = world[:3, :3].astype(np.float64)
    rot = rot / np.maximum(np.linalg.norm(rot, axis=0, keepdims=True), 1e-12)
    m = np.eye(4)
    m[:3, :3] = rot.T
    m[:3, 3] = -rot.T @ world[:3, 3]
    return m.astype(np.float32)
