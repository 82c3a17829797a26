"""The ``animation`` row of ``ticks``: the AnimationSystem posing N characters of 20 joints,
against the same posing written the obvious way, a Python loop per character and joint.

Both pose the same seeded crowd (half walking, half running, one in ten mid cross-fade) from
the same clips, and produce the same skin palettes (tests/test_bench.py checks that).
"""

from __future__ import annotations

import math

import numpy as np

from engine.animation.clip import AnimationClip, Channel
from engine.animation.sampling import Track
from engine.animation.skeleton import SkeletonData
from engine.bench.core import SEED
from engine.bench.ticks import median_tick_ms, naive_repeats, register_tick_benchmark, step_ms
from engine.components.animation import Animator, Skeleton
from engine.simulation import DEFAULT_STEP, SimulationSchedule
from engine.systems.animation import AnimationSystem
from engine.testing import make_world
from engine.world import World

# A humanoid's tree: hips, a spine of five to the head, two arms of four from the chest, two
# legs of three from the hips: 20 joints, six levels deep.
_PARENTS = (-1, 0, 1, 2, 3, 4, 3, 6, 7, 8, 3, 10, 11, 12, 0, 14, 15, 0, 17, 18)
JOINTS = len(_PARENTS)
KEYS = 17  # a cycle's keys, the last equal to the first
FADING_EVERY = 10


def bench_skeleton() -> SkeletonData:
    rng = np.random.default_rng(SEED)
    offsets = rng.uniform(-0.3, 0.3, (JOINTS, 3))
    offsets[:, 1] = np.abs(offsets[:, 1]) + 0.1
    offsets[0] = (0.0, 1.0, 0.0)
    world = np.zeros((JOINTS, 3))
    for j, parent in enumerate(_PARENTS):
        world[j] = offsets[j] + (world[parent] if parent >= 0 else 0.0)
    binds = np.tile(np.eye(4), (JOINTS, 1, 1))
    binds[:, :3, 3] = -world
    return SkeletonData(
        tuple(f"joint{j}" for j in range(JOINTS)),
        _PARENTS,
        offsets,
        np.tile([0.0, 0.0, 0.0, 1.0], (JOINTS, 1)),
        np.ones((JOINTS, 3)),
        np.arange(JOINTS),
        binds,
    )


def bench_clip(name: str, period: float, swing: float) -> AnimationClip:
    """Every joint swinging about its own axis, and the hips bobbing: a gait's shape."""
    times = np.linspace(0.0, period, KEYS)
    phase = np.linspace(0.0, 2 * math.pi, KEYS)
    channels = []
    for j in range(JOINTS):
        axis = np.array([math.cos(j), 0.3, math.sin(j)])
        axis /= np.linalg.norm(axis)
        half = swing * np.sin(phase + j) / 2
        quats = np.column_stack([np.outer(np.sin(half), axis), np.cos(half)])
        channels.append(Channel(j, "rotation", Track(times, quats)))
    bob = np.column_stack([np.zeros(KEYS), 1.0 + 0.05 * np.cos(2 * phase), np.zeros(KEYS)])
    channels.append(Channel(0, "translation", Track(times, bob)))
    return AnimationClip(name, channels)


def bench_clips() -> list[AnimationClip]:
    return [bench_clip("walk", 1.0, 0.6), bench_clip("run", 0.7, 1.0)]


def crowd_animators(count: int, clips: list[AnimationClip]) -> list[Animator]:
    rng = np.random.default_rng(SEED)
    animators = []
    for i in range(count):
        animator = Animator(clips, clip=i % 2, time=float(rng.uniform(0.0, 1.0)))
        if i % FADING_EVERY == 0:
            animator.play(1 - i % 2, fade=1e6)  # a fade that lasts the whole benchmark
        animators.append(animator)
    return animators


def engine_crowd(count: int) -> tuple[World, SimulationSchedule, list[Skeleton]]:
    skeleton, clips = bench_skeleton(), bench_clips()
    world = make_world()
    members = [Skeleton(skeleton) for _ in range(count)]
    for member, animator in zip(members, crowd_animators(count, clips), strict=True):
        world.create_entity(member, animator)
    scheduler = SimulationSchedule()
    scheduler.add(AnimationSystem())
    return world, scheduler, members


class NaiveCrowd:
    """The same posing one character and one joint at a time, as per-entity code does it."""

    def __init__(self, count: int) -> None:
        self.skeleton = bench_skeleton()
        self.clips = bench_clips()
        self.animators = crowd_animators(count, self.clips)
        self.palettes: list[list[np.ndarray]] = []

    def tick(self, dt: float = DEFAULT_STEP) -> None:
        self.palettes = []
        for animator in self.animators:
            animator.advance(dt)
            pose = self._pose(animator.index, animator.local_time(animator.index, animator.time))
            if animator.fade_from is not None:
                old_time = animator.local_time(animator.fade_from, animator.fade_time)
                old = self._pose(animator.fade_from, old_time)
                pose = [_blend_joint(a, b, animator.weight) for a, b in zip(old, pose, strict=True)]
            self.palettes.append(self._palette(pose))

    def _pose(self, clip: int, t: float) -> list[list]:
        s = self.skeleton
        pose = [[s.translations[j], s.rotations[j], s.scales[j]] for j in range(JOINTS)]
        slot = {"translation": 0, "rotation": 1, "scale": 2}
        for channel in self.clips[clip].channels:
            pose[channel.node][slot[channel.path]] = _sample_track(channel.track, t)
        return pose

    def _palette(self, pose: list[list]) -> list[np.ndarray]:
        globals_: list[np.ndarray] = []
        for j, (translation, rotation, scale) in enumerate(pose):
            local = _trs_matrix(translation, rotation, scale)
            parent = _PARENTS[j]
            globals_.append(local if parent < 0 else globals_[parent] @ local)
        return [g @ b for g, b in zip(globals_, self.skeleton.inverse_binds, strict=True)]


def _sample_track(track: Track, t: float) -> np.ndarray:
    times, values = track.times, track.values
    t = min(max(t, times[0]), times[-1])
    k = 0
    while k < len(times) - 2 and times[k + 1] <= t:
        k += 1
    u = (t - times[k]) / (times[k + 1] - times[k])
    if track.rotation:
        return _slerp(values[k], values[k + 1], u)
    return values[k] + (values[k + 1] - values[k]) * u


def _slerp(a: np.ndarray, b: np.ndarray, u: float) -> np.ndarray:
    dot = float(np.dot(a, b))
    if dot < 0.0:
        b, dot = -b, -dot
    if dot > 0.9995:
        q = a + (b - a) * u
    else:
        theta = math.acos(min(dot, 1.0))
        q = (math.sin((1 - u) * theta) * a + math.sin(u * theta) * b) / math.sin(theta)
    return q / np.linalg.norm(q)


def _blend_joint(a: list, b: list, w: float) -> list:
    return [a[0] + (b[0] - a[0]) * w, _slerp(a[1], b[1], w), a[2] + (b[2] - a[2]) * w]


def _trs_matrix(t: np.ndarray, q: np.ndarray, s: np.ndarray) -> np.ndarray:
    x, y, z, w = q / np.linalg.norm(q)
    m = np.eye(4)
    m[:3, :3] = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    ) * np.asarray(s)
    m[:3, 3] = t
    return m


@register_tick_benchmark("animation", counts=(1, 100, 1000))
def bench_animation(count: int, repeats: int) -> tuple[float, float]:
    """Pose ``count`` characters of 20 joints for one step, engine vs naive."""
    world, scheduler, _ = engine_crowd(count)
    ms = step_ms(world, scheduler, repeats)
    naive = NaiveCrowd(count)
    naive_ms = median_tick_ms(naive.tick, naive_repeats(count * JOINTS, repeats))
    return ms, naive_ms
