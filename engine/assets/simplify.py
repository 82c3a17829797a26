"""Automatic LOD stand-ins: a coarser copy of any mesh by vertex clustering, in numpy.

The mesh's bounds are cut into cubes; the vertices in each cube merge into their average
(normals averaged and renormalised, texture coordinates averaged), triangles are re-pointed
at the merged vertices and those that collapsed are dropped. Crude next to edge-collapse
simplification, but a mesh of any kind simplifies in one vectorised pass, and at the
distance stand-ins are drawn (past LOD_DISTANCE, in fog) the difference does not show.
Cut-outs (alpha-tested foliage cards) and skinned meshes are left alone: merging would
change a card's outline and a skin's joints.
"""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import Material, MeshData

AUTO_LOD_MIN_TRIANGLES = 200  # smaller meshes cost too little to be worth a stand-in
AUTO_LOD_CELLS = 8  # cubes along the mesh's longest side
AUTO_LOD_MAX_KEPT = 0.6  # a stand-in must drop at least 40 % of the triangles


def simplified(mesh: MeshData, cells: int = AUTO_LOD_CELLS) -> MeshData | None:
    """A coarser copy of ``mesh`` merged on a grid of ``cells`` along its longest side, or
    None when that would not save enough triangles to be worth a second mesh."""
    if mesh.triangle_count == 0:
        return None
    lo, hi = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    size = max(float((hi - lo).max()) / cells, 1e-6)
    cell = np.floor((mesh.positions - lo) / size).astype(np.int64)
    span = cell.max(axis=0) + 1
    ids = (cell[:, 0] * span[1] + cell[:, 1]) * span[2] + cell[:, 2]
    clusters, inverse = np.unique(ids, return_inverse=True)
    count = np.bincount(inverse, minlength=len(clusters)).astype(np.float64)[:, None]

    def average(values: np.ndarray) -> np.ndarray:
        sums = np.stack(
            [np.bincount(inverse, values[:, c], len(clusters)) for c in range(values.shape[1])],
            axis=1,
        )
        return sums / count

    triangles = inverse[mesh.indices.reshape(-1, 3)]
    kept = (
        (triangles[:, 0] != triangles[:, 1])
        & (triangles[:, 1] != triangles[:, 2])
        & (triangles[:, 0] != triangles[:, 2])
    )
    triangles = triangles[kept]
    if len(triangles) > AUTO_LOD_MAX_KEPT * mesh.triangle_count or len(triangles) == 0:
        return None
    normals = average(mesh.normals)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.where(length > 1e-6, normals / np.maximum(length, 1e-6), [0.0, 1.0, 0.0])
    return MeshData(
        average(mesh.positions),
        normals,
        average(mesh.uvs),
        triangles.reshape(-1),
        f"{mesh.name} (auto LOD)",
        has_uvs=mesh.has_uvs,
    )


def stand_in_for(mesh: MeshData, material: Material) -> MeshData | None:
    """The stand-in a part without one gets, when it is worth having (see the module)."""
    if mesh.triangle_count < AUTO_LOD_MIN_TRIANGLES or mesh.joints is not None:
        return None
    if material.alpha_cutoff > 0.0:
        return None
    lod = simplified(mesh)
    if lod is not None and material.normal_map is not None:
        from engine.assets.tangents import compute_tangents

        lod.tangents = compute_tangents(lod)
    return lod
