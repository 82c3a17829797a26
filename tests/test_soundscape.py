"""The demo's soundscape on a fake world: birds by day and crickets by night, cross-fading at
dawn and dusk; wind following the gusts; the water heard from the shore nearest the camera;
footsteps on the walk clip's heel strikes; the mute key; and the synthesised sounds
themselves (finite, mono, through the cache)."""

from __future__ import annotations

import numpy as np
import pytest

from engine.components import Camera, Sound, Transform
from engine.components.animation import Animator, Skeleton
from engine.resources import ActiveCamera, Input, TimeOfDay
from engine.systems.animation import AnimationSystem
from engine.systems.audio import AudioSettings, AudioSystem
from engine.systems.transform import TransformSystem
from engine.testing import FakeApp, tick
from game import soundscape
from game.character import WALK, WALK_PERIOD
from game.sounds import FOOTSTEP_VARIANTS, LOOPS, RATE, demo_sounds
from game.soundscape import BIRDS, CRICKETS, Soundscape, add_soundscape
from tests.helpers import bend_clip, chain

LAKE = ((40.0, 0.0), 10.0, -1.0)  # centre, radius, level


def scene(hours: float = 12.0):
    app = FakeApp()
    world = app.world
    walk = bend_clip(WALK, duration=WALK_PERIOD)
    hiker = world.create_entity(
        Transform(position=(0, 0, -3)), Skeleton(chain()), Animator([walk], WALK)
    )
    camera = world.create_entity(Transform(), Camera())
    world.resource(ActiveCamera).entity = camera
    world.set_resource(TimeOfDay(hours=hours))
    scape = add_soundscape(app, (5.0, 0.0, 0.0), *LAKE, [walk])
    audio = AudioSystem()
    systems = [*app.systems, AnimationSystem(), TransformSystem(), audio]
    return world, systems, scape, audio, hiker


def volumes(world, scape: Soundscape) -> tuple[float, float]:
    return world.component(scape.birds, Sound).volume, world.component(scape.crickets, Sound).volume


@pytest.mark.parametrize(
    ("hours", "birds", "crickets"),
    [(12.0, BIRDS, 0.0), (0.0, 0.0, CRICKETS), (3.0, 0.0, CRICKETS), (15.0, BIRDS, 0.0)],
)
def test_birds_by_day_and_crickets_by_night(hours, birds, crickets):
    world, systems, scape, _, _ = scene(hours)
    tick(world, systems)
    assert volumes(world, scape) == pytest.approx((birds, crickets))


def test_dawn_and_dusk_cross_fade():
    world, systems, scape, _, _ = scene(5.0)
    seen = []
    for hours in np.arange(5.0, 7.6, 0.25):
        world.resource(TimeOfDay).hours = float(hours)
        tick(world, systems)
        seen.append(volumes(world, scape))
    birds, crickets = np.array(seen).T
    assert (np.diff(birds) >= 0).all() and (np.diff(crickets) <= 0).all()
    assert 0.0 < birds[6] < BIRDS and 0.0 < crickets[6] < CRICKETS  # 6:30, half-way
    assert birds[0] == 0.0 and crickets[-1] == 0.0


def test_the_wind_rises_and_falls_with_the_gusts():
    gusts = [soundscape.gust(t) for t in np.arange(0.0, 120.0, 0.5)]
    assert min(gusts) < 0.2 and max(gusts) > 0.8
    world, systems, scape, _, _ = scene()
    wind = world.component(scape.wind, Sound)
    levels = set()
    for _ in range(4):
        tick(world, systems, dt=2.0)
        levels.add(round(wind.volume, 3))
    assert len(levels) == 4


def test_the_water_is_heard_from_the_nearest_shore():
    world, systems, scape, _, _ = scene()
    tick(world, systems)
    water = world.component(scape.water, Transform).position
    # camera at the origin, lake centred at x = 40 with radius 10: the shore's west end
    assert water == pytest.approx([40.0 - 9.0, -1.0, 0.0])
    assert world.component(scape.water, Sound).gain > 0.0


def test_footsteps_fall_on_the_walks_heel_strikes():
    world, systems, _, audio, _ = scene()
    heard: dict[tuple, tuple[int, float]] = {}  # footstep voice: (first step heard, gain)
    for step in range(128):  # 2.13 s: the walk's strikes at 0, 0.525, 1.05, 1.575, 2.1 s
        tick(world, systems)
        for key, voice in audio.backend.voices.items():
            if voice.source.name.startswith("<demo footstep"):
                heard.setdefault(key, (step, voice.gain))
    firsts = sorted(step for step, _ in heard.values())
    # each is played the step after the animation step that passed its marker: the first at
    # step 1, the rest half a walk cycle apart (31.5 steps; the step a strike lands in is
    # within float noise of a boundary at 1.05 s)
    assert len(firsts) == 5 and firsts[0] == 1
    assert np.abs(np.diff(firsts) - WALK_PERIOD / 2 * 60).max() <= 1.0
    # at the hiker, 3 m away: the walk's step volume at OpenAL's 1 / 3
    assert all(g == pytest.approx(soundscape.STEP_VOLUME[WALK] / 3.0) for _, g in heard.values())
    assert len([s for _, s in world.get_component(Sound) if s.one_shot]) <= 1  # they end


def test_the_mute_key_toggles_all_sound():
    world, systems, _, audio, _ = scene()
    world.resource(Input).keys_pressed.add("m")
    tick(world, systems)
    assert world.resource(AudioSettings).muted and not audio.backend.voices
    tick(world, systems)  # a press is one step's edge: the next step leaves it muted
    assert world.resource(AudioSettings).muted
    world.resource(Input).keys_pressed.add("m")
    tick(world, systems)
    assert not world.resource(AudioSettings).muted and audio.backend.voices


def test_the_synthesised_sounds_are_mono_finite_and_cached():
    first, again = demo_sounds(), demo_sounds()
    assert set(first) == {*LOOPS, *(f"footstep{v}" for v in range(FOOTSTEP_VARIANTS))}
    for name, source in first.items():
        assert source.rate == RATE and source.channels == 1
        assert np.isfinite(source.samples).all() and 0.5 < np.abs(source.samples).max() <= 1.0
        np.testing.assert_array_equal(source.samples, again[name].samples)
    assert all(first[name].duration >= 4.0 for name in LOOPS)
    assert first["footstep0"].duration < 0.3


@pytest.mark.gl
def test_headless_stats_list_the_voices(tmp_path, gl_context):
    import json

    from game.__main__ import main

    stats = tmp_path / "stats.json"
    args = ["--headless", "--frames", "3", "--size", "64x48", "--terrain-size", "17"]
    assert main([*args, "--stats", str(stats), "--screenshot", str(tmp_path / "s.png"),
                 "--volume", "0.5"]) == 0  # fmt: skip
    voices = {v["sound"]: v for v in json.loads(stats.read_text())["voices"]}
    assert {"<demo birds>", "<demo wind>", "<demo fire>"} <= voices.keys()  # 10:00, by the fire
    assert "<demo crickets>" not in voices  # silent by day, so no voice
    assert voices["<demo birds>"]["gain"] == pytest.approx(0.5 * BIRDS)
    assert -1.0 <= voices["<demo fire>"]["pan"] <= 1.0 and voices["<demo fire>"]["loop"]
