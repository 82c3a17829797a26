"""The hiker's skinned mesh: the ring profiles of torso, head, hat, arms, hands, legs, boots,
pack and bedroll, lofted and joined into one MeshData with skin weights.

Each vertex is weighted to the bone segments near it (the inverse fourth power of the
softened distance, at most four, normalised), which blends every joint over a few centimetres.
``build_mesh(LOD_DETAIL)`` is the same figure lofted coarser, the model's far stand-in.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from engine.assets.mesh import MeshData
from game.character.loft import Piece, loft, thin_rings, vertical
from game.character.skeleton import (
    ANKLE_Y,
    BONE_SEGMENTS,
    BOOT_TOP,
    ELBOW,
    FINGERTIP,
    HEAD_TOP,
    HEIGHT,
    HIP_X,
    HIP_Y,
    JOINT_INDEX,
    KNEE_Y,
    SHOULDER,
    WRIST,
)


def _at(x: float, z: float = 0.0) -> Callable[[np.ndarray], np.ndarray]:
    return lambda y: np.stack([np.full_like(y, x), y, np.full_like(y, z)], axis=1)


def _along(
    points: Sequence[tuple[float, float]], sign: float
) -> Callable[[np.ndarray], np.ndarray]:
    """Centres on the polyline through (y, x) points (sorted by y), x mirrored by ``sign``."""
    ys, xs = np.array(points).T
    return lambda y: np.stack([sign * np.interp(y, ys, xs), y, np.zeros_like(y)], axis=1)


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
    (HEAD_TOP, 0.0, 0.0, -0.012),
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
_ARM_LINE = [(WRIST[1], WRIST[0]), (ELBOW[1], ELBOW[0]), (SHOULDER[1], SHOULDER[0])]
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
    (BOOT_TOP, 0.05, 0.06, -0.01),
    (BOOT_TOP, 0.05, 0.06, -0.01),
    (BOOT_TOP - 0.005, 0.0, 0.0, -0.01),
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


LOD_DETAIL = 0.35  # the far stand-in's detail
_RING_TOLERANCE = 0.0035  # metres a thinned profile may stray from the full one, at detail 1


def _segments(full: int, detail: float, least: int) -> int:
    """A loft's segments at ``detail``: ``full`` at 1, else scaled, even and at least ``least``."""
    if detail >= 1.0:
        return full
    return max(least, 2 * round(full * detail / 2))


def _vertical(
    rings: Sequence[tuple[float, ...]],
    region: str,
    segments: int,
    bones: Sequence[str],
    centre: Callable[[np.ndarray], np.ndarray],
    v_range: tuple[float, float] | None,
    detail: float,
    least: tuple[int, int] = (6, 4),
    joints: Sequence[float] = (),
    ring_v: Sequence[float] | None = None,
    **options,
) -> Piece:
    """``vertical`` at ``detail``: the segments scaled (at least ``least[0]``) and the rings
    thinned toward their count scaled (at least ``least[1]``) while the profile strays no more
    than ``_RING_TOLERANCE / detail``, keeping the ends, the creases and the rings nearest the
    heights ``joints``, where the piece bends. At detail 1 it is ``vertical`` itself."""
    count = len(rings) if detail >= 1.0 else max(least[1], round(len(rings) * detail))
    profile = np.array(rings, dtype=np.float64)
    keep = [int(np.argmin(np.abs(profile[:, 0] - y))) for y in joints]
    kept = thin_rings(profile, count, keep, tolerance=_RING_TOLERANCE / detail)
    return vertical(
        [rings[k] for k in kept],
        region,
        _segments(segments, detail, least[0]),
        bones,
        centre,
        v_range,
        ring_v=None if ring_v is None else [ring_v[k] for k in kept],
        **options,
    )


def _pieces(detail: float = 1.0) -> list[Piece]:
    torso_bones = ("hips", "spine", "chest")
    head = ("head",)
    d, big = detail, (8, 4)  # the torso's, head's, hat's and pack's least segments and rings
    spine = (1.10, 1.26)  # the spine's and the chest's joints
    pieces = [
        _vertical(_TORSO, "torso", 16, torso_bones, _at(0.0), (0.8, 1.5), d, big, spine,
                  softness=0.05, anchor="axis"),
        _vertical(_HEAD, "head", 16, ("chest", "neck", "head"), _at(0.0), (1.44, HEAD_TOP), d,
                  big, softness=0.03),
        _vertical([(y, 0.93 * r, r, 0.0) for y, r, _ in _HAT], "hat", 16, head, _at(0.0), None,
                  d, big, ring_v=[v for _, _, v in _HAT], anchor="vertex"),
        _vertical(_PACK, "pack", 12, torso_bones, _at(0.0, _PACK_Z), (1.02, 1.43), d, big,
                  softness=0.05, exponent=4.0, anchor="axis"),
    ]  # fmt: skip
    roll_x = np.array([-0.175, -0.17, -0.17, 0.17, 0.17, 0.175])
    roll_r = np.array([0.0, 0.052, 0.052, 0.052, 0.052, 0.0])
    roll = np.stack([roll_x, np.full(6, 1.48), np.full(6, -0.16)], axis=1)
    pieces.append(
        loft(roll, roll_r, roll_r, (roll_x + 0.175) / 0.35, "roll", _segments(10, d, 6),
              ("chest",), axis=(1.0, 0.0, 0.0), front=(0.0, 0.0, -1.0))
    )  # fmt: skip
    nose_z = np.array([0.1, 0.118, 0.128, 0.131])
    nose = np.stack([np.zeros(4), [1.648, 1.645, 1.636, 1.634], nose_z], axis=1)
    pieces.append(
        loft(nose, [0.011, 0.011, 0.009, 0.0], [0.018, 0.016, 0.01, 0.0], np.linspace(0, 1, 4),
              "skin", _segments(6, d, 3), head, axis=(0.0, 0.0, 1.0), front=(0.0, 1.0, 0.0))
    )  # fmt: skip
    for side, sign in (("L", 1.0), ("R", -1.0)):
        arm = (f"upper_arm.{side}", f"forearm.{side}")
        hand = (f"forearm.{side}", f"hand.{side}")
        arm_line = [*_ARM_LINE, (1.51, 0.172)]
        hand_line = [(FINGERTIP[1], FINGERTIP[0]), (WRIST[1], WRIST[0]), (1.0, WRIST[0])]
        leg = (f"thigh.{side}", f"shin.{side}")
        pieces += [
            _vertical(_ARM, "sleeve", 10, arm, _along(arm_line, sign), (0.9, 1.505), d,
                       joints=[ELBOW[1], SHOULDER[1]], softness=0.045),
            _vertical(_HAND, "skin", 8, hand, _along(hand_line, sign), (0.715, 0.92), d,
                       least=(4, 4), joints=[WRIST[1]], softness=0.02),
            _vertical(_LEG, "legs", 10, leg, _at(sign * HIP_X), (0.13, 1.0), d,
                       joints=[KNEE_Y, HIP_Y], softness=0.05),
            _vertical(_BOOT, "boots", 12, (f"shin.{side}", f"foot.{side}"), _at(sign * HIP_X),
                       (0.0, BOOT_TOP), d, joints=[ANKLE_Y], softness=0.03, exponent=3.0,
                       anchor="vertex"),
            _thumb(sign, f"hand.{side}", _segments(6, d, 3)),
        ]  # fmt: skip
    return pieces


def _thumb(sign: float, bone: str, segments: int = 6) -> Piece:
    base = np.array([sign * 0.238, 0.865, 0.028])
    tip = np.array([sign * 0.232, 0.805, 0.05])
    t = np.array([0.0, 0.5, 0.9, 1.0])
    radius = np.array([0.013, 0.012, 0.01, 0.0])
    return loft(base + t[:, None] * (tip - base), radius, radius, t, "skin", segments, (bone,),
                 axis=tip - base, front=(sign, 0.0, 0.0))  # fmt: skip


def _distances(points: np.ndarray, bones: Sequence[str]) -> np.ndarray:
    """Squared distance of each point (N, 3) to each bone's segment: (N, B)."""
    a = np.array([BONE_SEGMENTS[b][0] for b in bones])
    b = np.array([BONE_SEGMENTS[b][1] for b in bones])
    ab = b - a
    rel = points[:, None] - a[None]
    t = np.clip((rel * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    return ((points[:, None] - closest) ** 2).sum(-1)


def _skin_weights(piece: Piece) -> tuple[np.ndarray, np.ndarray]:
    """(joints, weights) (N, 4): 1 / (d^2 + softness^2)^2 for the distance d to each bone of the
    piece, the strongest four kept, weights under 1% dropped, normalised."""
    n, bones = len(piece.positions), piece.bones
    raw = 1.0 / (_distances(piece.anchors, bones) + piece.softness**2) ** 2
    order = np.argsort(-raw, axis=1)[:, :4]
    weights = np.take_along_axis(raw, order, axis=1)
    weights /= weights.sum(axis=1, keepdims=True)
    weights = np.where(weights < 0.01, 0.0, weights)
    weights /= weights.sum(axis=1, keepdims=True)
    slots = np.array([JOINT_INDEX[b] for b in bones])[order]
    joints = np.zeros((n, 4), np.uint16)
    out = np.zeros((n, 4), np.float32)
    width = min(4, len(bones))
    joints[:, :width] = np.where(weights > 0.0, slots, 0)
    out[:, :width] = weights
    return joints, out


def build_mesh(detail: float = 1.0) -> MeshData:
    """The hiker's mesh. A ``detail`` in (0, 1) makes a coarser one of the same figure, for
    distance and the far shadow cascades: fewer segments around each loft and fewer rings
    along it, with the same texture regions, skeleton and weighting (``LOD_DETAIL``: 837
    triangles to 2,810)."""
    if not 0.0 < detail <= 1.0:
        raise ValueError(f"detail must be in (0, 1], not {detail}")
    pieces = _pieces(detail)
    offsets = np.cumsum([0] + [len(p.positions) for p in pieces[:-1]])
    skins = [_skin_weights(p) for p in pieces]
    return MeshData(
        np.concatenate([p.positions for p in pieces]),
        np.concatenate([p.normals for p in pieces]),
        np.concatenate([p.uvs for p in pieces]),
        np.concatenate([p.indices + o for p, o in zip(pieces, offsets, strict=True)]),
        name="hiker" if detail == 1.0 else f"hiker lod {detail:g}",
        joints=np.concatenate([j for j, _ in skins]),
        weights=np.concatenate([w for _, w in skins]),
    )
