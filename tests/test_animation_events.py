"""Animation events: a clip's markers fire once per loop at their time, in the step that
passes them, under speed changes, backwards play, long steps and cross-fades (where only the
clip fading in fires), and into the AnimationEvents resource that holds one step's events."""

from __future__ import annotations

import pytest

from engine.animation.clip import AnimationClip
from engine.animation.events import AnimationEvents, passed
from engine.components import Transform
from engine.components.animation import Animator, Skeleton
from engine.systems.animation import AnimationSystem
from engine.testing import make_world
from tests.helpers import bend_clip, chain

STEP = 1 / 32  # exact in binary, so the step a marker lands in is not float noise


def walker(events=((0.25, "left"), (0.75, "right")), speed: float = 1.0):
    """A world with one chain character playing a 1 s "walk" with ``events``, and a
    2 s "run" stepping at 0 and 1 s."""
    walk = bend_clip("walk", duration=1.0)
    walk.events = list(events)
    run = AnimationClip(
        "run", bend_clip(duration=2.0).channels, events=[(1.0, "step"), (0.0, "step")]
    )
    world = make_world()
    animator = Animator([walk, run], "walk", speed=speed)
    entity = world.create_entity(Transform(), Skeleton(chain()), animator)
    return world, entity, animator


def run_steps(world, steps: int, dt: float = STEP) -> list[tuple[int, str, float]]:
    """Tick the AnimationSystem ``steps`` times; every event with the step it fired in."""
    system, seen = AnimationSystem(), []
    for step in range(steps):
        system.update(world, dt)
        seen += [(step, e.name, e.time) for e in world.resource(AnimationEvents)]
    return seen


def test_a_marker_fires_once_per_loop_in_the_step_that_passes_its_time():
    world, _, _ = walker()
    seen = run_steps(world, 96)  # 3 s of a 1 s loop
    assert [name for _, name, _ in seen] == ["left", "right"] * 3
    # the step covering [t, t + dt) holds the marker: 0.25 s is step 8, 0.75 s step 24
    assert [step for step, _, _ in seen] == [8, 24, 40, 56, 72, 88]
    assert all(time in (0.25, 0.75) for _, _, time in seen)
    assert world.resource(AnimationEvents).fired == []  # only the last step's events are kept


def test_the_events_name_their_entity_and_clip():
    world, entity, _ = walker()
    system = AnimationSystem()
    for _ in range(9):
        system.update(world, STEP)
    (event,) = world.resource(AnimationEvents).named("left")
    assert (event.entity, event.clip, event.name) == (entity, "walk", "left")


@pytest.mark.parametrize("speed", [0.5, 1.7, 3.0])
def test_speed_changes_the_rate_not_the_count_per_loop(speed):
    world, _, _ = walker(speed=speed)
    steps = round(4.0 / speed / STEP)  # four loops' worth of steps at this speed
    seen = run_steps(world, steps)
    assert len(seen) == 8
    assert [name for _, name, _ in seen] == ["left", "right"] * 4


def test_a_speed_change_mid_play_misses_and_doubles_nothing():
    world, _, animator = walker()
    system, names = AnimationSystem(), []
    for step in range(128):
        animator.speed = (0.4, 2.5, 1.0, -1.0)[step // 32]
        system.update(world, STEP)
        names += [e.name for e in world.resource(AnimationEvents)]
    # clip time goes 0 -> 0.4 -> 2.9 -> 3.9 -> 2.9: markers passed are counted each way
    forward = passed([(0.25, "left"), (0.75, "right")], 0.0, 3.9, 1.0, True)
    back = passed([(0.25, "left"), (0.75, "right")], 3.9, 2.9, 1.0, True)
    assert names == [n for _, n in forward + back]
    assert names[-2:] == ["right", "left"]  # backwards, the later marker first


def test_a_step_longer_than_the_loop_fires_each_pass():
    assert passed([(0.5, "x")], 0.2, 3.2, 1.0, True) == [(0.5, "x")] * 3
    assert passed([(0.5, "x")], 0.2, 3.2, 1.0, False) == [(0.5, "x")]  # held at the end
    assert passed([(0.0, "x")], 0.0, 0.05, 1.0, True) == [(0.0, "x")]  # the very first step
    assert passed([(1.0, "x")], 0.95, 1.0, 1.0, False) == []  # [start, end): the next step
    assert passed([(1.0, "x")], 1.0, 1.05, 1.0, False) == [(1.0, "x")]


def test_a_clip_that_does_not_loop_fires_once():
    world, _, animator = walker()
    animator.loop = False
    seen = run_steps(world, 96)
    assert [name for _, name, _ in seen] == ["left", "right"]


def test_a_cross_fade_fires_only_the_clip_fading_in():
    world, _, animator = walker()
    system, seen = AnimationSystem(), []
    for step in range(82):
        if step == 16:  # at 0.5 s: the walk's "right" (0.75) is still to come
            animator.play("run", fade=0.6)
        system.update(world, STEP)
        seen += [(step, e.clip, e.name) for e in world.resource(AnimationEvents)]
    assert [(clip, name) for _, clip, name in seen] == [
        ("walk", "left"),
        ("run", "step"),  # the run starts at 0 s: its first marker
        ("run", "step"),  # and 1 s later its second; the fading walk fired nothing
        ("run", "step"),  # and 2 s into it, the loop's first again
    ]
    assert [step for step, _, _ in seen] == [8, 16, 48, 80]
    assert animator.fade_from is None  # the fade is over and nothing fired twice


def test_a_paused_animator_fires_nothing():
    world, _, animator = walker()
    animator.playing = False
    assert run_steps(world, 40) == []


def test_clip_events_are_sorted_and_typed():
    clip = AnimationClip("c", bend_clip().channels, events=[(0.5, "b"), ("0.25", 7)])
    assert clip.events == [(0.25, "7"), (0.5, "b")]
