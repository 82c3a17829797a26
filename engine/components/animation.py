"""Skeleton and Animator: a character's current pose, and which clips play it.

``world.create_entity(Transform(), MeshRenderer(model), Skeleton(model.skeleton),
Animator(model.animations, "walk"))`` makes a walking character; the AnimationSystem poses it
every step and the skinned extraction draws it. A Skeleton without an Animator keeps whatever
local pose a script writes into its arrays (procedural animation, ragdolls).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from engine.animation.clip import AnimationClip, find_clip
from engine.animation.posing import GroupPose, pose_matrices
from engine.animation.skeleton import SkeletonData


@dataclass(eq=False, slots=True)
class Skeleton:
    """One character's pose over a shared ``SkeletonData``.

    ``translations``/``rotations``/``scales`` (J, ...) are the local pose (the rest pose to
    begin with); the AnimationSystem writes them, then ``world`` (J, 4, 4: each node in model
    space) and ``palette`` (P, 4, 4: the skin matrices the GPU blends), and bumps
    ``version``.
    """

    data: SkeletonData
    translations: np.ndarray = field(init=False)
    rotations: np.ndarray = field(init=False)
    scales: np.ndarray = field(init=False)
    world: np.ndarray = field(init=False)
    palette: np.ndarray = field(init=False)
    version: int = 0
    posed: tuple | None = None  # the Animator state the pose was made from (None: a script's)

    def __post_init__(self) -> None:
        if not isinstance(self.data, SkeletonData):
            raise TypeError(
                f"Skeleton takes a model's SkeletonData (model.skeleton), not {self.data!r}"
            )
        self.translations, self.rotations, self.scales = self.data.rest_pose()
        rest = GroupPose(self.translations[None], self.rotations[None], self.scales[None])
        world, palette = pose_matrices(self.data, rest)
        self.world, self.palette = world[0], palette[0]

    def node_position(self, name: str) -> np.ndarray:
        """Where node ``name`` is in model space, as last posed."""
        return self.world[self.data.index(name), :3, 3].copy()

    def __repr__(self) -> str:
        """The skeleton it poses and its version, not the pose arrays."""
        return f"Skeleton({self.data!r}, version={self.version})"


@dataclass(eq=False, slots=True)
class Animator:
    """Which clip plays, where in it, how fast; and a cross-fade from the clip before.

    ``clip`` is a name or an index into ``clips``. ``time`` advances by ``speed`` seconds a
    second while ``playing``; past the clip's end it wraps when ``loop`` and holds the last
    frame when not. ``play(clip, fade=0.4)`` cross-fades: the old clip keeps running and its
    weight falls linearly to 0 over ``fade`` seconds.
    """

    clips: Sequence[AnimationClip]
    clip: str | int = 0
    time: float = 0.0
    speed: float = 1.0
    loop: bool = True
    playing: bool = True
    fade_from: int | None = None
    fade_time: float = 0.0
    fade_duration: float = 0.0
    fade_elapsed: float = 0.0
    _index: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.clips = tuple(self.clips)
        if not self.clips:
            raise ValueError("an Animator needs at least one clip (the model has no animations)")
        self._index = find_clip(self.clips, self.clip)

    @property
    def index(self) -> int:
        """The playing clip's index (``clip`` resolved; a script may assign ``clip``)."""
        if self.clip != self._index and self.clip != self.clips[self._index].name:
            self._index = find_clip(self.clips, self.clip)
        return self._index

    @property
    def current(self) -> AnimationClip:
        return self.clips[self.index]

    def __repr__(self) -> str:
        """What plays and where, naming the clips rather than printing their keys."""
        fading = (
            "" if self.fade_from is None else f", fading from {self.clips[self.fade_from].name!r}"
        )
        return (
            f"Animator({self.current.name!r} of {[clip.name for clip in self.clips]}, "
            f"time={self.time:.3f}, speed={self.speed}, loop={self.loop}, "
            f"playing={self.playing}{fading})"
        )

    @property
    def state(self) -> tuple:
        """Everything the pose depends on: equal states give equal poses."""
        return (
            id(self.clips),
            self.index,
            self.time,
            self.loop,
            self.fade_from,
            self.fade_time,
            self.fade_duration,
            self.fade_elapsed,
        )

    @property
    def weight(self) -> float:
        """The playing clip's share of the pose: 1 unless a cross-fade is under way."""
        if self.fade_from is None or self.fade_duration <= 0.0:
            return 1.0
        return min(self.fade_elapsed / self.fade_duration, 1.0)

    def play(self, clip: str | int, fade: float = 0.0, restart: bool = False) -> None:
        """Switch to ``clip``, cross-fading over ``fade`` seconds; playing the clip that
        already plays does nothing unless ``restart``."""
        index = find_clip(self.clips, clip)
        self.playing = True
        if index == self.index and not restart:
            return
        if fade > 0.0:
            self.fade_from, self.fade_time = self.index, self.time
            self.fade_duration, self.fade_elapsed = float(fade), 0.0
        else:
            self.fade_from = None
        self.clip, self._index, self.time = clip, index, 0.0

    def advance(self, dt: float) -> None:
        """Move both clips' times on by ``dt`` (scaled by ``speed``); end a finished fade."""
        if not self.playing:
            return
        step = dt * self.speed
        self.time += step
        if self.fade_from is not None:
            self.fade_time += step
            self.fade_elapsed += dt
            if self.fade_elapsed >= self.fade_duration:
                self.fade_from = None

    def local_time(self, clip: int, time: float) -> float:
        """``time`` folded into clip ``clip``'s length: wrapped when looping, else clamped."""
        duration = self.clips[clip].duration
        if duration <= 0.0:
            return 0.0
        if self.loop:
            return time % duration
        return min(max(time, 0.0), duration)
