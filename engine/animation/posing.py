"""Posing a group of characters that share one skeleton, in numpy.

The group's local poses are (N, J, ...) arrays: each clip is sampled once for every character
playing it, a cross-fade blends two such samples, and the matrices (local, global, palette)
are batched products over the whole group. Python runs per character only to read its clip
and time and to hand its rows back, never per joint.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from engine.animation.clip import AnimationClip, find_clip
from engine.animation.quaternions import slerp
from engine.animation.skeleton import (
    SkeletonData,
    global_matrices,
    local_matrices,
    palette_matrices,
)


@dataclass(slots=True)
class GroupPose:
    """Local poses of N characters: translations (N, J, 3), rotations (N, J, 4), scales."""

    translations: np.ndarray
    rotations: np.ndarray
    scales: np.ndarray

    @classmethod
    def rest(cls, skeleton: SkeletonData, count: int) -> GroupPose:
        return cls(
            np.repeat(skeleton.translations[None], count, axis=0),
            np.repeat(skeleton.rotations[None], count, axis=0),
            np.repeat(skeleton.scales[None], count, axis=0),
        )

    def rows(self, index: np.ndarray) -> GroupPose:
        return GroupPose(self.translations[index], self.rotations[index], self.scales[index])

    def put(self, index: np.ndarray, other: GroupPose) -> None:
        self.translations[index] = other.translations
        self.rotations[index] = other.rotations
        self.scales[index] = other.scales


def sample_clips(
    skeleton: SkeletonData,
    clips: Sequence[AnimationClip],
    clip_of: np.ndarray,
    times: np.ndarray,
    pose: GroupPose | None = None,
) -> GroupPose:
    """Pose each character i by clip ``clip_of[i]`` at ``times[i]``: one sampling pass per
    distinct clip. Channels a clip does not animate keep ``pose``'s values (default: rest)."""
    clip_of = np.asarray(clip_of, dtype=np.int64)
    times = np.asarray(times, dtype=np.float64)
    pose = pose or GroupPose.rest(skeleton, len(clip_of))
    for clip in np.unique(clip_of).tolist():
        index = np.flatnonzero(clip_of == clip)
        if len(index) == len(clip_of):
            clips[clip].sample_into(times, pose.translations, pose.rotations, pose.scales)
            continue
        part = pose.rows(index)
        clips[clip].sample_into(times[index], part.translations, part.rotations, part.scales)
        pose.put(index, part)
    return pose


def blend(a: GroupPose, b: GroupPose, weight: np.ndarray) -> GroupPose:
    """``a`` towards ``b`` by ``weight`` (N,) per character: lerp for translation and scale,
    slerp (the short way round) for rotation."""
    w = np.asarray(weight, dtype=np.float64)[:, None, None]
    return GroupPose(
        a.translations + (b.translations - a.translations) * w,
        slerp(a.rotations, b.rotations, w[..., 0]),
        a.scales + (b.scales - a.scales) * w,
    )


def pose_matrices(skeleton: SkeletonData, pose: GroupPose) -> tuple[np.ndarray, np.ndarray]:
    """(model-space node matrices (N, J, 4, 4), skin palettes (N, P, 4, 4)) of a group."""
    local = local_matrices(pose.translations, pose.rotations, pose.scales)
    world = global_matrices(skeleton, local)
    return world, palette_matrices(skeleton, world)


def pose_at(
    skeleton: SkeletonData, clips: Sequence[AnimationClip], clip: str | int, time: float
) -> tuple[np.ndarray, np.ndarray]:
    """One character's (node matrices (J, 4, 4), palette (P, 4, 4)) at ``time`` seconds of
    ``clip`` (held at the ends): for tools, tests and the viewer."""
    index = find_clip(clips, clip)
    pose = sample_clips(skeleton, clips, np.array([index]), np.array([float(time)]))
    world, palette = pose_matrices(skeleton, pose)
    return world[0], palette[0]
