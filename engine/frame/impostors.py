"""Impostors: instances so far away that one camera-facing quad each, textured from views
of their mesh baked once (``engine.render.impostors``), stands in for the mesh.

The extraction (``engine.systems.render``) moves the instances of a static batch beyond
``QualitySettings.impostor_distance`` here; the impostor pass draws them. No GL here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.mesh import Material, MeshData


@dataclass(eq=False, slots=True)
class ImpostorDraw:
    """Far instances of one mesh and material (from any number of batches), drawn as one
    instanced draw of quads.

    The atlas is baked from the mesh and material (the mesh in its own space; the part
    matrix is inside each instance's matrix). Per instance:
    ``positions`` (N, 3) the instance matrix's origin, ``yaws`` (N,) its turn about +Y in
    radians (the mesh's +X goes to (cos, 0, -sin)), ``scales`` (N,) its largest axis scale.
    """

    mesh: MeshData
    material: Material
    positions: np.ndarray
    yaws: np.ndarray
    scales: np.ndarray
    # The gap from the eye across which these instances fade in over the mesh's stand-in
    # (the detail section's lod_fade_fraction); None: drawn whole.
    fade_from: float | None = None

    @property
    def instance_count(self) -> int:
        return len(self.positions)


def impostor_draw(mesh: MeshData, material: Material, matrices: np.ndarray) -> ImpostorDraw:
    """The draw of instances with these (N, 4, 4) matrices (world @ part)."""
    m = np.asarray(matrices, dtype=np.float32)
    basis = m[:, :3, :3]
    scales = np.sqrt(np.einsum("nij,nij->nj", basis, basis).max(axis=1))
    yaws = np.arctan2(-m[:, 2, 0], m[:, 0, 0])
    return ImpostorDraw(
        mesh,
        material,
        np.ascontiguousarray(m[:, :3, 3]),
        yaws.astype(np.float32),
        scales.astype(np.float32),
    )


def impostor_draws(
    pieces: dict[tuple[MeshData, Material, float | None], list[np.ndarray]],
    eye: np.ndarray | None = None,
) -> list[ImpostorDraw]:
    """One draw per (mesh, material, fade edge) of all its instances' matrices, gathered
    from many batches (a forest's cells share a tree's atlas, so one draw takes them all),
    nearest ``eye`` first: a quad hidden behind nearer ones is then rejected by the depth
    test before it is shaded, which in a dense forest is most of them."""
    draws = []
    for (mesh, material, fade_from), pieces_of in pieces.items():
        matrices = np.concatenate(pieces_of)
        if eye is not None:
            order = np.argsort(np.einsum("ni,ni->n", d := matrices[:, :3, 3] - eye, d))
            matrices = matrices[order]
        draw = impostor_draw(mesh, material, matrices)
        draw.fade_from = fade_from
        draws.append(draw)
    return draws
