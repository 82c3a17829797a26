"""Quaternion interpolation for animation, (x, y, z, w) order as glTF and Transform store them.

Posing a skeleton interpolates hundreds per frame, so slerp takes arrays of any leading shape
(..., 4) and does one numpy pass, with no Python loop over joints or keys. The other
quaternion helpers (``quat_normalize`` among them) live in engine.math.quaternions.
"""

from __future__ import annotations

import numpy as np

from engine.math.quaternions import quat_normalize

NLERP_DOT = 0.9995
"""Above this |dot| the two rotations are so close that sin(theta) loses precision, and a
normalised lerp is within float rounding of the true slerp, so slerp takes that path."""


def slerp(q0: np.ndarray, q1: np.ndarray, u: np.ndarray | float) -> np.ndarray:
    """Spherical interpolation from ``q0`` (u=0) to ``q1`` (u=1), the short way round.

    ``q0`` and ``q1`` are unit quaternions (..., 4) and ``u`` broadcasts against their leading
    shape. q and -q are the same rotation, so where the dot product is negative ``q1`` is
    negated: otherwise the blend would turn the long way (more than 180 degrees). Nearly equal
    pairs (|dot| > NLERP_DOT) use a normalised lerp, where the slerp weights would divide by a
    vanishing sin(theta). The result is renormalised to clean up rounding.
    """
    q0 = np.asarray(q0, dtype=np.float64)
    q1 = np.asarray(q1, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)[..., None]
    dot = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(dot < 0.0, -q1, q1)
    dot = np.minimum(np.abs(dot), 1.0)
    near = dot > NLERP_DOT
    theta = np.arccos(dot)
    sin_theta = np.where(near, 1.0, np.sin(theta))
    w0 = np.where(near, 1.0 - u, np.sin((1.0 - u) * theta) / sin_theta)
    w1 = np.where(near, u, np.sin(u * theta) / sin_theta)
    return quat_normalize(w0 * q0 + w1 * q1)
