"""Lofting, the one way the hiker's surfaces are made: rings of vertices stacked along a path,
each ring a superellipse, textured from one region of the texture. A limb's upper and lower
part are one continuous tube, so an elbow or a knee bends a skin and never opens a crack.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from engine.assets.mesh import compute_normals
from game.character.texture import uv_rect


@dataclass(slots=True)
class Piece:
    """One lofted surface with what its skin weights are computed from: per vertex an anchor
    point, measured against the segments of ``bones``, softened by ``softness`` metres."""

    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray
    indices: np.ndarray
    anchors: np.ndarray
    bones: tuple[str, ...]
    softness: float


def _grid_indices(rows: int, cols: int) -> np.ndarray:
    """Triangles of a (rows+1) x (cols+1) vertex grid, counter-clockwise with u right, v up."""
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    p00 = (r * (cols + 1) + c).ravel()
    p10, p01 = p00 + 1, p00 + cols + 1
    return np.stack([p00, p10, p01 + 1, p00, p01 + 1, p01], axis=1).reshape(-1)


def loft(
    centres: np.ndarray,
    ra: Sequence[float],
    rb: Sequence[float],
    v: Sequence[float],
    region: str,
    segments: int,
    bones: Sequence[str],
    softness: float = 0.04,
    axis: Sequence[float] = (0.0, 1.0, 0.0),
    front: Sequence[float] = (0.0, 0.0, 1.0),
    exponent: float = 2.0,
    anchor: str = "centre",
) -> Piece:
    """Rings of ``segments`` vertices (plus a seam column) around ``centres`` (K, 3), stacked
    along ``axis``: ring k is a superellipse (``exponent`` 2 is an ellipse) with half-widths
    ``ra[k]`` across and ``rb[k]`` toward ``front``; u = 0.5 faces ``front``. A ring of zero
    size is a pole; a ring repeated is a crease. ``anchor``: weigh a vertex by its ring's
    centre, by itself ("vertex"), or by its height on the body's axis ("axis")."""
    centres = np.asarray(centres, dtype=np.float64)
    ra, rb, v = (np.asarray(x, dtype=np.float64) for x in (ra, rb, v))
    n = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    b = np.asarray(front, dtype=np.float64)
    b = b - n * (b @ n)
    b /= np.linalg.norm(b)
    a = np.cross(n, b)  # so that b = a x n: rings wind counter-clockwise seen from outside
    u = np.linspace(0.0, 1.0, segments + 1)
    phi = 2.0 * np.pi * u - np.pi
    power = 2.0 / exponent
    sa = np.sign(np.sin(phi)) * np.abs(np.sin(phi)) ** power
    cb = np.sign(np.cos(phi)) * np.abs(np.cos(phi)) ** power
    rings = len(centres)
    positions = (
        centres[:, None] + (ra[:, None] * sa)[..., None] * a + (rb[:, None] * cb)[..., None] * b
    ).reshape(-1, 3)
    u0, v0, u1, v1 = uv_rect(region)
    uvs = np.stack(
        np.broadcast_arrays(u0 + u[None] * (u1 - u0), v0 + v[:, None] * (v1 - v0)), axis=-1
    ).reshape(-1, 2)
    tri = _grid_indices(rings - 1, segments).reshape(-1, 3)
    corner = positions[tri]
    area = np.linalg.norm(
        np.cross(corner[:, 1] - corner[:, 0], corner[:, 2] - corner[:, 0]), axis=1
    )
    indices = tri[area > 1e-10].reshape(-1)
    # Normals: the seam column shares its ring's first vertex, a pole all of its vertices.
    topo = np.arange(rings * (segments + 1)).reshape(rings, segments + 1)
    topo[:, -1] = topo[:, 0]
    poles = (ra == 0.0) & (rb == 0.0)
    topo[poles] = topo[poles, :1]
    normals = compute_normals(positions, topo.reshape(-1)[indices])[topo.reshape(-1)]
    anchors = {
        "centre": np.repeat(centres, segments + 1, axis=0),
        "vertex": positions,
        "axis": positions * [0.0, 1.0, 0.0],
    }[anchor]
    return Piece(positions, normals, uvs, indices, anchors, tuple(bones), softness)


def vertical(
    rings: Sequence[Sequence[float]],
    region: str,
    segments: int,
    bones: Sequence[str],
    centre: Callable[[np.ndarray], np.ndarray],
    v_range: tuple[float, float] | None,
    ring_v: Sequence[float] | None = None,
    **options,
) -> Piece:
    """A loft of horizontal rings (y, half-width x, half-depth z, z offset) stacked upward
    around ``centre(y)`` (K, 3); v is the height across ``v_range`` (low, high), or each
    ring's ``ring_v``."""
    y, rx, rz, dz = (np.array([ring[k] for ring in rings], dtype=np.float64) for k in range(4))
    centres = centre(y) + np.stack([np.zeros_like(y), np.zeros_like(y), dz], axis=1)
    if ring_v is not None:
        v = np.asarray(ring_v, dtype=np.float64)
    else:
        v = (y - v_range[0]) / (v_range[1] - v_range[0])
    return loft(centres, rx, rz, v, region, segments, bones, **options)


def thin_rings(
    profile: np.ndarray, count: int, keep: Sequence[int] = (), tolerance: float = np.inf
) -> np.ndarray:
    """Indices, in order, of a loft's rings (``profile`` (K, D): one row per ring, e.g. height
    and half-widths) to keep, ``count`` of them if it can. The ends, the rings of a crease
    (equal to a neighbour) and those in ``keep`` always stay; of the others, the ring whose
    removal moves the profile least goes, one at a time, while that error is within
    ``tolerance``: the error of dropping a ring is how far the original rings between its kept
    neighbours lie from the straight line joining those."""
    profile = np.asarray(profile, dtype=np.float64)
    rings = len(profile)
    fixed = {0, rings - 1, *keep}
    same = np.flatnonzero(np.all(profile[1:] == profile[:-1], axis=1))
    fixed.update(same.tolist())
    fixed.update((same + 1).tolist())
    kept = list(range(rings))

    def error(i: int, j: int) -> float:
        a, b, between = profile[i], profile[j], profile[i + 1 : j]
        ab = b - a
        t = np.clip((between - a) @ ab / max(float(ab @ ab), 1e-18), 0.0, 1.0)
        return float(np.linalg.norm(between - (a + t[:, None] * ab), axis=1).max())

    while len(kept) > count:
        costs = [
            (error(kept[p - 1], kept[p + 1]), p)
            for p in range(1, len(kept) - 1)
            if kept[p] not in fixed
        ]
        if not costs or min(costs)[0] > tolerance:
            break
        kept.pop(min(costs)[1])
    return np.array(kept)
