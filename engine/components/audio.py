"""Sound: a source an entity plays, and how; the AudioSystem writes back how it sounds.

``world.create_entity(Transform(position=fire), Sound(crackle, loop=True))`` makes a
positional, looping sound at the fire. A Sound without a Transform, or with
``positional=False``, is heard at its volume wherever the listener is (music, wind).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from engine.audio.source import SoundSource

PLAYING, PAUSED, STOPPED = "playing", "paused", "stopped"


@dataclass(eq=False, slots=True)
class Sound:
    """One entity's sound.

    ``volume`` (0..1 and over) and ``pitch`` (a playback-rate factor) scale the source;
    ``loop`` repeats it, else it stops at its end (a ``one_shot`` then deletes its entity).
    ``state`` is "playing", "paused" or "stopped" (``play()``, ``pause()``, ``stop()``).
    Positional sounds fade with distance from the listener like OpenAL's clamped inverse
    model, ``min_distance / (min_distance + rolloff * (d - min_distance))`` with ``d`` held
    to [min_distance, max_distance], and are culled past ``max_distance``.

    Read back after each step: ``gain`` (what the voice is played at, 0 when culled or over
    the voice cap), ``pan`` (-1 left, 1 right) and ``time`` (seconds into the source).
    """

    source: SoundSource
    volume: float = 1.0
    pitch: float = 1.0
    loop: bool = False
    state: str = PLAYING
    positional: bool = True
    min_distance: float = 1.0
    max_distance: float = 60.0
    rolloff: float = 1.0
    one_shot: bool = False
    time: float = 0.0
    gain: float = 0.0
    pan: float = 0.0
    starts: int = 0  # bumped by each play() from the start: a new voice, not the old one

    def __post_init__(self) -> None:
        if self.state not in (PLAYING, PAUSED, STOPPED):
            raise ValueError(f"Sound state {self.state!r} is not playing, paused or stopped")
        for name, low, above in (
            ("volume", 0.0, False),
            ("pitch", 0.0, True),
            ("rolloff", 0.0, False),
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and (value > low if above else value >= low)):
                sign = ">" if above else ">="
                raise ValueError(f"Sound {name} must be a finite number {sign} 0, got {value}")
        if not 0.0 < self.min_distance <= self.max_distance:
            raise ValueError(
                f"Sound needs 0 < min_distance <= max_distance, got "
                f"{self.min_distance} and {self.max_distance}"
            )

    @property
    def playing(self) -> bool:
        return self.state == PLAYING

    def play(self, restart: bool = False) -> None:
        """Play on from where it is (paused) or from the start (stopped, or ``restart``)."""
        if self.state == STOPPED or restart:
            self.time = 0.0
            self.starts += 1
        self.state = PLAYING

    def pause(self) -> None:
        """Hold where it is; ``play()`` goes on from there."""
        if self.state == PLAYING:
            self.state = PAUSED

    def stop(self) -> None:
        """Silence it and go back to the start."""
        self.state = STOPPED
        self.time = 0.0
