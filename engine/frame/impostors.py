"""Impostors: instances so far away that one camera-facing quad each, textured from views
of their mesh baked once (``engine.render.impostors``), stands in for the mesh.

The extraction (``engine.systems.batches``) moves the instances of a static batch beyond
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
    matrix is inside each instance's matrix). ``rows`` (N, 5) float32, one an instance, as
    the impostor pass uploads them: the instance matrix's origin (``positions``), its turn
    about +Y in radians (``yaws``: the mesh's +X goes to (cos, 0, -sin)) and its largest
    axis scale (``scales``).
    """

    mesh: MeshData
    material: Material
    rows: np.ndarray
    # The gap from the eye across which these instances fade in over the mesh's stand-in
    # (the detail section's lod_fade_fraction); None: drawn whole.
    fade_from: float | None = None

    @property
    def positions(self) -> np.ndarray:
        return self.rows[:, :3]

    @property
    def yaws(self) -> np.ndarray:
        return self.rows[:, 3]

    @property
    def scales(self) -> np.ndarray:
        return self.rows[:, 4]

    @property
    def instance_count(self) -> int:
        return len(self.rows)


def impostor_rows(matrices: np.ndarray) -> np.ndarray:
    """The (N, 5) rows of instances with these (N, 4, 4) matrices (world @ part): what a
    batch's far instances draw with, worked out once a batch version."""
    m = np.asarray(matrices, dtype=np.float32)
    rows = np.empty((len(m), 5), dtype=np.float32)
    rows[:, :3] = m[:, :3, 3]
    rows[:, 3] = np.arctan2(-m[:, 2, 0], m[:, 0, 0])
    basis = m[:, :3, :3]
    rows[:, 4] = np.sqrt(np.einsum("nij,nij->nj", basis, basis).max(axis=1))
    return rows


def impostor_draws(
    pieces: dict[tuple[MeshData, Material, float | None], list[np.ndarray]],
    eye: np.ndarray | None = None,
) -> list[ImpostorDraw]:
    """One draw per (mesh, material, fade edge) of all its instances' rows (see
    :func:`impostor_rows`), gathered from many batches (a forest's cells share a tree's
    atlas, so one draw takes them all), nearest ``eye`` first: a quad hidden behind nearer
    ones is then rejected by the depth test before it is shaded, which in a dense forest is
    most of them."""
    draws = []
    for (mesh, material, fade_from), pieces_of in pieces.items():
        rows = np.concatenate(pieces_of)
        if eye is not None:
            offsets = rows[:, :3] - np.asarray(eye, np.float32)
            rows = rows[np.argsort(np.einsum("ni,ni->n", offsets, offsets))]
        draws.append(ImpostorDraw(mesh, material, rows, fade_from))
    return draws
