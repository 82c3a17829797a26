"""The demo's own animated character: a hiker in a felt hat, flannel shirt and boots, with a
backpack and bedroll, skinned to a 17-joint skeleton, with "idle", "walk" and "run" clips.

Everything is generated here, geometry, texture and key frames alike. The figure stands with
its feet on y = 0, faces +Z (its left hand is on +X) and is about 1.82 m tall with the hat;
turn it with its Transform's yaw. The rest pose is the bind pose: every joint's rest rotation
is the identity, so each inverse bind is just a translation, and each part's ``matrix`` is the
identity.

The mesh is lofted: each limb, the torso and the head are rings of vertices stacked along a
path, the upper and lower limb one continuous tube, so an elbow or a knee bends a skin and
never opens a crack. Each vertex is weighted to the bone segments near it (the inverse fourth
power of the softened distance, at most four, normalised), which blends every joint over a few
centimetres. One 128x128 texture holds every region (face, shirt, trousers, boots, hat, pack).

The clips loop (the last key repeats the first) and move no root: the game moves the entity.
Legs are solved, not keyed by hand: each foot follows a planted stance (heel strike, flat,
toe-off, the contact point moving back at exactly the clip's speed) and a swing arc, and
two-bone IK turns that into hip, knee and ankle rotations, so at WALK_SPEED and RUN_SPEED the
feet do not slide. ``python -m game.character OUT.glb`` writes the character as binary glTF.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from engine.animation.clip import AnimationClip, Channel
from engine.animation.sampling import Track
from engine.animation.skeleton import SkeletonData
from engine.assets.gltf_write import save_glb
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart, compute_normals
from engine.assets.noise import hash_floats
from engine.cli import CliParser, run_cli

IDLE, WALK, RUN = "idle", "walk", "run"
CLIP_NAMES = (IDLE, WALK, RUN)
IDLE_PERIOD = 4.0  # one breath and one slow sway
WALK_PERIOD = 1.05  # seconds per cycle: two steps
RUN_PERIOD = 0.7
WALK_SPEED = 1.25  # metres per second the planted foot moves back in the walk
RUN_SPEED = 3.0
HEIGHT = 1.82  # to the top of the hat
KEYS_PER_CYCLE = 24

# --- skeleton ------------------------------------------------------------------------------

_SHOULDER, _ELBOW, _WRIST, _FINGERTIP = (0.19, 1.44), (0.228, 1.15), (0.245, 0.895), (0.25, 0.72)
_HIP_X, _HIP_Y, _KNEE_Y, _ANKLE_Y = 0.095, 0.92, 0.50, 0.085
_THIGH, _SHIN = _HIP_Y - _KNEE_Y, _KNEE_Y - _ANKLE_Y  # bone lengths
_HIPS_Y = 0.98


def _joint_table() -> list[tuple[str, str | None, tuple[float, float, float]]]:
    """(name, parent, rest position in model space), parents first."""
    joints: list[tuple[str, str | None, tuple[float, float, float]]] = [
        ("hips", None, (0.0, _HIPS_Y, 0.0)),
        ("spine", "hips", (0.0, 1.10, 0.0)),
        ("chest", "spine", (0.0, 1.26, 0.0)),
        ("neck", "chest", (0.0, 1.49, 0.0)),
        ("head", "neck", (0.0, 1.57, 0.0)),
    ]
    for side, x in (("L", 1.0), ("R", -1.0)):
        joints += [
            (f"upper_arm.{side}", "chest", (x * _SHOULDER[0], _SHOULDER[1], 0.0)),
            (f"forearm.{side}", f"upper_arm.{side}", (x * _ELBOW[0], _ELBOW[1], 0.0)),
            (f"hand.{side}", f"forearm.{side}", (x * _WRIST[0], _WRIST[1], 0.0)),
        ]
    for side, x in (("L", 1.0), ("R", -1.0)):
        joints += [
            (f"thigh.{side}", "hips", (x * _HIP_X, _HIP_Y, 0.0)),
            (f"shin.{side}", f"thigh.{side}", (x * _HIP_X, _KNEE_Y, 0.0)),
            (f"foot.{side}", f"shin.{side}", (x * _HIP_X, _ANKLE_Y, 0.0)),
        ]
    return joints


_JOINTS = _joint_table()
JOINT_NAMES = tuple(name for name, _, _ in _JOINTS)
_INDEX = {name: i for i, name in enumerate(JOINT_NAMES)}
_REST = np.array([p for _, _, p in _JOINTS], dtype=np.float64)


def _segments() -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
    """The segment each joint pulls vertices by: the bone, or for the torso's joints stretches
    of the spine with gaps between them, where neighbours blend."""
    segments = {
        "hips": ((0.0, 0.80, 0.0), (0.0, 1.03, 0.0)),
        "spine": ((0.0, 1.11, 0.0), (0.0, 1.21, 0.0)),
        "chest": ((0.0, 1.29, 0.0), (0.0, 1.46, 0.0)),
        "neck": ((0.0, 1.51, 0.0), (0.0, 1.55, 0.0)),
        "head": ((0.0, 1.59, 0.0), (0.0, 1.80, 0.0)),
    }
    for side, x in (("L", 1.0), ("R", -1.0)):
        chain = [(x * a, b, 0.0) for a, b in (_SHOULDER, _ELBOW, _WRIST, _FINGERTIP)]
        segments[f"upper_arm.{side}"] = (chain[0], chain[1])
        segments[f"forearm.{side}"] = (chain[1], chain[2])
        segments[f"hand.{side}"] = (chain[2], chain[3])
        segments[f"thigh.{side}"] = ((x * _HIP_X, _HIP_Y, 0.0), (x * _HIP_X, _KNEE_Y, 0.0))
        segments[f"shin.{side}"] = ((x * _HIP_X, _KNEE_Y, 0.0), (x * _HIP_X, _ANKLE_Y, 0.0))
        segments[f"foot.{side}"] = ((x * _HIP_X, 0.05, -0.06), (x * _HIP_X, 0.03, 0.16))
    return segments


_SEGMENTS = _segments()


def _skeleton() -> SkeletonData:
    parents = [-1 if p is None else _INDEX[p] for _, p, _ in _JOINTS]
    local = _REST - np.where(np.array(parents)[:, None] >= 0, _REST[parents], 0.0)
    count = len(_JOINTS)
    inverse_binds = np.tile(np.eye(4), (count, 1, 1))
    inverse_binds[:, :3, 3] = -_REST  # rest rotations are identities: world = translate(rest)
    return SkeletonData(
        JOINT_NAMES,
        parents,
        local,
        np.tile([0.0, 0.0, 0.0, 1.0], (count, 1)),
        np.ones((count, 3)),
        np.arange(count),
        inverse_binds,
        source="<procedural hiker>",
    )


# --- texture -------------------------------------------------------------------------------

_TEXTURE_SIZE = 128
# Regions of the texture in pixels: (x, y from the top, width, height).
_REGIONS = {
    "head": (0, 0, 64, 32),
    "hat": (64, 0, 64, 16),
    "pack": (64, 16, 48, 16),
    "roll": (112, 16, 16, 16),
    "torso": (0, 32, 64, 48),
    "sleeve": (64, 32, 32, 48),
    "skin": (96, 32, 16, 16),
    "legs": (0, 80, 64, 48),
    "boots": (64, 80, 48, 32),
}
_SKIN = (0.85, 0.64, 0.5)
_HAIR = (0.27, 0.17, 0.1)
_BEARD = (0.4, 0.25, 0.14)
_TROUSERS = (0.36, 0.33, 0.23)
_LEATHER = (0.36, 0.22, 0.12)
_STRAP = (0.24, 0.18, 0.12)


def _uv_rect(region: str) -> tuple[float, float, float, float]:
    """(u0, v0, u1, v1) of a region in OpenGL UVs (v up), inset half a texel."""
    x, y, w, h = _REGIONS[region]
    size = _TEXTURE_SIZE
    return (
        (x + 0.5) / size,
        1.0 - (y + h - 0.5) / size,
        (x + w - 0.5) / size,
        1.0 - (y + 0.5) / size,
    )


@dataclass(frozen=True, slots=True)
class _Canvas:
    """A region's pixel grid: local s (u, 0..1 left to right), t (v, 0..1 bottom to top), the
    angle around a lofted piece (0 at its front) and pixel coordinates for per-pixel noise."""

    s: np.ndarray
    t: np.ndarray
    px: np.ndarray
    py: np.ndarray

    @property
    def angle(self) -> np.ndarray:
        return (self.s - 0.5) * 2.0 * np.pi


def _canvas(region: str) -> _Canvas:
    x, y, w, h = _REGIONS[region]
    py, px = np.mgrid[y : y + h, x : x + w]
    return _Canvas((px - x) / (w - 1.0), 1.0 - (py - y) / (h - 1.0), px, py)


def _fill(colour: Sequence[float], c: _Canvas, grain: float = 0.08, seed: int = 0) -> np.ndarray:
    """A flat colour with a little per-pixel grain, (h, w, 3)."""
    noise = hash_floats(seed, c.px, c.py) - 0.5
    return np.asarray(colour) * (1.0 + grain * noise)[..., None]


def _mix(rgb: np.ndarray, colour: Sequence[float], amount: np.ndarray | float) -> np.ndarray:
    amount = np.broadcast_to(np.asarray(amount, dtype=np.float64), rgb.shape[:2])
    return rgb + (np.asarray(colour) - rgb) * amount[..., None]


def _band(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    return ((x >= lo) & (x <= hi)).astype(np.float64)


def _plaid(c: _Canvas) -> np.ndarray:
    """Red flannel: dark stripes every 8 texels both ways, a thin ochre thread between."""
    rgb = _fill((0.62, 0.16, 0.13), c, 0.1, seed=3)
    across, down = (c.px % 8 < 2).astype(float), (c.py % 8 < 2).astype(float)
    rgb *= (1.0 - 0.32 * across - 0.32 * down + 0.1 * across * down)[..., None]
    thread = ((c.px % 8 == 5) | (c.py % 8 == 5)).astype(float)
    return _mix(rgb, (0.72, 0.55, 0.25), 0.35 * thread)


def _trousers(c: _Canvas) -> np.ndarray:
    return _fill(_TROUSERS, c, 0.12, seed=5)


def _paint_head(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), 1.44 + c.t * (_HEAD_TOP - 1.44)
    rgb = _fill(_SKIN, c, 0.05, seed=1)
    cheeks = np.exp(-(((y - 1.64) / 0.015) ** 2) - ((a - 0.55) / 0.2) ** 2)
    rgb = _mix(rgb, (0.88, 0.52, 0.42), 0.35 * cheeks)
    ears = _band(a, np.pi / 2 - 0.18, np.pi / 2 + 0.18) * _band(y, 1.625, 1.685)
    rgb *= (1.0 - 0.12 * ears)[..., None]
    hairline = 1.72 - 0.11 * np.clip((a - 0.9) / 1.0, 0.0, 1.0)
    rgb = _mix(rgb, _HAIR, (y > hairline).astype(float))
    beard_top = 1.625 - 0.05 * np.clip((a - 0.45) / 0.9, 0.0, 1.0)
    beard = (y >= 1.55) * (y < beard_top) * (a < 1.4)
    rgb = _mix(rgb, _BEARD, 0.9 * beard)
    rgb = _mix(rgb, _BEARD, _band(y, 1.612, 1.63) * (a < 0.42))  # moustache
    rgb = _mix(rgb, (0.42, 0.2, 0.17), _band(y, 1.597, 1.607) * (a < 0.2))  # mouth
    rgb = _mix(rgb, (0.1, 0.08, 0.07), _band(y, 1.671, 1.689) * _band(a, 0.27, 0.45))  # eyes
    return _mix(rgb, _HAIR, _band(y, 1.697, 1.708) * _band(a, 0.22, 0.52))  # brows


def _paint_hat(c: _Canvas) -> np.ndarray:
    rgb = _fill((0.44, 0.37, 0.23), c, 0.1, seed=7)
    rgb *= (1.0 - 0.3 * (c.t < 0.25))[..., None]  # under the brim
    return _mix(rgb, (0.22, 0.14, 0.09), _band(c.t, 0.5, 0.62))  # hat band


def _paint_torso(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), 0.80 + c.t * 0.70
    rgb = _plaid(c)
    rgb *= (1.0 - 0.15 * (a < 0.06))[..., None]  # button placket
    buttons = (a < 0.04) & (np.abs((y - 1.08) % 0.07 - 0.035) > 0.028) & (y > 1.06)
    rgb = _mix(rgb, (0.88, 0.84, 0.74), buttons & (y < 1.44))
    rgb *= (1.0 - 0.25 * (y > 1.455))[..., None]  # collar
    straps = _band(np.abs(a - 0.5), 0.0, 0.09) * _band(y, 1.1, 1.5)
    straps += _band(np.abs(a - (np.pi - 0.5)), 0.0, 0.1) * _band(y, 1.3, 1.5)
    straps += _band(a, 0.0, 0.5) * _band(y, 1.325, 1.342)  # chest strap
    rgb = _mix(rgb, _STRAP, np.clip(straps, 0.0, 1.0))
    rgb = np.where((y < 0.995)[..., None], _trousers(c), rgb)
    belt = _band(y, 0.995, 1.04)
    rgb = _mix(rgb, (0.27, 0.16, 0.09), belt)
    return _mix(rgb, (0.78, 0.64, 0.3), belt * (a < 0.13) * _band(y, 1.0, 1.035))  # buckle


def _paint_sleeve(c: _Canvas) -> np.ndarray:
    y = 0.90 + c.t * 0.605
    rgb = _plaid(c)
    return rgb * (1.0 - 0.22 * _band(y, 0.9, 0.955))[..., None]  # cuff


def _paint_legs(c: _Canvas) -> np.ndarray:
    side, y = np.abs(np.abs(c.angle) - np.pi / 2), 0.13 + c.t * 0.87
    rgb = _trousers(c)
    rgb *= (1.0 - 0.2 * (side < 0.07))[..., None]  # outer seam
    pocket = (side < 0.42) & _band(y, 0.6, 0.75).astype(bool)
    edge = pocket & ((side > 0.34) | (y < 0.612) | _band(y, 0.715, 0.725).astype(bool))
    rgb *= (1.0 - 0.07 * pocket - 0.18 * edge)[..., None]
    rgb *= (1.0 + 0.1 * np.exp(-(((y - 0.5) / 0.04) ** 2)) * (np.abs(c.angle) < 0.6))[..., None]
    return rgb * (1.0 - 0.15 * (y < 0.17))[..., None]  # cuff


def _paint_boots(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), c.t * _BOOT_TOP
    rgb = _fill(_LEATHER, c, 0.12, seed=9)
    rgb *= (1.0 - 0.15 * ((a < 0.7) & (y < 0.055)))[..., None]  # toe cap
    laces = (a < 0.24) & (y > 0.07) & (((c.px + c.py) % 3 == 0) | ((c.px - c.py) % 3 == 0))
    rgb = _mix(rgb, (0.74, 0.64, 0.45), laces)
    rgb = _mix(rgb, (0.5, 0.36, 0.22), _band(y, 0.013, 0.022))  # welt
    rgb = _mix(rgb, (0.13, 0.11, 0.1), y < 0.013)  # sole
    return rgb * (1.0 - 0.2 * (y > 0.17))[..., None]


def _paint_pack(c: _Canvas) -> np.ndarray:
    a, y = np.abs(c.angle), 1.02 + c.t * 0.41
    rgb = _fill((0.72, 0.38, 0.15), c, 0.12, seed=11)
    rgb *= (1.0 - 0.2 * (np.abs(a - np.pi / 2) < 0.1))[..., None]  # side seams
    flap = y > 1.33
    rgb *= (1.0 - 0.2 * flap - 0.2 * _band(y, 1.33, 1.342))[..., None]
    pocket = (a > 2.45) & _band(y, 1.08, 1.25).astype(bool)
    rgb *= (1.0 - 0.1 * pocket - 0.15 * (pocket & ((a < 2.55) | (y > 1.235))))[..., None]
    buckles = _band(np.abs(a - (np.pi - 0.35)), 0.0, 0.12) * _band(y, 1.3, 1.34)
    return _mix(rgb, (0.7, 0.7, 0.66), buckles)


def _paint_roll(c: _Canvas) -> np.ndarray:
    rgb = _fill((0.33, 0.4, 0.52), c, 0.1, seed=13)
    rgb *= (1.0 + 0.2 * (c.py % 4 == 0))[..., None]
    straps = _band(c.t, 0.17, 0.26) + _band(c.t, 0.74, 0.83)
    return _mix(rgb, _STRAP, straps)


def _texture() -> ImageData:
    painters: dict[str, Callable[[_Canvas], np.ndarray]] = {
        "head": _paint_head,
        "hat": _paint_hat,
        "pack": _paint_pack,
        "roll": _paint_roll,
        "torso": _paint_torso,
        "sleeve": _paint_sleeve,
        "skin": lambda c: _fill(_SKIN, c, 0.05, seed=2),
        "legs": _paint_legs,
        "boots": _paint_boots,
    }
    rgb = np.full((_TEXTURE_SIZE, _TEXTURE_SIZE, 3), 0.3)  # unused texels: no black to bleed
    for region, paint in painters.items():
        x, y, w, h = _REGIONS[region]
        rgb[y : y + h, x : x + w] = paint(_canvas(region))
    pixels = np.empty((_TEXTURE_SIZE, _TEXTURE_SIZE, 4), dtype=np.uint8)
    pixels[..., :3] = np.clip(rgb * 255.0 + 0.5, 0, 255).astype(np.uint8)
    pixels[..., 3] = 255
    return ImageData(pixels, source="<procedural hiker texture>")


# --- geometry ------------------------------------------------------------------------------


@dataclass(slots=True)
class _Piece:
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


def _loft(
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
) -> _Piece:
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
    u0, v0, u1, v1 = _uv_rect(region)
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
    return _Piece(positions, normals, uvs, indices, anchors, tuple(bones), softness)


def _vertical(
    rings: Sequence[Sequence[float]],
    region: str,
    segments: int,
    bones: Sequence[str],
    centre: Callable[[np.ndarray], np.ndarray],
    v_range: tuple[float, float] | None,
    ring_v: Sequence[float] | None = None,
    **options,
) -> _Piece:
    """A loft of horizontal rings (y, half-width x, half-depth z, z offset) stacked upward
    around ``centre(y)`` (K, 3); v is the height across ``v_range`` (low, high), or each
    ring's ``ring_v``."""
    y, rx, rz, dz = (np.array([ring[k] for ring in rings], dtype=np.float64) for k in range(4))
    centres = centre(y) + np.stack([np.zeros_like(y), np.zeros_like(y), dz], axis=1)
    if ring_v is not None:
        v = np.asarray(ring_v, dtype=np.float64)
    else:
        v = (y - v_range[0]) / (v_range[1] - v_range[0])
    return _loft(centres, rx, rz, v, region, segments, bones, **options)


def _at(x: float, z: float = 0.0) -> Callable[[np.ndarray], np.ndarray]:
    return lambda y: np.stack([np.full_like(y, x), y, np.full_like(y, z)], axis=1)


def _along(
    points: Sequence[tuple[float, float]], sign: float
) -> Callable[[np.ndarray], np.ndarray]:
    """Centres on the polyline through (y, x) points (sorted by y), x mirrored by ``sign``."""
    ys, xs = np.array(points).T
    return lambda y: np.stack([sign * np.interp(y, ys, xs), y, np.zeros_like(y)], axis=1)


_HEAD_TOP = 1.782
_BOOT_TOP = 0.18

# (y, half-width, half-depth, forward offset), bottom to top.
_TORSO = [
    (0.80, 0.0, 0.0, 0.0),
    (0.81, 0.08, 0.06, 0.0),
    (0.84, 0.135, 0.095, -0.005),
    (0.89, 0.16, 0.105, -0.01),
    (0.95, 0.165, 0.105, -0.005),
    (1.00, 0.158, 0.1, 0.0),
    (1.04, 0.152, 0.098, 0.005),
    (1.10, 0.148, 0.098, 0.01),
    (1.18, 0.152, 0.105, 0.015),
    (1.26, 0.158, 0.112, 0.018),
    (1.33, 0.162, 0.113, 0.015),
    (1.39, 0.168, 0.105, 0.005),
    (1.435, 0.168, 0.09, -0.005),
    (1.465, 0.135, 0.072, -0.01),
    (1.49, 0.075, 0.055, -0.01),
    (1.50, 0.0, 0.0, -0.01),
]
_HEAD = [
    (1.44, 0.048, 0.05, -0.005),
    (1.50, 0.048, 0.05, -0.005),
    (1.535, 0.055, 0.06, 0.0),
    (1.555, 0.075, 0.083, 0.012),
    (1.575, 0.084, 0.096, 0.014),
    (1.61, 0.089, 0.102, 0.012),
    (1.645, 0.092, 0.105, 0.006),
    (1.68, 0.093, 0.105, 0.0),
    (1.715, 0.09, 0.1, -0.006),
    (1.745, 0.078, 0.086, -0.01),
    (1.768, 0.052, 0.057, -0.012),
    (_HEAD_TOP, 0.0, 0.0, -0.012),
]
# (y, radius, v): the brim's edges and the crown's foot are creases (repeated rings).
_HAT = [
    (1.703, 0.098, 0.0),
    (1.699, 0.2, 0.25),
    (1.699, 0.2, 0.25),
    (1.711, 0.2, 0.3),
    (1.711, 0.2, 0.3),
    (1.716, 0.108, 0.5),
    (1.716, 0.108, 0.5),
    (1.795, 0.1, 0.85),
    (1.81, 0.088, 0.92),
    (1.818, 0.05, 0.97),
    (HEIGHT, 0.0, 1.0),
]
_ARM = [
    (0.9, 0.0, 0.0, 0.0),
    (0.905, 0.036, 0.036, 0.0),
    (0.905, 0.036, 0.036, 0.0),
    (0.93, 0.037, 0.037, 0.0),
    (0.96, 0.038, 0.038, 0.0),
    (1.03, 0.041, 0.041, 0.0),
    (1.1, 0.044, 0.044, 0.0),
    (1.15, 0.045, 0.045, 0.0),
    (1.2, 0.047, 0.047, 0.0),
    (1.27, 0.05, 0.05, 0.0),
    (1.34, 0.053, 0.053, 0.0),
    (1.4, 0.056, 0.056, 0.0),
    (1.45, 0.055, 0.055, 0.0),
    (1.48, 0.045, 0.045, 0.0),
    (1.5, 0.022, 0.022, 0.0),
    (1.505, 0.0, 0.0, 0.0),
]
_ARM_LINE = [(_WRIST[1], _WRIST[0]), (_ELBOW[1], _ELBOW[0]), (_SHOULDER[1], _SHOULDER[0])]
_HAND = [
    (0.715, 0.0, 0.0, 0.0),
    (0.725, 0.012, 0.022, 0.0),
    (0.75, 0.016, 0.036, 0.0),
    (0.79, 0.019, 0.042, 0.0),
    (0.83, 0.022, 0.043, 0.0),
    (0.87, 0.021, 0.034, 0.0),
    (0.915, 0.022, 0.03, 0.0),
    (0.92, 0.0, 0.0, 0.0),
]
_LEG = [
    (0.13, 0.0, 0.0, 0.005),
    (0.13, 0.06, 0.066, 0.005),
    (0.13, 0.06, 0.066, 0.005),
    (0.16, 0.062, 0.068, 0.005),
    (0.22, 0.056, 0.06, 0.0),
    (0.3, 0.058, 0.064, -0.008),
    (0.38, 0.06, 0.066, -0.012),
    (0.45, 0.057, 0.06, -0.004),
    (0.5, 0.058, 0.061, 0.004),
    (0.56, 0.062, 0.066, 0.006),
    (0.65, 0.07, 0.074, 0.006),
    (0.75, 0.078, 0.08, 0.004),
    (0.85, 0.084, 0.086, 0.0),
    (0.93, 0.082, 0.084, -0.005),
    (0.98, 0.06, 0.06, -0.005),
    (1.0, 0.0, 0.0, -0.005),
]
_BOOT = [
    (0.0, 0.0, 0.0, 0.048),
    (0.0, 0.05, 0.125, 0.048),
    (0.0, 0.05, 0.125, 0.048),
    (0.015, 0.052, 0.127, 0.048),
    (0.045, 0.05, 0.118, 0.045),
    (0.075, 0.047, 0.098, 0.03),
    (0.1, 0.045, 0.072, 0.005),
    (0.14, 0.047, 0.06, -0.01),
    (_BOOT_TOP, 0.05, 0.06, -0.01),
    (_BOOT_TOP, 0.05, 0.06, -0.01),
    (_BOOT_TOP - 0.005, 0.0, 0.0, -0.01),
]
_PACK = [
    (1.02, 0.0, 0.0, 0.0),
    (1.025, 0.12, 0.06, 0.0),
    (1.06, 0.14, 0.072, 0.0),
    (1.3, 0.14, 0.075, 0.0),
    (1.38, 0.135, 0.07, 0.0),
    (1.42, 0.115, 0.055, 0.0),
    (1.43, 0.0, 0.0, 0.0),
]
_PACK_Z = -0.165


def _pieces() -> list[_Piece]:
    torso_bones = ("hips", "spine", "chest")
    head = ("head",)
    pieces = [
        _vertical(_TORSO, "torso", 16, torso_bones, _at(0.0), (0.8, 1.5), softness=0.05,
                  anchor="axis"),
        _vertical(_HEAD, "head", 16, ("chest", "neck", "head"), _at(0.0), (1.44, _HEAD_TOP),
                  softness=0.03),
        _vertical([(y, 0.93 * r, r, 0.0) for y, r, _ in _HAT], "hat", 16, head, _at(0.0),
                  None, ring_v=[v for _, _, v in _HAT], anchor="vertex"),
        _vertical(_PACK, "pack", 12, torso_bones, _at(0.0, _PACK_Z), (1.02, 1.43),
                  softness=0.05, exponent=4.0, anchor="axis"),
    ]  # fmt: skip
    roll_x = np.array([-0.175, -0.17, -0.17, 0.17, 0.17, 0.175])
    roll_r = np.array([0.0, 0.052, 0.052, 0.052, 0.052, 0.0])
    roll = np.stack([roll_x, np.full(6, 1.48), np.full(6, -0.16)], axis=1)
    pieces.append(
        _loft(roll, roll_r, roll_r, (roll_x + 0.175) / 0.35, "roll", 10, ("chest",),
              axis=(1.0, 0.0, 0.0), front=(0.0, 0.0, -1.0))
    )  # fmt: skip
    nose_z = np.array([0.1, 0.118, 0.128, 0.131])
    nose = np.stack([np.zeros(4), [1.648, 1.645, 1.636, 1.634], nose_z], axis=1)
    pieces.append(
        _loft(nose, [0.011, 0.011, 0.009, 0.0], [0.018, 0.016, 0.01, 0.0],
              np.linspace(0, 1, 4), "skin", 6, head, axis=(0.0, 0.0, 1.0), front=(0.0, 1.0, 0.0))
    )  # fmt: skip
    for side, sign in (("L", 1.0), ("R", -1.0)):
        arm = (f"upper_arm.{side}", f"forearm.{side}")
        hand = (f"forearm.{side}", f"hand.{side}")
        arm_line = [*_ARM_LINE, (1.51, 0.172)]
        hand_line = [(_FINGERTIP[1], _FINGERTIP[0]), (_WRIST[1], _WRIST[0]), (1.0, _WRIST[0])]
        leg = (f"thigh.{side}", f"shin.{side}")
        pieces += [
            _vertical(_ARM, "sleeve", 10, arm, _along(arm_line, sign), (0.9, 1.505),
                      softness=0.045),
            _vertical(_HAND, "skin", 8, hand, _along(hand_line, sign), (0.715, 0.92),
                      softness=0.02),
            _vertical(_LEG, "legs", 10, leg, _at(sign * _HIP_X), (0.13, 1.0), softness=0.05),
            _vertical(_BOOT, "boots", 12, (f"shin.{side}", f"foot.{side}"), _at(sign * _HIP_X),
                      (0.0, _BOOT_TOP), softness=0.03, exponent=3.0, anchor="vertex"),
            _thumb(sign, f"hand.{side}"),
        ]  # fmt: skip
    return pieces


def _thumb(sign: float, bone: str) -> _Piece:
    base = np.array([sign * 0.238, 0.865, 0.028])
    tip = np.array([sign * 0.232, 0.805, 0.05])
    t = np.array([0.0, 0.5, 0.9, 1.0])
    radius = np.array([0.013, 0.012, 0.01, 0.0])
    return _loft(base + t[:, None] * (tip - base), radius, radius, t, "skin", 6, (bone,),
                 axis=tip - base, front=(sign, 0.0, 0.0))  # fmt: skip


def _distances(points: np.ndarray, bones: Sequence[str]) -> np.ndarray:
    """Squared distance of each point (N, 3) to each bone's segment: (N, B)."""
    a = np.array([_SEGMENTS[b][0] for b in bones])
    b = np.array([_SEGMENTS[b][1] for b in bones])
    ab = b - a
    rel = points[:, None] - a[None]
    t = np.clip((rel * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    return ((points[:, None] - closest) ** 2).sum(-1)


def _skin_weights(piece: _Piece) -> tuple[np.ndarray, np.ndarray]:
    """(joints, weights) (N, 4): 1 / (d^2 + softness^2)^2 for the distance d to each bone of the
    piece, the strongest four kept, weights under 1% dropped, normalised."""
    n, bones = len(piece.positions), piece.bones
    raw = 1.0 / (_distances(piece.anchors, bones) + piece.softness**2) ** 2
    order = np.argsort(-raw, axis=1)[:, :4]
    weights = np.take_along_axis(raw, order, axis=1)
    weights /= weights.sum(axis=1, keepdims=True)
    weights = np.where(weights < 0.01, 0.0, weights)
    weights /= weights.sum(axis=1, keepdims=True)
    slots = np.array([_INDEX[b] for b in bones])[order]
    joints = np.zeros((n, 4), np.uint16)
    out = np.zeros((n, 4), np.float32)
    width = min(4, len(bones))
    joints[:, :width] = np.where(weights > 0.0, slots, 0)
    out[:, :width] = weights
    return joints, out


def _mesh() -> MeshData:
    pieces = _pieces()
    offsets = np.cumsum([0] + [len(p.positions) for p in pieces[:-1]])
    skins = [_skin_weights(p) for p in pieces]
    return MeshData(
        np.concatenate([p.positions for p in pieces]),
        np.concatenate([p.normals for p in pieces]),
        np.concatenate([p.uvs for p in pieces]),
        np.concatenate([p.indices + o for p, o in zip(pieces, offsets, strict=True)]),
        name="hiker",
        joints=np.concatenate([j for j, _ in skins]),
        weights=np.concatenate([w for _, w in skins]),
    )


# --- key frames ----------------------------------------------------------------------------


def _quat(axis: Sequence[float], angle: float) -> np.ndarray:
    """xyzw quaternion turning ``angle`` radians about a unit ``axis``."""
    half = 0.5 * angle
    return np.array([*(np.asarray(axis, dtype=np.float64) * math.sin(half)), math.cos(half)])


def _qx(angle: float) -> np.ndarray:
    return _quat((1.0, 0.0, 0.0), angle)


def _qy(angle: float) -> np.ndarray:
    return _quat((0.0, 1.0, 0.0), angle)


def _qz(angle: float) -> np.ndarray:
    return _quat((0.0, 0.0, 1.0), angle)


def _qmul(*qs: np.ndarray) -> np.ndarray:
    """Hamilton product q1 q2 ... (the rightmost turns first)."""
    out = np.array([0.0, 0.0, 0.0, 1.0])
    for q in qs:
        x1, y1, z1, w1 = out
        x2, y2, z2, w2 = q
        out = np.array(
            [
                w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
                w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            ]
        )
    return out


def _qinv(q: np.ndarray) -> np.ndarray:
    return q * [-1.0, -1.0, -1.0, 1.0]


def _qrot(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return _qmul(q, np.append(v, 0.0), _qinv(q))[:3]


_RAD = math.pi / 180.0
_SWING_TANGENT_START = np.array([0.6, 1.0, 1.0])  # (y, z, pitch)
_SWING_TANGENT_END = np.array([1.0, 1.0, 1.0])
# Sole points the foot rolls over, relative to the ankle (y up, z forward) in the rest pose.
_HEEL = (0.005 - _ANKLE_Y, -0.075)
_TOE = (0.008 - _ANKLE_Y, 0.165)


@dataclass(frozen=True, slots=True)
class _Gait:
    """A walking or running cycle. Angles in degrees; phase 0 is the left heel striking.

    Stance (a fraction ``stance`` of the cycle): the foot is planted while the hips pass over
    it, its ground point moving back at ``speed``; it lands toes up by ``heel_pitch`` and rolls
    flat over the first ``heel_roll`` of the stance, and from ``toe_roll`` on peels up onto the
    toe, up to ``toe_pitch``. Swing: a smooth arc ``lift`` high back to the next strike.
    """

    period: float
    speed: float
    stance: float
    heel_roll: float
    toe_roll: float
    heel_pitch: float
    toe_pitch: float
    lift: float
    lift_skew: float  # < 1 lifts early in the swing (a runner's heel kick)
    toe_up: float
    stance_shift: float  # moves the stance forward (+) or back under the hips
    hips_height: float
    bob: float  # how far the hips rise and fall, twice a cycle
    bob_peak: float  # phase of the highest point (a walk: near mid-stance; a run: in flight)
    hip_yaw: float
    hip_roll: float
    hip_sway: float
    hip_pitch: float
    spine_lean: float
    chest_lean: float
    arm_swing: float
    arm_offset: float
    elbow: float
    elbow_swing: float
    arm_out: float
    foot_x: float

    @property
    def step(self) -> float:
        """How far the planted foot travels back under the body."""
        return self.speed * self.stance * self.period


_WALK = _Gait(
    period=WALK_PERIOD, speed=WALK_SPEED, stance=0.58, heel_roll=0.15, toe_roll=0.62,
    heel_pitch=14.0, toe_pitch=28.0, lift=0.0, lift_skew=0.7, toe_up=8.0,
    stance_shift=-0.04, hips_height=_HIPS_Y - 0.033, bob=0.019, bob_peak=0.25, hip_yaw=6.0,
    hip_roll=3.0,
    hip_sway=0.015, hip_pitch=2.0, spine_lean=2.0, chest_lean=1.0, arm_swing=20.0,
    arm_offset=0.0, elbow=12.0, elbow_swing=10.0, arm_out=5.0, foot_x=_HIP_X,
)  # fmt: skip
_RUN = _Gait(
    period=RUN_PERIOD, speed=RUN_SPEED, stance=0.32, heel_roll=0.12, toe_roll=0.45,
    heel_pitch=6.0, toe_pitch=38.0, lift=0.26, lift_skew=0.55, toe_up=10.0,
    stance_shift=-0.06, hips_height=_HIPS_Y - 0.07, bob=0.025, bob_peak=0.41, hip_yaw=9.0,
    hip_roll=2.0,
    hip_sway=0.006, hip_pitch=5.0, spine_lean=7.0, chest_lean=4.0, arm_swing=38.0,
    arm_offset=-8.0, elbow=88.0, elbow_swing=12.0, arm_out=7.0, foot_x=0.085,
)  # fmt: skip


def _stance_foot(g: _Gait, s: float) -> np.ndarray:
    """(ankle y, ankle z, pitch radians, toes down > 0) at stance fraction ``s``: the foot is
    still on the ground, rolling about its heel, then flat, then about its toe."""
    flat_z = g.step / 2.0 + g.stance_shift - g.step * s
    if s < g.heel_roll:
        pitch, pivot = -g.heel_pitch * _RAD * (1.0 - s / g.heel_roll) ** 2, _HEEL
    elif s > g.toe_roll:
        pitch, pivot = g.toe_pitch * _RAD * ((s - g.toe_roll) / (1.0 - g.toe_roll)) ** 2, _TOE
    else:
        return np.array([_ANKLE_Y, flat_z, 0.0])
    oy, oz = -pivot[0], -pivot[1]  # pivot -> ankle
    c, sn = math.cos(pitch), math.sin(pitch)
    return np.array(
        [_ANKLE_Y + pivot[0] + oy * c - oz * sn, flat_z + pivot[1] + oy * sn + oz * c, pitch]
    )


def _foot(g: _Gait, phase: float) -> np.ndarray:
    """Ankle (y, z) and foot pitch at ``phase`` of the cycle (0 = this foot's heel strike)."""
    phase %= 1.0
    if phase < g.stance:
        return _stance_foot(g, phase / g.stance)
    u = (phase - g.stance) / (1.0 - g.stance)
    eps = 1e-5
    start, end = _stance_foot(g, 1.0), _stance_foot(g, 0.0)
    scale = (1.0 - g.stance) / g.stance / eps  # d/ds -> d/du
    # Full speed along z, so the foot leaves and lands without a jolt; only part of the
    # heel's rise and fall, which would otherwise carry it into a high march.
    d_start = (start - _stance_foot(g, 1.0 - eps)) * scale * _SWING_TANGENT_START
    d_end = (_stance_foot(g, eps) - end) * scale * _SWING_TANGENT_END
    h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
    h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
    out = h00 * start + h10 * d_start + h01 * end + h11 * d_end
    bump = math.sin(math.pi * u**g.lift_skew) ** 2
    return out + np.array([g.lift * bump, 0.0, -g.toe_up * _RAD * bump])


def _leg_ik(
    hips_t: np.ndarray,
    hips_q: np.ndarray,
    side: float,
    ankle: np.ndarray,
    pitch: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local rotations (thigh, shin, foot) putting the ankle at ``ankle`` (model space) with
    the foot pitched ``pitch`` (world, toes down > 0): a roll about Z aims the leg's plane,
    then the knee bends forward in it."""
    hip = hips_t + _qrot(hips_q, np.array([side * _HIP_X, _HIP_Y - _HIPS_Y, 0.0]))
    d = ankle - hip
    roll = math.atan2(d[0], -d[1])
    down = math.hypot(d[0], d[1])
    reach = min(max(math.hypot(down, d[2]), abs(_THIGH - _SHIN) + 1e-6), (_THIGH + _SHIN) - 1e-6)
    aim = math.atan2(d[2], down)  # forward from straight down
    cos_hip = (_THIGH**2 + reach**2 - _SHIN**2) / (2.0 * _THIGH * reach)
    cos_knee = (_THIGH**2 + _SHIN**2 - reach**2) / (2.0 * _THIGH * _SHIN)
    swing = aim + math.acos(max(-1.0, min(1.0, cos_hip)))
    knee = math.pi - math.acos(max(-1.0, min(1.0, cos_knee)))
    thigh_world = _qmul(_qz(roll), _qx(-swing))
    shin = _qx(knee)
    foot = _qmul(_qinv(_qmul(thigh_world, shin)), _qx(pitch))
    return _qmul(_qinv(hips_q), thigh_world), shin, foot


def _upper_body(
    pose: dict[str, np.ndarray],
    yaw: float,
    roll: float,
    spine: float,
    chest: float,
    level: float,
) -> None:
    """Shoulders turn against the hips' ``yaw``, the spine straightens their ``roll``, the
    trunk leans by ``spine`` and ``chest``, and neck and head take back ``level`` so the
    eyes stay on the horizon."""
    pose["spine"] = _qmul(_qy(-0.7 * yaw), _qz(-0.6 * roll), _qx(spine))
    pose["chest"] = _qmul(_qy(-0.7 * yaw), _qx(chest))
    pose["neck"] = _qmul(_qy(0.2 * yaw), _qx(-0.5 * level))
    pose["head"] = _qmul(_qy(0.2 * yaw), _qz(0.6 * roll), _qx(-0.5 * level))


def _arms(pose: dict[str, np.ndarray], swing_l: float, swing_r: float, g: _Gait) -> None:
    """Swings forward (+) in degrees about the shoulder, elbows bending more going forward."""
    for side, sign, swing in (("L", 1.0, swing_l), ("R", -1.0, swing_r)):
        forward = (swing - g.arm_offset) / max(g.arm_swing, 1e-9)
        pose[f"upper_arm.{side}"] = _qmul(_qz(sign * g.arm_out * _RAD), _qx(-swing * _RAD))
        pose[f"forearm.{side}"] = _qx(-(g.elbow + g.elbow_swing * forward) * _RAD)
        pose[f"hand.{side}"] = _qmul(_qz(-sign * 4.0 * _RAD), _qx(-6.0 * _RAD))


def _gait_pose(g: _Gait, t: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(hips translation, local rotation per joint) at time ``t`` of the cycle."""
    c = t / g.period
    mid = 2.0 * math.pi * (c - g.stance / 2.0)  # 0 over the left foot's mid-stance
    yaw = -g.hip_yaw * _RAD * math.cos(2.0 * math.pi * c)  # left hip forward at its strike
    roll = g.hip_roll * _RAD * math.cos(mid)  # the swinging side drops
    hips_t = np.array(
        [
            g.hip_sway * math.cos(mid),
            g.hips_height + g.bob * math.cos(4.0 * math.pi * (c - g.bob_peak)),
            0.0,
        ]
    )
    hips_q = _qmul(_qy(yaw), _qz(roll), _qx(g.hip_pitch * _RAD))
    pose = {"hips": hips_q}
    for side, sign, phase in (("L", 1.0, c), ("R", -1.0, c + 0.5)):
        y, z, pitch = _foot(g, phase)
        thigh, shin, foot = _leg_ik(hips_t, hips_q, sign, np.array([sign * g.foot_x, y, z]), pitch)
        pose[f"thigh.{side}"], pose[f"shin.{side}"], pose[f"foot.{side}"] = thigh, shin, foot
    lean = g.hip_pitch + g.spine_lean + g.chest_lean
    _upper_body(pose, yaw, roll, g.spine_lean * _RAD, g.chest_lean * _RAD, lean * _RAD)
    swing = g.arm_swing * math.cos(2.0 * math.pi * (c - 0.04))  # the arms lag the legs a little
    _arms(pose, g.arm_offset - swing, g.arm_offset + swing, g)
    return hips_t, pose


_IDLE_ARMS = replace(_WALK, elbow=10.0, elbow_swing=3.0, arm_swing=1.5)


def _idle_pose(t: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Breathing (chest and shoulders rise), a slow sway from foot to foot with the feet
    planted, arms hanging loose and the head looking about a little."""
    c = 2.0 * math.pi * t / IDLE_PERIOD
    breath = 0.5 - 0.5 * math.cos(c)
    sway = math.sin(c)
    hips_t = np.array([0.012 * sway, _HIPS_Y - 0.006 - 0.002 * breath, 0.0])
    hips_q = _qmul(_qz(1.2 * _RAD * sway), _qx(1.0 * _RAD))
    pose = {"hips": hips_q}
    for side, sign in (("L", 1.0), ("R", -1.0)):
        ankle = np.array([sign * _HIP_X, _ANKLE_Y, 0.0])
        thigh, shin, foot = _leg_ik(hips_t, hips_q, sign, ankle, 0.0)
        pose[f"thigh.{side}"], pose[f"shin.{side}"], pose[f"foot.{side}"] = thigh, shin, foot
    _upper_body(pose, 0.0, 1.2 * _RAD * sway, (0.5 - 1.0 * breath) * _RAD,
                -1.5 * breath * _RAD, (1.0 - 2.5 * breath) * _RAD)  # fmt: skip
    look = math.sin(c + 1.0)
    pose["head"] = _qmul(_qy(7.0 * _RAD * look), pose["head"])
    g = _IDLE_ARMS
    dangle = g.arm_swing * math.sin(c + 0.6)
    _arms(pose, dangle, -dangle * 0.8, g)
    for side, sign in (("L", 1.0), ("R", -1.0)):  # shoulders lift on the in-breath
        pose[f"upper_arm.{side}"] = _qmul(
            _qz(sign * 1.5 * breath * _RAD), pose[f"upper_arm.{side}"]
        )
    return hips_t, pose


def _clip(name: str, period: float, pose_at: Callable[[float], tuple]) -> AnimationClip:
    """Key frames of ``pose_at`` over one period, LINEAR, the last key the first again."""
    times = np.linspace(0.0, period, KEYS_PER_CYCLE + 1)
    translations = np.zeros((len(times), 3))
    rotations = np.zeros((len(times), len(JOINT_NAMES), 4))
    rotations[..., 3] = 1.0
    for k, t in enumerate(times[:-1]):
        translations[k], pose = pose_at(float(t))
        for joint, q in pose.items():
            rotations[k, _INDEX[joint]] = q / np.linalg.norm(q)
    translations[-1], rotations[-1] = translations[0], rotations[0]
    for k in range(1, len(times) - 1):  # keep each joint's keys on one hemisphere
        flip = (rotations[k] * rotations[k - 1]).sum(axis=1) < 0.0
        rotations[k, flip] *= -1.0
    channels = [Channel(_INDEX["hips"], "translation", Track(times, translations))]
    channels += [
        Channel(j, "rotation", Track(times, rotations[:, j])) for j in range(len(JOINT_NAMES))
    ]
    return AnimationClip(name, channels)


def _clips() -> list[AnimationClip]:
    return [
        _clip(IDLE, IDLE_PERIOD, _idle_pose),
        _clip(WALK, WALK_PERIOD, lambda t: _gait_pose(_WALK, t)),
        _clip(RUN, RUN_PERIOD, lambda t: _gait_pose(_RUN, t)),
    ]


def build_character() -> Model:
    """The hiker: one skinned part (identity matrix) with one textured material, its
    skeleton and the idle, walk and run clips. Faces +Z, feet at y = 0, about 1.82 m tall."""
    material = Material("hiker", texture=_texture(), shine_damper=8.0, reflectivity=0.04)
    return Model(
        [ModelPart(_mesh(), material)],
        source="<procedural hiker>",
        skeleton=_skeleton(),
        animations=_clips(),
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = CliParser(
        prog="python -m game.character",
        description="Write the demo's animated hiker as a binary glTF (.glb) file.",
    )
    parser.add_argument("output", type=Path, help="the .glb file to write")
    args = parser.parse_args(argv)
    print(save_glb(build_character(), args.output))
    return 0


if __name__ == "__main__":
    sys.exit(run_cli(main, "character"))
