"""Animation events: named markers at key times of a clip, fired as the clip plays past them.

A clip's ``events`` is a side table of ``(time, name)`` pairs (a footstep at 0.1 s and 0.6 s
of a walk; glTF files carry them as an animation's ``extras.events``, ``[[time, name],
...]``, which load_model reads and save_glb writes). Each fixed step the
AnimationSystem puts every marker a playing clip passed into the world's
:class:`AnimationEvents` resource, which holds that step's events only, so a game-stage
system reads each one once, the step after it fired.

A marker fires once each time the clip's own time passes it: once per loop, however fast or
slow (``speed``) or backwards it plays, and as many times as a long step covers. Only the
clip that plays fires: while it cross-fades in, the clip fading out is silent, so a walk
turning into a run is one set of footsteps, not both (the fade-out's steps would land off
the new rhythm and double it).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

ClipEvents = Sequence[tuple[float, str]]


@dataclass(frozen=True, slots=True)
class AnimationEvent:
    """One marker passed: which entity's Animator, which clip, which marker and its time."""

    entity: int
    clip: str
    name: str
    time: float


@dataclass(slots=True)
class AnimationEvents:
    """The markers passed in the last animation step (emptied at the start of each)."""

    fired: list[AnimationEvent] = field(default_factory=list)

    def named(self, name: str) -> list[AnimationEvent]:
        """This step's events called ``name``."""
        return [event for event in self.fired if event.name == name]

    def __iter__(self) -> Iterator[AnimationEvent]:
        return iter(self.fired)

    def __len__(self) -> int:
        return len(self.fired)


def passed(
    events: ClipEvents, start: float, end: float, duration: float, loop: bool
) -> list[tuple[float, str]]:
    """The markers a clip's time passes going from ``start`` to ``end`` (its raw time, not
    folded into its length), each as often as it is passed, in the order they are.

    A step covers ``[start, end)``: a marker at 0 fires on the very first step, and one at
    the step's end fires on the next, so each is counted once however the steps fall.
    Playing backwards covers ``(end, start]``. Without ``loop`` the time is held to the
    clip, so each marker is passed at most once each way.
    """
    if end == start or not events:
        return []
    backwards = end < start
    low, high = (end, start) if backwards else (start, end)
    hits: list[tuple[float, float, str]] = []  # (raw time, marker, name)
    for marker, name in events:
        if loop and duration > 0.0:
            for k in _laps(marker, low, high, duration, backwards):
                hits.append((marker + k * duration, marker, name))
        elif 0.0 <= marker <= duration and (
            low < marker <= high if backwards else low <= marker < high
        ):
            hits.append((marker, marker, name))
    hits.sort(reverse=backwards)
    return [(marker, name) for _, marker, name in hits]


def _laps(marker: float, low: float, high: float, duration: float, backwards: bool) -> range:
    """The ``k`` for which ``marker + k * duration`` lies in [low, high) ((low, high]
    backwards): the loops in which the marker is passed."""
    if backwards:
        return range(
            math.floor((low - marker) / duration) + 1, math.floor((high - marker) / duration) + 1
        )
    return range(math.ceil((low - marker) / duration), math.ceil((high - marker) / duration))
