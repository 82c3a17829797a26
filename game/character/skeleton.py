"""The hiker's measurements and its 17-joint skeleton: the joint table with each joint's rest
position, the bone segments skin weights are measured against, and the SkeletonData.

The rest pose is the bind pose: every joint's rest rotation is the identity, so each inverse
bind is just a translation. The figure stands with its feet on y = 0, faces +Z (its left hand
is on +X) and is HEIGHT tall with the hat. The measurements live here because the mesh, the
texture and the leg IK all read them.
"""

from __future__ import annotations

import numpy as np

from engine.animation.skeleton import SkeletonData

HEIGHT = 1.82  # to the top of the hat
HEAD_TOP = 1.782  # the crown, under the hat
BOOT_TOP = 0.18
# (x, y) of the left arm's joints and fingertip; the legs' x and joint heights.
SHOULDER, ELBOW, WRIST, FINGERTIP = (0.19, 1.44), (0.228, 1.15), (0.245, 0.895), (0.25, 0.72)
HIP_X, HIP_Y, KNEE_Y, ANKLE_Y = 0.095, 0.92, 0.50, 0.085
THIGH, SHIN = HIP_Y - KNEE_Y, KNEE_Y - ANKLE_Y  # bone lengths
HIPS_Y = 0.98


def _joint_table() -> list[tuple[str, str | None, tuple[float, float, float]]]:
    """(name, parent, rest position in model space), parents first."""
    joints: list[tuple[str, str | None, tuple[float, float, float]]] = [
        ("hips", None, (0.0, HIPS_Y, 0.0)),
        ("spine", "hips", (0.0, 1.10, 0.0)),
        ("chest", "spine", (0.0, 1.26, 0.0)),
        ("neck", "chest", (0.0, 1.49, 0.0)),
        ("head", "neck", (0.0, 1.57, 0.0)),
    ]
    for side, x in (("L", 1.0), ("R", -1.0)):
        joints += [
            (f"upper_arm.{side}", "chest", (x * SHOULDER[0], SHOULDER[1], 0.0)),
            (f"forearm.{side}", f"upper_arm.{side}", (x * ELBOW[0], ELBOW[1], 0.0)),
            (f"hand.{side}", f"forearm.{side}", (x * WRIST[0], WRIST[1], 0.0)),
        ]
    for side, x in (("L", 1.0), ("R", -1.0)):
        joints += [
            (f"thigh.{side}", "hips", (x * HIP_X, HIP_Y, 0.0)),
            (f"shin.{side}", f"thigh.{side}", (x * HIP_X, KNEE_Y, 0.0)),
            (f"foot.{side}", f"shin.{side}", (x * HIP_X, ANKLE_Y, 0.0)),
        ]
    return joints


_JOINTS = _joint_table()
JOINT_NAMES = tuple(name for name, _, _ in _JOINTS)
JOINT_INDEX = {name: i for i, name in enumerate(JOINT_NAMES)}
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
        chain = [(x * a, b, 0.0) for a, b in (SHOULDER, ELBOW, WRIST, FINGERTIP)]
        segments[f"upper_arm.{side}"] = (chain[0], chain[1])
        segments[f"forearm.{side}"] = (chain[1], chain[2])
        segments[f"hand.{side}"] = (chain[2], chain[3])
        segments[f"thigh.{side}"] = ((x * HIP_X, HIP_Y, 0.0), (x * HIP_X, KNEE_Y, 0.0))
        segments[f"shin.{side}"] = ((x * HIP_X, KNEE_Y, 0.0), (x * HIP_X, ANKLE_Y, 0.0))
        segments[f"foot.{side}"] = ((x * HIP_X, 0.05, -0.06), (x * HIP_X, 0.03, 0.16))
    return segments


BONE_SEGMENTS = _segments()


def build_skeleton() -> SkeletonData:
    parents = [-1 if p is None else JOINT_INDEX[p] for _, p, _ in _JOINTS]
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
