"""SoundSource: decoded sample data, shared by every Sound that plays it.

A source is plain numpy (float32 samples in [-1, 1], one column per channel) so that the
AudioSystem, the silent backend and tests never need an audio library; a device backend turns
it into its own buffer once, when it is first played.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(eq=False, slots=True)
class SoundSource:
    """``samples`` (frames, channels) float32 in [-1, 1] at ``rate`` frames a second;
    ``name`` says where it came from (a path, or what made it) for logs and errors;
    ``duration`` its length in seconds. Treat it as read-only: Sounds share it."""

    samples: np.ndarray
    rate: int
    name: str = "<sound>"
    duration: float = field(init=False)  # seconds at pitch 1

    def __post_init__(self) -> None:
        samples = np.asarray(self.samples, dtype=np.float32)
        if samples.ndim == 1:
            samples = samples[:, None]
        if samples.ndim != 2 or samples.shape[1] < 1:
            shape = samples.shape
            raise ValueError(f"{self.name}: samples must be (frames, channels), got {shape}")
        if int(self.rate) <= 0:
            raise ValueError(f"{self.name}: sample rate must be positive, got {self.rate}")
        self.samples = np.clip(np.nan_to_num(samples), -1.0, 1.0)
        self.rate = int(self.rate)
        self.duration = len(self.samples) / self.rate

    @property
    def channels(self) -> int:
        return int(self.samples.shape[1])

    @property
    def frames(self) -> int:
        return int(self.samples.shape[0])

    @classmethod
    def silence(cls, name: str, rate: int = 22050) -> SoundSource:
        """An empty source: what a missing file plays as when loading is lenient."""
        return cls(np.zeros((0, 1), np.float32), rate, name)

    def __repr__(self) -> str:
        return (
            f"SoundSource({self.name!r}, {self.duration:.2f} s, {self.rate} Hz, "
            f"{self.channels} channel{'s' if self.channels != 1 else ''})"
        )
