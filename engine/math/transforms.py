"""Affine transforms as translation, rotation quaternion and scale, both ways, batched.

``compose_matrices`` is the Transform system's per-tick step and the skeleton's posing step;
``decompose`` is what the glTF and COLLADA loaders turn node and key matrices back into TRS
with. Column vectors: ``world = M @ [x, y, z, 1]``, M = T @ R @ S.
"""

from __future__ import annotations

import numpy as np

from engine.math.quaternions import quat_from_matrix, write_rotation


def compose_matrices(
    pos: np.ndarray, rot: np.ndarray, scale: np.ndarray, dtype: type = np.float32
) -> np.ndarray:
    """T * R * S for arrays of positions (N,3), quaternions xyzw (N,4) and scales (N,3)."""
    m = np.zeros((len(pos), 4, 4), dtype=dtype)
    write_rotation(rot, m)
    m[:, :3, :3] *= scale[:, None, :]
    m[:, :3, 3] = pos
    m[:, 3, 3] = 1.0
    return m


def decompose(matrices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(translations (..., 3), quaternions xyzw (..., 4), scales (..., 3)), float64, of affine
    matrices (..., 4, 4), so that T @ R @ S rebuilds them. Scales are the basis columns'
    lengths, the x one negative when the matrix mirrors, so the rotation stays proper. The
    rotation is the nearest one to the unscaled basis (by SVD), so a zero scale axis or a
    little shear still gives a unit rotation rather than a skewed one."""
    m = np.asarray(matrices, dtype=np.float64)
    basis = m[..., :3, :3]
    scales = np.linalg.norm(basis, axis=-2)
    scales[..., 0] = np.where(np.linalg.det(basis) < 0.0, -scales[..., 0], scales[..., 0])
    safe = np.where(np.abs(scales) > 1e-12, scales, 1.0)
    u, _, vt = np.linalg.svd(basis / safe[..., None, :])
    flip = np.linalg.det(u @ vt) < 0.0
    u[..., :, -1] = np.where(flip[..., None], -u[..., :, -1], u[..., :, -1])
    return m[..., :3, 3].copy(), quat_from_matrix(u @ vt), scales
