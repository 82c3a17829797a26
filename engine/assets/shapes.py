"""Procedural primitives (plane, box, spheres, cylinders/cones) and mesh baking helpers.

Everything is vectorised numpy producing :class:`MeshData` with outward unit normals, front
faces counter-clockwise seen from outside, and UVs in OpenGL convention (v up). Grid-shaped
surfaces share one layout: vertex rows follow v, columns follow u, and each quad is split into
two triangles that are counter-clockwise when u points right and v points up.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from engine.assets.mesh import MeshData, compute_normals

Piece = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]  # positions, normals, uvs, indices


def _grid_indices(rows: int, cols: int) -> np.ndarray:
    """Triangles of a (rows+1) x (cols+1) vertex grid, CCW with u right and v up."""
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    p00 = (r * (cols + 1) + c).ravel()
    p10, p01 = p00 + 1, p00 + cols + 1  # next column (u), next row (v)
    p11 = p01 + 1
    return np.stack([p00, p10, p11, p00, p11, p01], axis=1).reshape(-1)


def _drop_degenerate(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Remove zero-area triangles (collapsed quads at poles and cone tips)."""
    tri = indices.reshape(-1, 3)
    a, b, c = (positions[tri[:, k]] for k in range(3))
    area2 = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    extent = float(np.ptp(positions, axis=0).max()) if len(positions) else 0.0
    return tri[area2 > 1e-9 * max(extent, 1e-9) ** 2].reshape(-1)


def _concat(pieces: Sequence[Piece], name: str) -> MeshData:
    """Join vertex pieces into one mesh, offsetting each piece's indices."""
    offsets = np.cumsum([0] + [len(p[0]) for p in pieces[:-1]])
    return MeshData(
        positions=np.concatenate([p[0] for p in pieces]),
        normals=np.concatenate([p[1] for p in pieces]),
        uvs=np.concatenate([p[2] for p in pieces]),
        indices=np.concatenate([p[3] + o for p, o in zip(pieces, offsets, strict=True)]),
        name=name,
    )


def plane(
    size_x: float,
    size_z: float,
    segments_x: int = 1,
    segments_z: int = 1,
    uv_repeat: float = 1.0,
) -> MeshData:
    """A flat grid in XZ centred on the origin, facing +Y; UVs tile ``uv_repeat`` times.

    Seen from above with -Z up the screen, u runs along +X and v along -Z, so the image is
    not mirrored. Subdivide it (segments) to displace it into terrain.
    """
    u, v = np.meshgrid(np.linspace(0, 1, segments_x + 1), np.linspace(0, 1, segments_z + 1))
    u, v = u.ravel(), v.ravel()
    positions = np.stack([(u - 0.5) * size_x, np.zeros_like(u), (0.5 - v) * size_z], axis=1)
    normals = np.tile([0.0, 1.0, 0.0], (len(u), 1))
    uvs = np.stack([u, v], axis=1) * uv_repeat
    return MeshData(positions, normals, uvs, _grid_indices(segments_z, segments_x), name="plane")


# Per face: outward normal, u axis, v axis, with u x v = normal so (u, v) quads wind CCW.
_BOX_FACES = np.array(
    [
        [[1, 0, 0], [0, 0, -1], [0, 1, 0]],
        [[-1, 0, 0], [0, 0, 1], [0, 1, 0]],
        [[0, 1, 0], [1, 0, 0], [0, 0, -1]],
        [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
        [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
        [[0, 0, -1], [-1, 0, 0], [0, 1, 0]],
    ],
    dtype=np.float64,
)
_QUAD_UV = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64)


def triangle() -> MeshData:
    """One right triangle in the XY plane, facing +Z: the least a draw can take (benchmarks
    counting per-instance costs, tests of the instancing)."""
    return MeshData(
        positions=[[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        normals=[[0, 0, 1]] * 3,
        uvs=[[0, 0], [1, 0], [0, 1]],
        indices=[0, 1, 2],
        name="triangle",
    )


def box(sx: float, sy: float, sz: float) -> MeshData:
    """An axis-aligned box centred on the origin: 24 vertices so each face has flat normals."""
    n, u, v = _BOX_FACES[:, 0], _BOX_FACES[:, 1], _BOX_FACES[:, 2]
    su, sv = _QUAD_UV[:, 0] * 2 - 1, _QUAD_UV[:, 1] * 2 - 1
    corners = n[:, None] + su[None, :, None] * u[:, None] + sv[None, :, None] * v[:, None]
    positions = corners.reshape(-1, 3) * (np.array([sx, sy, sz]) * 0.5)
    normals = np.repeat(n, 4, axis=0)
    uvs = np.tile(_QUAD_UV, (6, 1))
    indices = (np.arange(6)[:, None] * 4 + np.array([0, 1, 2, 0, 2, 3])).reshape(-1)
    return MeshData(positions, normals, uvs, indices, name="box")


def _sphere_uv(directions: np.ndarray) -> np.ndarray:
    """Equirectangular UVs: u = 0.5 facing +Z, increasing toward +X; v = 1 at the north pole."""
    u = 0.5 + np.arctan2(directions[:, 0], directions[:, 2]) / (2.0 * np.pi)
    v = 0.5 + np.arcsin(np.clip(directions[:, 1], -1.0, 1.0)) / np.pi
    return np.stack([u, v], axis=1)


def uv_sphere(radius: float, rings: int = 12, segments: int = 24) -> MeshData:
    """A latitude/longitude sphere centred on the origin, with a duplicated UV seam column."""
    u, v = np.meshgrid(np.linspace(0, 1, segments + 1), np.linspace(0, 1, rings + 1))
    u, v = u.ravel(), v.ravel()
    theta, phi = np.pi * (1.0 - v), 2.0 * np.pi * u - np.pi
    sin_t = np.where((v == 0) | (v == 1), 0.0, np.sin(theta))  # exact poles
    directions = np.stack([sin_t * np.sin(phi), np.cos(theta), sin_t * np.cos(phi)], axis=1)
    positions = directions * radius
    indices = _drop_degenerate(positions, _grid_indices(rings, segments))
    return MeshData(positions, directions, np.stack([u, v], axis=1), indices, name="uv_sphere")


_GOLDEN = (1.0 + 5.0**0.5) / 2.0
_ICO_VERTICES = np.array(
    [
        [-1, _GOLDEN, 0], [1, _GOLDEN, 0], [-1, -_GOLDEN, 0], [1, -_GOLDEN, 0],
        [0, -1, _GOLDEN], [0, 1, _GOLDEN], [0, -1, -_GOLDEN], [0, 1, -_GOLDEN],
        [_GOLDEN, 0, -1], [_GOLDEN, 0, 1], [-_GOLDEN, 0, -1], [-_GOLDEN, 0, 1],
    ]
)  # fmt: skip
_ICO_FACES = np.array(
    [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ]
)  # fmt: skip


def _subdivide(directions: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split every triangle into four, sharing each new edge midpoint between neighbours."""
    a, b, c = faces[:, 0], faces[:, 1], faces[:, 2]
    edges = np.sort(np.stack([np.stack(e, axis=1) for e in ((a, b), (b, c), (c, a))]), axis=2)
    unique, inverse = np.unique(edges.reshape(-1, 2), axis=0, return_inverse=True)
    mids = directions[unique[:, 0]] + directions[unique[:, 1]]
    mids /= np.linalg.norm(mids, axis=1, keepdims=True)
    ab, bc, ca = inverse.reshape(3, -1) + len(directions)
    new_faces = np.concatenate(
        [np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))]
    )
    return np.concatenate([directions, mids]), new_faces


def _split_seam(
    directions: np.ndarray, uvs: np.ndarray, faces: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Duplicate vertices of triangles straddling u = 0/1 so their u runs past 1, not back."""
    us = uvs[faces, 0]
    fix = ((us.max(axis=1) - us.min(axis=1)) > 0.5)[:, None] & (us < 0.5)
    moved, inverse = np.unique(faces[fix], return_inverse=True)
    faces = faces.copy()
    faces[fix] = len(directions) + inverse.reshape(-1)
    shifted = uvs[moved] + [1.0, 0.0]
    return np.concatenate([directions, directions[moved]]), np.concatenate([uvs, shifted]), faces


def _split_poles(
    directions: np.ndarray, uvs: np.ndarray, faces: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Give each triangle touching a pole its own pole vertex at the mean u of its other corners.

    A shared pole vertex has one arbitrary u, which would smear the texture into a swirl.
    """
    corner = (np.abs(directions[:, 1]) > 1.0 - 1e-9)[faces]
    us = uvs[faces, 0]
    other_u = ((us.sum(axis=1) - (us * corner).sum(axis=1)) / 2.0)[corner.any(axis=1)]
    poles = faces[corner]
    faces = faces.copy()
    faces[corner] = len(directions) + np.arange(len(poles))
    directions = np.concatenate([directions, directions[poles]])
    uvs = np.concatenate([uvs, np.stack([other_u, uvs[poles, 1]], axis=1)])
    used, remap = np.unique(faces, return_inverse=True)  # drop the now unused shared poles
    return directions[used], uvs[used], remap.reshape(faces.shape)


def icosphere(radius: float, subdivisions: int = 2) -> MeshData:
    """An evenly tessellated sphere (20 * 4**subdivisions triangles): good for displacement."""
    directions = _ICO_VERTICES / np.linalg.norm(_ICO_VERTICES, axis=1, keepdims=True)
    faces = _ICO_FACES
    for _ in range(subdivisions):
        directions, faces = _subdivide(directions, faces)
    directions, uvs, faces = _split_seam(directions, _sphere_uv(directions), faces)
    directions, uvs, faces = _split_poles(directions, uvs, faces)
    return MeshData(directions * radius, directions, uvs, faces.reshape(-1), name="icosphere")


def _ring(radius: float, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit directions around +Y (first repeated last, for the UV seam) and their u values."""
    u = np.linspace(0.0, 1.0, segments + 1)
    phi = 2.0 * np.pi * u - np.pi
    return np.stack([np.sin(phi), np.zeros_like(phi), np.cos(phi)], axis=1) * radius, u


def _cap(radius: float, y: float, segments: int, up: bool) -> Piece:
    """A triangle-fan disc at height ``y`` facing +Y (``up``) or -Y, with planar UVs."""
    rim, _ = _ring(radius, segments)
    positions = np.vstack([np.zeros((1, 3)), rim[:-1]]) + np.array([0.0, y, 0.0])
    normals = np.tile([0.0, 1.0 if up else -1.0, 0.0], (len(positions), 1))
    scale = 0.5 / max(radius, 1e-9)
    flip = -1.0 if up else 1.0  # seen from above, image up is -Z
    uvs = np.stack([0.5 + positions[:, 0] * scale, 0.5 + flip * positions[:, 2] * scale], 1)
    i = np.arange(1, segments + 1)
    j = i % segments + 1
    fan = np.stack([np.zeros_like(i), i, j] if up else [np.zeros_like(i), j, i], axis=1)
    return positions, normals, uvs, fan.reshape(-1)


def disk(radius: float, segments: int = 16) -> MeshData:
    """A flat disc at the origin facing +Y (a stump's cut face, a pond, a lamp's glow)."""
    return _concat([_cap(radius, 0.0, segments, up=True)], name="disk")


def cylinder(
    radius_bottom: float,
    radius_top: float,
    height: float,
    segments: int = 16,
    caps: bool = True,
) -> MeshData:
    """A (possibly tapered) cylinder standing on y = 0 up to ``height``; a cone when top is 0.

    The base sits at the origin so trunks and posts stand on the ground without offsets. Side
    normals lean by the taper; u wraps around, v runs up.
    """
    rim, u = _ring(1.0, segments)
    positions = np.concatenate([rim * radius_bottom, rim * radius_top + [0.0, height, 0.0]])
    side_normal = rim * height  # outward radial, tilted up by the taper
    side_normal[:, 1] = radius_bottom - radius_top
    side_normal /= np.maximum(np.linalg.norm(side_normal, axis=1, keepdims=True), 1e-12)
    uvs = np.stack([np.tile(u, 2), np.repeat([0.0, 1.0], len(u))], axis=1)
    indices = _drop_degenerate(positions, _grid_indices(1, segments))
    side = (positions, np.tile(side_normal, (2, 1)), uvs, indices)
    pieces = [side]
    if caps and radius_bottom > 0:
        pieces.append(_cap(radius_bottom, 0.0, segments, up=False))
    if caps and radius_top > 0:
        pieces.append(_cap(radius_top, height, segments, up=True))
    return _concat(pieces, name="cylinder")


def transform_matrix(
    translate: Sequence[float] = (0.0, 0.0, 0.0),
    rotate_y: float = 0.0,
    scale: float | Sequence[float] = 1.0,
) -> np.ndarray:
    """T @ Ry @ S as a 4x4 float32 matrix: scale, then turn ``rotate_y`` radians, then move."""
    c, s = np.cos(rotate_y), np.sin(rotate_y)
    m = np.eye(4)
    m[:3, :3] = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]) * np.broadcast_to(
        np.asarray(scale, dtype=np.float64), (3,)
    )
    m[:3, 3] = translate
    return m.astype(np.float32)


def merge(parts: Sequence[tuple[MeshData, np.ndarray]], name: str = "merged") -> MeshData:
    """Bake each mesh's 4x4 transform into one mesh, so a model's pieces draw in one call.

    Normals use the inverse-transpose (correct under non-uniform scale); a mirroring transform
    also reverses the winding so front faces stay counter-clockwise. Skinning data is dropped.
    """
    pieces: list[Piece] = []
    for mesh, matrix in parts:
        m = np.asarray(matrix, dtype=np.float64)
        linear = m[:3, :3]
        positions = mesh.positions @ linear.T + m[:3, 3]
        normals = mesh.normals @ np.linalg.inv(linear)  # == (inv(L).T @ n.T).T
        normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
        tri = mesh.indices.reshape(-1, 3).astype(np.int64)
        if np.linalg.det(linear) < 0:
            tri = tri[:, [0, 2, 1]]
        pieces.append((positions, normals, mesh.uvs, tri.reshape(-1)))
    if not pieces:
        return MeshData(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 2)), [], name=name)
    return _concat(pieces, name=name)


def smooth_normals(mesh: MeshData) -> MeshData:
    """Recompute smooth normals, welding vertices that share a position across UV seams.

    Use after moving vertices (displacement); without welding, a seam's duplicated vertices
    would each see only one side's faces and the seam would show as a crease.
    """
    unique, inverse = np.unique(mesh.positions, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    welded = compute_normals(unique, inverse[mesh.indices])
    return MeshData(mesh.positions, welded[inverse], mesh.uvs, mesh.indices, name=mesh.name)


def displace(mesh: MeshData, offsets: np.ndarray) -> MeshData:
    """Push each vertex along its normal by ``offsets`` (N,), then re-smooth the normals."""
    moved = mesh.positions + mesh.normals * np.asarray(offsets, dtype=np.float32).reshape(-1, 1)
    return smooth_normals(MeshData(moved, mesh.normals, mesh.uvs, mesh.indices, name=mesh.name))
