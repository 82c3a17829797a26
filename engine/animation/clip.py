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

from engine.animation.quaternions import NLERP_DOT, quat_normalize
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
    slerp: _SlerpTable | None = None  # LINEAR rotations: the key pairs' angles, once

    def __post_init__(self) -> None:
        if self.path == "rotation" and self.interpolation == "LINEAR" and len(self.times) > 1:
            self.slerp = _SlerpTable.of(self.values)

    def sample(self, t: np.ndarray) -> np.ndarray:
        """Values (N, G, C) at times ``t`` (N,)."""
        if self.slerp is not None:
            return self.slerp.sample(self.times, t)
        return _sample(self.times, self.values, t, self.interpolation, self.path == "rotation")


@dataclass(eq=False, slots=True)
class _SlerpTable:
    """LINEAR rotation keys made ready for slerp: each key flipped into the hemisphere of the
    key before (q and -q are one rotation; then every pair turns the short way), and each
    pair's angle and 1/sin(angle) worked out once, so a sample is two gathers and two sines
    rather than a dot product, an arccos and a division per joint per character."""

    keys: np.ndarray  # (K, G, 4)
    theta: np.ndarray  # (K - 1, G)
    inv_sin: np.ndarray  # (K - 1, G); 0 where the pair is so close that nlerp is used
    near: np.ndarray  # (K - 1, G) bool

    @classmethod
    def of(cls, values: np.ndarray) -> _SlerpTable:
        keys = np.moveaxis(values, 1, 0).copy()
        for k in range(1, len(keys)):
            flip = np.sum(keys[k - 1] * keys[k], axis=-1) < 0.0
            keys[k][flip] *= -1.0
        dot = np.minimum(np.sum(keys[:-1] * keys[1:], axis=-1), 1.0)
        near = dot > NLERP_DOT
        theta = np.arccos(dot)
        inv_sin = np.where(near, 0.0, 1.0 / np.where(near, 1.0, np.sin(theta)))
        return cls(keys, theta, inv_sin, near)

    def sample(self, times: np.ndarray, t: np.ndarray) -> np.ndarray:
        t = np.clip(t, times[0], times[-1])
        k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
        u = ((t - times[k]) / (times[k + 1] - times[k]))[:, None]  # (N, 1)
        theta, inv_sin = self.theta[k], self.inv_sin[k]  # (N, G)
        near = self.near[k]
        w0 = np.where(near, 1.0 - u, np.sin((1.0 - u) * theta) * inv_sin)
        w1 = np.where(near, u, np.sin(u * theta) * inv_sin)
        q = w0[..., None] * self.keys[k] + w1[..., None] * self.keys[k + 1]
        return q / np.sqrt(np.sum(q * q, axis=-1, keepdims=True))


@dataclass(eq=False, slots=True)
class AnimationClip:
    """A named clip. ``duration`` is its last key time (clips start at 0, as glTF's do).
    ``events`` are ``(time, name)`` markers the AnimationSystem fires as the clip plays past
    them (see engine.animation.events): a side table, set here or on the clip later."""

    name: str
    channels: list[Channel]
    events: list[tuple[float, str]] = field(default_factory=list)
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
        self.events = sorted((float(time), str(name)) for time, name in self.events)

    @property
    def nodes(self) -> set[int]:
        """The nodes this clip moves."""
        return {c.node for c in self.channels}

    def __repr__(self) -> str:
        """Name, length and channel count; the keys are arrays."""
        return f"AnimationClip({self.name!r}, {self.duration:.3f} s, {len(self.channels)} channels)"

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
            targets[group.path][:, group.nodes] = group.sample(t)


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
