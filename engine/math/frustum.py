"""Frustum planes and sphere tests, vectorised so culling many batches is one numpy call."""

from __future__ import annotations

import numpy as np


def frustum_planes(view_proj: np.ndarray) -> np.ndarray:
    """Six planes (a, b, c, d), normals pointing inwards, normalised (Gribb-Hartmann)."""
    m = np.asarray(view_proj, dtype=np.float64)
    planes = np.array(
        [m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2], m[3] - m[2]]
    )
    planes /= np.linalg.norm(planes[:, :3], axis=1, keepdims=True)
    return planes


def spheres_visible(planes: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """True for each sphere that is at least partly inside the frustum. A plane at a time
    over the columns: for a forest's 10^5 spheres, several times faster than one (N, 3) @
    (3, 6) product, which numpy runs without BLAS at that shape."""
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
    below = -np.asarray(radii, dtype=np.float64).reshape(-1)
    x, y, z = centres[:, 0], centres[:, 1], centres[:, 2]
    inside = np.ones(len(centres), bool)
    for a, b, c, d in np.asarray(planes, dtype=np.float64):
        inside &= x * a + y * b + z * c + d >= below
    return inside


def boxes_visible(planes: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """True for each axis-aligned box (corners ``lo``, ``hi``: (N, 3)) at least partly inside.

    Tests each plane against the box corner furthest along its normal (the "positive vertex"),
    which is tighter than a bounding sphere for flat, wide boxes such as terrain chunks.
    """
    lo = np.asarray(lo, dtype=np.float64).reshape(-1, 3)
    hi = np.asarray(hi, dtype=np.float64).reshape(-1, 3)
    normals = planes[:, :3]
    positive = np.where(normals[None, :, :] >= 0, hi[:, None, :], lo[:, None, :])
    dist = np.einsum("npk,pk->np", positive, normals) + planes[:, 3]
    return np.all(dist >= 0, axis=1)
