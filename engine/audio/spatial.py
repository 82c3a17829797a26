"""Distance attenuation, stereo pan and the voice cap, in numpy over all sounds at once."""

from __future__ import annotations

import numpy as np


def attenuation(
    distance: np.ndarray, min_distance: np.ndarray, max_distance: np.ndarray, rolloff: np.ndarray
) -> np.ndarray:
    """OpenAL's clamped inverse-distance gain: 1 inside ``min_distance``, then
    ``min / (min + rolloff * (d - min))`` with ``d`` held at ``max_distance`` beyond it."""
    d = np.clip(distance, min_distance, max_distance)
    return min_distance / (min_distance + rolloff * (d - min_distance))


def stereo_pan(offsets: np.ndarray, right: np.ndarray) -> np.ndarray:
    """-1 (left) .. 1 (right): the cosine between each offset from the listener (N, 3) and
    the listener's ``right`` (3,) unit vector; 0 for a sound at the listener."""
    length = np.linalg.norm(offsets, axis=1)
    dots = offsets @ right
    return np.where(length > 1e-6, dots / np.maximum(length, 1e-6), 0.0).clip(-1.0, 1.0)


def voice_cap(gains: np.ndarray, distances: np.ndarray, voices: int) -> np.ndarray:
    """Which sounds get a voice (bool mask): those with any gain, loudest first and, among
    equally loud ones, nearest first, ``voices`` at most."""
    audible = gains > 0.0
    if int(audible.sum()) <= voices:
        return audible
    order = np.lexsort((distances, -gains))  # last key first: by gain, then distance
    keep = np.zeros(len(gains), bool)
    keep[order[:voices]] = True
    return keep & audible
