"""AnimationSystem: every Skeleton posed each fixed step, a group per shared skeleton.

Characters of one model share their SkeletonData, so the system gathers them and poses the
group in numpy (``engine.animation.posing``): each clip is sampled once for all who play it,
cross-fades blend two samples, and the local, global and palette matrices are batched
products. A Skeleton without an Animator is posed from the local arrays a script wrote. A
paused Animator whose clip and time have not changed since it last posed its Skeleton is
skipped: the pose (and its version, so nothing is uploaded again) stays as it was. The
markers a playing clip passes (its ``events``) go into the AnimationEvents resource, this
step's only (engine.animation.events).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from engine.animation.events import AnimationEvent, AnimationEvents, passed
from engine.animation.posing import GroupPose, blend, pose_matrices, sample_clips
from engine.animation.skeleton import SkeletonData
from engine.components.animation import Animator, Skeleton
from engine.systems.base import System
from engine.world import World

log = logging.getLogger("engine")


@dataclass(slots=True)
class _Group:
    skeleton: SkeletonData
    members: list[Skeleton] = field(default_factory=list)
    animators: list[Animator | None] = field(default_factory=list)


class AnimationSystem(System):
    """Poses every Skeleton each fixed step from its Animator (clips sampled, cross-fades
    blended), one numpy batch per shared skeleton; see the module's docstring. An Animator
    on an entity with no Skeleton has nothing to pose: the first time each such entity is
    seen, one warning names it and the fix, rather than the character silently standing
    still."""

    stage = "animation"

    def __init__(self) -> None:
        self._warned: set[int] = set()

    def update(self, world: World, dt: float) -> None:
        events = world.try_resource(AnimationEvents)
        if events is None:
            events = AnimationEvents()
            world.set_resource(events)
        events.fired = []
        groups: dict[int, _Group] = {}
        marked: list[tuple[int, Animator, int, float]] = []  # clips with events, before
        animators = dict(world.get_component(Animator))
        skeletons = world.get_component(Skeleton)
        if animators or self._warned:
            self._warn_orphans(animators.keys() - {entity for entity, _ in skeletons})
        for entity, skeleton in skeletons:
            animator = animators.get(entity)
            if animator is not None and not animator.playing and skeleton.posed == animator.state:
                continue  # paused where it was posed: nothing to do, nothing to upload
            group = groups.get(id(skeleton.data))
            if group is None:
                group = groups[id(skeleton.data)] = _Group(skeleton.data)
            group.members.append(skeleton)
            group.animators.append(animator)
            if animator is not None and animator.playing and animator.current.events:
                marked.append((entity, animator, animator.index, animator.time))
        for group in groups.values():
            pose_group(group.skeleton, group.members, group.animators, dt)
        for entity, animator, index, before in marked:
            clip = animator.clips[index]
            for time, name in passed(
                clip.events, before, animator.time, clip.duration, animator.loop
            ):
                events.fired.append(AnimationEvent(entity, clip.name, name, time))

    def _warn_orphans(self, orphans: set[int]) -> None:
        """Warn once for the Animators newly seen without a Skeleton; forget the ones that
        have one now (or are gone), so a later loss warns again."""
        fresh = sorted(orphans - self._warned)
        self._warned &= orphans
        if not fresh:
            return
        self._warned.update(fresh)
        shown = ", ".join(map(str, fresh[:5])) + (", ..." if len(fresh) > 5 else "")
        log.warning(
            "%d entit%s (%s) ha%s an Animator but no Skeleton, so nothing is animated: add "
            "Skeleton(model.skeleton) beside Animator(model.animations, ...), from the same "
            "model as its MeshRenderer",
            len(fresh),
            "y" if len(fresh) == 1 else "ies",
            shown,
            "s" if len(fresh) == 1 else "ve",
        )


def pose_group(
    skeleton: SkeletonData,
    members: list[Skeleton],
    animators: list[Animator | None],
    dt: float,
) -> None:
    """Advance the animators by ``dt`` and pose every member of one skeleton's group."""
    pose = GroupPose.rest(skeleton, len(members))
    for i, animator in enumerate(animators):
        if animator is None:  # posed by a script: its own local arrays
            member = members[i]
            pose.translations[i] = member.translations
            pose.rotations[i] = member.rotations
            pose.scales[i] = member.scales
    animated = [i for i, a in enumerate(animators) if a is not None]
    if animated:
        _animate(skeleton, pose, np.array(animated), [animators[i] for i in animated], dt)
    world, palette = pose_matrices(skeleton, pose)
    for i, member in enumerate(members):
        member.translations = pose.translations[i]
        member.rotations = pose.rotations[i]
        member.scales = pose.scales[i]
        member.world = world[i]
        member.palette = palette[i]
        member.version += 1
        member.posed = None if animators[i] is None else animators[i].state


def _animate(
    skeleton: SkeletonData,
    pose: GroupPose,
    rows: np.ndarray,
    animators: list[Animator],
    dt: float,
) -> None:
    """Write the animated members' poses (``rows`` of ``pose``): each from the rest pose,
    the playing clip sampled, and blended from the fading clip where a fade is on."""
    for animator in animators:
        animator.advance(dt)
    clips = animators[0].clips
    if any(a.clips != clips for a in animators):  # members with clip lists of their own
        for row, animator in zip(rows.tolist(), animators, strict=True):
            _animate(skeleton, pose, np.array([row]), [animator], 0.0)
        return
    clip_of = np.array([a.index for a in animators])
    times = np.array([a.local_time(a.index, a.time) for a in animators])
    current = sample_clips(skeleton, clips, clip_of, times)
    fading = [i for i, a in enumerate(animators) if a.fade_from is not None]
    if fading:
        index = np.array(fading)
        old = sample_clips(
            skeleton,
            clips,
            np.array([animators[i].fade_from for i in fading]),
            np.array(
                [
                    animators[i].local_time(animators[i].fade_from, animators[i].fade_time)
                    for i in fading
                ]
            ),
        )
        weights = np.array([animators[i].weight for i in fading])
        current.put(index, blend(old, current.rows(index), weights))
    pose.put(rows, current)
