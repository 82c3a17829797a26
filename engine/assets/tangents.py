"""Per-vertex tangents for normal mapping, from positions, normals, UVs and triangles."""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import MeshData


def _perpendicular(normals: np.ndarray) -> np.ndarray:
    """Any unit vector perpendicular to each normal (for vertices with degenerate UVs)."""
    axis = np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t = np.cross(normals, axis)
    return t / np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)


def compute_tangents(mesh: MeshData) -> np.ndarray:
    """(N, 4) tangents: xyz along +U, orthonormal to the normal; w = +1 or -1 is the sign
    that makes cross(normal, tangent) * w point along +V (mirrored UVs flip it)."""
    pos = mesh.positions.astype(np.float64)
    uv = mesh.uvs.astype(np.float64)
    normals = mesh.normals.astype(np.float64)
    tri = mesh.indices.reshape(-1, 3).astype(np.int64)
    e1, e2 = pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 0]]
    d1, d2 = uv[tri[:, 1]] - uv[tri[:, 0]], uv[tri[:, 2]] - uv[tri[:, 0]]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    valid = np.abs(det) > 1e-12
    r = np.where(valid, 1.0 / np.where(valid, det, 1.0), 0.0)[:, None]
    face_t = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * r
    face_b = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * r
    tangent, bitangent = np.zeros_like(pos), np.zeros_like(pos)
    for corner in range(3):
        np.add.at(tangent, tri[:, corner], face_t)
        np.add.at(bitangent, tri[:, corner], face_b)
    tangent -= normals * np.sum(normals * tangent, axis=1, keepdims=True)
    length = np.linalg.norm(tangent, axis=1, keepdims=True)
    tangent = np.where(length > 1e-9, tangent / np.maximum(length, 1e-12), _perpendicular(normals))
    handed = np.where(np.sum(np.cross(normals, tangent) * bitangent, axis=1) < 0.0, -1.0, 1.0)
    return np.hstack([tangent, handed[:, None]]).astype(np.float32)
