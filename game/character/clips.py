"""The hiker's "idle", "walk" and "run" clips: the idle pose (breathing and a slow sway, feet
planted) and the sampling of each pose over one cycle into LINEAR key frames.

The clips loop (the last key repeats the first) and move no root: the game moves the entity.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from engine.animation.clip import AnimationClip, Channel
from engine.animation.sampling import Track
from game.character.gait import (
    RAD,
    RUN_GAIT,
    RUN_PERIOD,
    WALK_GAIT,
    WALK_PERIOD,
    gait_pose,
    leg_ik,
    pose_arms,
    pose_upper_body,
    qmul,
    qx,
    qy,
    qz,
)
from game.character.skeleton import ANKLE_Y, HIP_X, HIPS_Y, JOINT_INDEX, JOINT_NAMES

IDLE, WALK, RUN = "idle", "walk", "run"
CLIP_NAMES = (IDLE, WALK, RUN)
IDLE_PERIOD = 4.0  # one breath and one slow sway
KEYS_PER_CYCLE = 24

_IDLE_ARMS = replace(WALK_GAIT, elbow=10.0, elbow_swing=3.0, arm_swing=1.5)


def _idle_pose(t: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Breathing (chest and shoulders rise), a slow sway from foot to foot with the feet
    planted, arms hanging loose and the head looking about a little."""
    c = 2.0 * math.pi * t / IDLE_PERIOD
    breath = 0.5 - 0.5 * math.cos(c)
    sway = math.sin(c)
    hips_t = np.array([0.012 * sway, HIPS_Y - 0.006 - 0.002 * breath, 0.0])
    hips_q = qmul(qz(1.2 * RAD * sway), qx(1.0 * RAD))
    pose = {"hips": hips_q}
    for side, sign in (("L", 1.0), ("R", -1.0)):
        ankle = np.array([sign * HIP_X, ANKLE_Y, 0.0])
        thigh, shin, foot = leg_ik(hips_t, hips_q, sign, ankle, 0.0)
        pose[f"thigh.{side}"], pose[f"shin.{side}"], pose[f"foot.{side}"] = thigh, shin, foot
    pose_upper_body(pose, 0.0, 1.2 * RAD * sway, (0.5 - 1.0 * breath) * RAD,
                    -1.5 * breath * RAD, (1.0 - 2.5 * breath) * RAD)  # fmt: skip
    look = math.sin(c + 1.0)
    pose["head"] = qmul(qy(7.0 * RAD * look), pose["head"])
    g = _IDLE_ARMS
    dangle = g.arm_swing * math.sin(c + 0.6)
    pose_arms(pose, dangle, -dangle * 0.8, g)
    for side, sign in (("L", 1.0), ("R", -1.0)):  # shoulders lift on the in-breath
        pose[f"upper_arm.{side}"] = qmul(qz(sign * 1.5 * breath * RAD), pose[f"upper_arm.{side}"])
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
            rotations[k, JOINT_INDEX[joint]] = q / np.linalg.norm(q)
    translations[-1], rotations[-1] = translations[0], rotations[0]
    for k in range(1, len(times) - 1):  # keep each joint's keys on one hemisphere
        flip = (rotations[k] * rotations[k - 1]).sum(axis=1) < 0.0
        rotations[k, flip] *= -1.0
    channels = [Channel(JOINT_INDEX["hips"], "translation", Track(times, translations))]
    channels += [
        Channel(j, "rotation", Track(times, rotations[:, j])) for j in range(len(JOINT_NAMES))
    ]
    return AnimationClip(name, channels)


def build_clips() -> list[AnimationClip]:
    return [
        _clip(IDLE, IDLE_PERIOD, _idle_pose),
        _clip(WALK, WALK_PERIOD, lambda t: gait_pose(WALK_GAIT, t)),
        _clip(RUN, RUN_PERIOD, lambda t: gait_pose(RUN_GAIT, t)),
    ]
