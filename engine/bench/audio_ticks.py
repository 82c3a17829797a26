"""The ``audio`` row of ``ticks``: the AudioSystem's step (times, distance gains, pans, the
voice cap of 32, the silent backend's sync) over N looping positional sounds while the
listener moves, against the same done the obvious way: a dict per sound and the gain, pan and
cap worked out in Python, one sound at a time.

Both hear the same seeded sounds from the same listener path and agree on every gain
(tests/test_audio.py checks that). The issue's budget is 0.5 ms a frame with 32 voices.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from engine.audio.source import SoundSource
from engine.bench.core import SEED
from engine.bench.ticks import median_tick_ms, naive_repeats, register_tick_benchmark
from engine.components.audio import Sound
from engine.components.camera import Camera
from engine.components.transform import Transform
from engine.resources import ActiveCamera
from engine.systems.audio import DEFAULT_VOICES, AudioSystem
from engine.systems.transform import TransformSystem
from engine.testing import make_world
from engine.world import World

SPREAD = 40.0
STEP = 1 / 60


def sound_field(count: int, seed: int = SEED) -> tuple[np.ndarray, np.ndarray]:
    """Seeded positions (N, 3) and volumes (N,) of ``count`` sounds around the origin."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-SPREAD, SPREAD, (count, 3)), rng.uniform(0.2, 1.0, count)


def listener_at(tick: int) -> tuple[np.ndarray, float]:
    """Where the listener is and its yaw (radians) at ``tick``: a slow walk in a circle."""
    angle = tick * 0.01
    return np.array([10 * math.cos(angle), 1.7, 10 * math.sin(angle)]), angle


class EngineAudio:
    """A fake world of ``count`` looping Sounds and a camera, and the AudioSystem's step."""

    def __init__(self, count: int) -> None:
        positions, volumes = sound_field(count)
        self.world: World = make_world()
        source = SoundSource(np.zeros(4410, np.float32), 44100, "bench")
        self.sounds = [
            Sound(source, volume=float(v), loop=True, max_distance=2 * SPREAD) for v in volumes
        ]
        for p, sound in zip(positions, self.sounds, strict=True):
            self.world.create_entity(Transform(position=p), sound)
        self.camera = self.world.create_entity(Transform(), Camera())
        self.world.resource(ActiveCamera).entity = self.camera
        self.transforms, self.audio = TransformSystem(), AudioSystem(max_voices=DEFAULT_VOICES)
        self.ticks = 0

    def move_listener(self) -> None:
        position, yaw = listener_at(self.ticks)
        camera = self.world.component(self.camera, Transform)
        camera.position = position
        camera.rotation = (0.0, math.sin(yaw / 2), 0.0, math.cos(yaw / 2))
        self.transforms.update(self.world, STEP)
        self.ticks += 1

    def tick(self) -> None:
        self.move_listener()
        self.audio.update(self.world, STEP)


class NaiveAudio:
    """The same sounds as dicts, heard one at a time in Python."""

    def __init__(self, count: int) -> None:
        positions, volumes = sound_field(count)
        self.sounds = [
            {"position": tuple(map(float, p)), "volume": float(v), "time": 0.0, "gain": 0.0}
            for p, v in zip(positions, volumes, strict=True)
        ]
        self.ticks = 0

    def tick(self) -> None:
        position, yaw = listener_at(self.ticks)
        self.ticks += 1
        right = (math.cos(yaw), 0.0, -math.sin(yaw))
        heard = []
        for sound in self.sounds:
            sound["time"] = (sound["time"] + STEP) % 0.1
            offset = [a - b for a, b in zip(sound["position"], position, strict=True)]
            d = math.sqrt(sum(c * c for c in offset))
            clamped = min(max(d, 1.0), 2 * SPREAD)
            gain = 0.0 if d > 2 * SPREAD else 1.0 / (1.0 + (clamped - 1.0))
            sound["gain"] = gain * sound["volume"]
            sound["pan"] = sum(a * b for a, b in zip(offset, right, strict=True)) / max(d, 1e-6)
            heard.append((-sound["gain"], d, sound))
        heard.sort(key=lambda h: (h[0], h[1]))
        for rank, (_, _, sound) in enumerate(heard):
            if rank >= DEFAULT_VOICES:
                sound["gain"] = 0.0


@register_tick_benchmark("audio", counts=(32, 256))
def bench_audio(count: int, repeats: int) -> tuple[float, float]:
    """The AudioSystem's step alone (the listener's move and transforms outside the timing)."""
    engine = EngineAudio(count)
    try:
        ms = _engine_ms(engine, repeats)
    finally:
        engine.world.close()
    naive = NaiveAudio(count)
    naive_ms = median_tick_ms(naive.tick, naive_repeats(count, repeats))
    return ms, naive_ms


def _engine_ms(engine: EngineAudio, repeats: int) -> float:
    """Median ms of the audio step alone, the listener moved before each one untimed."""
    engine.tick()
    times = []
    for _ in range(repeats):
        engine.move_listener()
        start = time.perf_counter()
        engine.audio.update(engine.world, STEP)
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times)
