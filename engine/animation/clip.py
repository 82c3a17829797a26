"""Animation clips: channels that move skeleton nodes, grouped for batched sampling.

A clip is a list of channels, each one node's translation, rotation or scale over key times.
Channels sharing key times, interpolation and path (the usual case: a glTF exporter writes one
input accessor per clip) are stacked once, at load, so sampling a clip for N characters is one
``searchsorted`` and a few gathers per group, however many joints it moves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from engine.animation.quaternions import quat_normalize
from engine.animation.sampling import Track, _sample

PATHS = {"translation": 3, "rotation": 4, "scale": 3}


@dataclass(eq=False, slots=True)
class Channel:
    """One node's translation, rotation or scale over time. Rotation keys are normalised
    (files hold slightly non-unit quaternions; they mean the unit one)."""

    node: int
    path: str
    track: Track

    def __post_init__(self) -> None:
        if self.path not in PATHS:
            raise ValueError(f"channel path {self.path!r} is not one of {sorted(PATHS)}")
        if self.track.values.shape[-1] != PATHS[self.path]:
            raise ValueError(
                f"a {self.path} channel needs {PATHS[self.path]} numbers a key, "
                f"got {self.track.values.shape[-1]}"
            )
        if self.path == "rotation":
            self.track.rotation = True
            self.track.values = quat_normalize(self.track.values)


@dataclass(eq=False, slots=True)
class _Group:
    path: str
    nodes: np.ndarray  # (G,)
    times: np.ndarray  # (K,)
    values: np.ndarray  # (G, K, C) or (G, K, 3, C)
    interpolation: str


@dataclass(eq=False, slots=True)
class AnimationClip:
    """A named clip. ``duration`` is its last key time (clips start at 0, as glTF's do)."""

    name: str
    channels: list[Channel]
    duration: float = field(init=False)
    groups: list[_Group] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.duration = max((float(c.track.times[-1]) for c in self.channels), default=0.0)
        seen: set[tuple[int, str]] = set()
        for channel in self.channels:
            key = (channel.node, channel.path)
            if key in seen:
                raise ValueError(f"clip {self.name!r} animates node {key[0]}'s {key[1]} twice")
            seen.add(key)
        self.groups = _group(self.channels)

    @property
    def nodes(self) -> set[int]:
        """The nodes this clip moves."""
        return {c.node for c in self.channels}

    def sample_into(
        self,
        t: np.ndarray,
        translations: np.ndarray,
        rotations: np.ndarray,
        scales: np.ndarray,
    ) -> None:
        """Overwrite the animated nodes of poses (N, J, C) with the clip at times ``t`` (N,);
        nodes the clip does not move keep what the arrays hold."""
        targets = {"translation": translations, "rotation": rotations, "scale": scales}
        t = np.asarray(t, dtype=np.float64)
        for group in self.groups:
            rotation = group.path == "rotation"
            sampled = _sample(group.times, group.values, t, group.interpolation, rotation)
            targets[group.path][:, group.nodes] = sampled


def _group(channels: list[Channel]) -> list[_Group]:
    buckets: dict[tuple, list[Channel]] = {}
    for channel in channels:
        track = channel.track
        key = (channel.path, track.interpolation, track.times.tobytes())
        buckets.setdefault(key, []).append(channel)
    return [
        _Group(
            path,
            np.array([c.node for c in members], dtype=np.int64),
            members[0].track.times,
            np.stack([c.track.values for c in members]),
            interpolation,
        )
        for (path, interpolation, _), members in buckets.items()
    ]


def find_clip(clips: Sequence[AnimationClip], key: str | int) -> int:
    """The index of clip ``key`` (a name, or an index, negative from the end); KeyError
    names the clips there are."""
    names = [c.name for c in clips]
    if isinstance(key, bool) or not isinstance(key, (str, int)):
        raise TypeError(f"a clip is named by a string or an index, not {key!r}")
    if isinstance(key, int):
        if -len(clips) <= key < len(clips):
            return key % len(clips)
        raise KeyError(f"no clip {key}: there are {len(clips)} ({names})")
    if key in names:
        return names.index(key)
    if key.strip().lstrip("-").isdigit():
        return find_clip(clips, int(key))
    raise KeyError(f"no clip {key!r}; the clips are {names}")
