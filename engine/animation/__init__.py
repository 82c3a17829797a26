"""Skeletal animation, pure numpy: key-frame sampling as glTF 2.0 samplers define it."""

from engine.animation.quaternions import quat_normalize, slerp
from engine.animation.sampling import INTERPOLATIONS, Track, sample, sample_batch

__all__ = [
    "INTERPOLATIONS",
    "Track",
    "quat_normalize",
    "sample",
    "sample_batch",
    "slerp",
]
