"""Where the AudioSystem's voices go: an interface, and the silent backend.

Each frame the AudioSystem hands its backend the whole set of voices that should sound, each
with the gain, pan and pitch it is played at (:meth:`AudioBackend.sync`); the backend starts
the new ones, updates the rest and stops those that left. The :class:`SilentBackend` only
keeps that set, which is all the bookkeeping a device backend does without the device: it is
what runs headless, in CI and in tests, and what tests read.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from engine.audio.source import SoundSource

VoiceKey = tuple[int, int]  # (entity, how many times its Sound has been started)


@dataclass(slots=True)
class Voice:
    """One sounding voice: ``gain`` 0..1 after volume and distance, ``pan`` -1 (left) to 1
    (right), ``time`` seconds into the source where it is now."""

    source: SoundSource
    gain: float
    pan: float
    pitch: float
    loop: bool
    time: float
    positional: bool


class AudioBackend(Protocol):
    """What plays the voices. ``sync`` may raise: the AudioSystem then falls back to silence."""

    name: str

    def sync(self, voices: dict[VoiceKey, Voice]) -> None:
        """Make exactly ``voices`` sound, as they say, from now on."""

    def close(self) -> None:
        """Stop everything and let go of the device."""


class SilentBackend:
    """Plays nothing and remembers everything: ``voices`` is what the last sync asked for,
    ``started`` counts voices begun, so tests see which voices play with what gain and pan."""

    name = "silent"

    def __init__(self) -> None:
        self.voices: dict[VoiceKey, Voice] = {}
        self.started = 0

    def sync(self, voices: dict[VoiceKey, Voice]) -> None:
        self.started += len(voices.keys() - self.voices.keys())
        self.voices = dict(voices)

    def close(self) -> None:
        self.voices = {}
