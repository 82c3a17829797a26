"""Walking and running, solved rather than keyed by hand: each foot follows a planted stance
(heel strike, flat, toe-off, the contact point moving back at exactly the gait's speed) and a
swing arc, and two-bone IK turns that into hip, knee and ankle rotations, so at WALK_SPEED and
RUN_SPEED the feet do not slide. The upper body (spine, head, arms) follows the hips. The
small quaternion helpers every pose is built from (the idle one too) are here with them.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from engine.math.quaternions import axis_angle_quat, quat_multiply
from game.character.skeleton import ANKLE_Y, HIP_X, HIP_Y, HIPS_Y, SHIN, THIGH

WALK_PERIOD = 1.05  # seconds per cycle: two steps
RUN_PERIOD = 0.7
WALK_SPEED = 1.25  # metres per second the planted foot moves back in the walk
RUN_SPEED = 3.0


def qx(angle: float) -> np.ndarray:
    return axis_angle_quat((1.0, 0.0, 0.0), angle)


def qy(angle: float) -> np.ndarray:
    return axis_angle_quat((0.0, 1.0, 0.0), angle)


def qz(angle: float) -> np.ndarray:
    return axis_angle_quat((0.0, 0.0, 1.0), angle)


def qmul(*qs: np.ndarray) -> np.ndarray:
    """Hamilton product q1 q2 ... (the rightmost turns first)."""
    return functools.reduce(quat_multiply, qs, np.array([0.0, 0.0, 0.0, 1.0]))


def _qinv(q: np.ndarray) -> np.ndarray:
    return q * [-1.0, -1.0, -1.0, 1.0]


def _qrot(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return qmul(q, np.append(v, 0.0), _qinv(q))[:3]


RAD = math.pi / 180.0  # one degree in radians
_SWING_TANGENT_START = np.array([0.6, 1.0, 1.0])  # (y, z, pitch)
_SWING_TANGENT_END = np.array([1.0, 1.0, 1.0])
# Sole points the foot rolls over, relative to the ankle (y up, z forward) in the rest pose.
_HEEL = (0.005 - ANKLE_Y, -0.075)
_TOE = (0.008 - ANKLE_Y, 0.165)


@dataclass(frozen=True, slots=True)
class Gait:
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


WALK_GAIT = Gait(
    period=WALK_PERIOD, speed=WALK_SPEED, stance=0.58, heel_roll=0.15, toe_roll=0.62,
    heel_pitch=14.0, toe_pitch=28.0, lift=0.0, lift_skew=0.7, toe_up=8.0,
    stance_shift=-0.04, hips_height=HIPS_Y - 0.033, bob=0.019, bob_peak=0.25, hip_yaw=6.0,
    hip_roll=3.0,
    hip_sway=0.015, hip_pitch=2.0, spine_lean=2.0, chest_lean=1.0, arm_swing=20.0,
    arm_offset=0.0, elbow=12.0, elbow_swing=10.0, arm_out=5.0, foot_x=HIP_X,
)  # fmt: skip
RUN_GAIT = Gait(
    period=RUN_PERIOD, speed=RUN_SPEED, stance=0.32, heel_roll=0.12, toe_roll=0.45,
    heel_pitch=6.0, toe_pitch=38.0, lift=0.26, lift_skew=0.55, toe_up=10.0,
    stance_shift=-0.06, hips_height=HIPS_Y - 0.07, bob=0.025, bob_peak=0.41, hip_yaw=9.0,
    hip_roll=2.0,
    hip_sway=0.006, hip_pitch=5.0, spine_lean=7.0, chest_lean=4.0, arm_swing=38.0,
    arm_offset=-8.0, elbow=88.0, elbow_swing=12.0, arm_out=7.0, foot_x=0.085,
)  # fmt: skip


def _stance_foot(g: Gait, s: float) -> np.ndarray:
    """(ankle y, ankle z, pitch radians, toes down > 0) at stance fraction ``s``: the foot is
    still on the ground, rolling about its heel, then flat, then about its toe."""
    flat_z = g.step / 2.0 + g.stance_shift - g.step * s
    if s < g.heel_roll:
        pitch, pivot = -g.heel_pitch * RAD * (1.0 - s / g.heel_roll) ** 2, _HEEL
    elif s > g.toe_roll:
        pitch, pivot = g.toe_pitch * RAD * ((s - g.toe_roll) / (1.0 - g.toe_roll)) ** 2, _TOE
    else:
        return np.array([ANKLE_Y, flat_z, 0.0])
    oy, oz = -pivot[0], -pivot[1]  # pivot -> ankle
    c, sn = math.cos(pitch), math.sin(pitch)
    return np.array(
        [ANKLE_Y + pivot[0] + oy * c - oz * sn, flat_z + pivot[1] + oy * sn + oz * c, pitch]
    )


def _foot(g: Gait, phase: float) -> np.ndarray:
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
    return out + np.array([g.lift * bump, 0.0, -g.toe_up * RAD * bump])


def leg_ik(
    hips_t: np.ndarray,
    hips_q: np.ndarray,
    side: float,
    ankle: np.ndarray,
    pitch: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local rotations (thigh, shin, foot) putting the ankle at ``ankle`` (model space) with
    the foot pitched ``pitch`` (world, toes down > 0): a roll about Z aims the leg's plane,
    then the knee bends forward in it."""
    hip = hips_t + _qrot(hips_q, np.array([side * HIP_X, HIP_Y - HIPS_Y, 0.0]))
    d = ankle - hip
    roll = math.atan2(d[0], -d[1])
    down = math.hypot(d[0], d[1])
    reach = min(max(math.hypot(down, d[2]), abs(THIGH - SHIN) + 1e-6), (THIGH + SHIN) - 1e-6)
    aim = math.atan2(d[2], down)  # forward from straight down
    cos_hip = (THIGH**2 + reach**2 - SHIN**2) / (2.0 * THIGH * reach)
    cos_knee = (THIGH**2 + SHIN**2 - reach**2) / (2.0 * THIGH * SHIN)
    swing = aim + math.acos(max(-1.0, min(1.0, cos_hip)))
    knee = math.pi - math.acos(max(-1.0, min(1.0, cos_knee)))
    thigh_world = qmul(qz(roll), qx(-swing))
    shin = qx(knee)
    foot = qmul(_qinv(qmul(thigh_world, shin)), qx(pitch))
    return qmul(_qinv(hips_q), thigh_world), shin, foot


def pose_upper_body(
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
    pose["spine"] = qmul(qy(-0.7 * yaw), qz(-0.6 * roll), qx(spine))
    pose["chest"] = qmul(qy(-0.7 * yaw), qx(chest))
    pose["neck"] = qmul(qy(0.2 * yaw), qx(-0.5 * level))
    pose["head"] = qmul(qy(0.2 * yaw), qz(0.6 * roll), qx(-0.5 * level))


def pose_arms(pose: dict[str, np.ndarray], swing_l: float, swing_r: float, g: Gait) -> None:
    """Swings forward (+) in degrees about the shoulder, elbows bending more going forward."""
    for side, sign, swing in (("L", 1.0, swing_l), ("R", -1.0, swing_r)):
        forward = (swing - g.arm_offset) / max(g.arm_swing, 1e-9)
        pose[f"upper_arm.{side}"] = qmul(qz(sign * g.arm_out * RAD), qx(-swing * RAD))
        pose[f"forearm.{side}"] = qx(-(g.elbow + g.elbow_swing * forward) * RAD)
        pose[f"hand.{side}"] = qmul(qz(-sign * 4.0 * RAD), qx(-6.0 * RAD))


def gait_pose(g: Gait, t: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(hips translation, local rotation per joint) at time ``t`` of the cycle."""
    c = t / g.period
    mid = 2.0 * math.pi * (c - g.stance / 2.0)  # 0 over the left foot's mid-stance
    yaw = -g.hip_yaw * RAD * math.cos(2.0 * math.pi * c)  # left hip forward at its strike
    roll = g.hip_roll * RAD * math.cos(mid)  # the swinging side drops
    hips_t = np.array(
        [
            g.hip_sway * math.cos(mid),
            g.hips_height + g.bob * math.cos(4.0 * math.pi * (c - g.bob_peak)),
            0.0,
        ]
    )
    hips_q = qmul(qy(yaw), qz(roll), qx(g.hip_pitch * RAD))
    pose = {"hips": hips_q}
    for side, sign, phase in (("L", 1.0, c), ("R", -1.0, c + 0.5)):
        y, z, pitch = _foot(g, phase)
        thigh, shin, foot = leg_ik(hips_t, hips_q, sign, np.array([sign * g.foot_x, y, z]), pitch)
        pose[f"thigh.{side}"], pose[f"shin.{side}"], pose[f"foot.{side}"] = thigh, shin, foot
    lean = g.hip_pitch + g.spine_lean + g.chest_lean
    pose_upper_body(pose, yaw, roll, g.spine_lean * RAD, g.chest_lean * RAD, lean * RAD)
    swing = g.arm_swing * math.cos(2.0 * math.pi * (c - 0.04))  # the arms lag the legs a little
    pose_arms(pose, g.arm_offset - swing, g.arm_offset + swing, g)
    return hips_t, pose
