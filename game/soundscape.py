"""The demo's soundscape: birds by day and crickets at night, cross-fading with the hour;
wind rising and falling with slow gusts; the campfire crackling where it stands; water
lapping at the shore nearest the listener; and footsteps under the hiker, on the walk and run
clips' animation events (a marker at each heel strike).

M mutes and unmutes; the master volume is ``AudioSettings.volume`` (``--volume``). The
sounds are the project's own, synthesised in ``game.sounds``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from engine.animation.clip import AnimationClip
from engine.animation.events import AnimationEvents
from engine.audio.source import SoundSource
from engine.components import Sound, Transform
from engine.resources import ActiveCamera, Clock, Input, TimeOfDay
from engine.systems.audio import AudioSettings, play_sound
from engine.systems.base import System
from engine.world import World
from game.character import RUN, RUN_PERIOD, WALK, WALK_PERIOD
from game.sounds import FOOTSTEP_VARIANTS, demo_sounds

MUTE_KEY = "m"
FOOTSTEP = "footstep"
# Heel strikes: the left at the start of each gait cycle, the right half a cycle later
# (game.character.gait puts the left hip forward at its strike, at phase 0).
FOOTSTEPS = {WALK: (0.0, WALK_PERIOD / 2), RUN: (0.0, RUN_PERIOD / 2)}
STEP_VOLUME = {WALK: 0.35, RUN: 0.6}
BIRDS, CRICKETS = 0.45, 0.4  # their volumes at full day and full night
WIND_CALM, WIND_GUST = 0.12, 0.45
SHORE_OFFSET = 1.0  # metres in from the waterline, where the water is heard from


@dataclass(slots=True)
class Soundscape:
    """Resource: the soundscape's entities and what places them."""

    birds: int
    crickets: int
    wind: int
    water: int
    lake_centre: tuple[float, float]
    lake_radius: float
    lake_level: float
    footsteps: tuple[SoundSource, ...]
    rng: np.random.Generator


def mark_footsteps(clips: Sequence[AnimationClip]) -> None:
    """Put a footstep marker at each heel strike of the walk and run clips (a side table:
    the clips come from the character's cache, which holds no events)."""
    for clip in clips:
        if clip.name in FOOTSTEPS:
            clip.events = [(time, FOOTSTEP) for time in FOOTSTEPS[clip.name]]


def add_soundscape(
    app,
    campfire: tuple[float, float, float],
    lake_centre: tuple[float, float],
    lake_radius: float,
    lake_level: float,
    clips: Sequence[AnimationClip],
) -> Soundscape:
    """The ambient loops, the fire's positional crackle and the water; footstep markers on
    ``clips``; the SoundscapeSystem (once)."""
    world = app.world
    sounds = demo_sounds()
    if world.try_resource(AudioSettings) is None:
        world.set_resource(AudioSettings())

    def ambient(name: str, volume: float) -> int:
        return world.create_entity(Sound(sounds[name], volume=volume, loop=True, positional=False))

    fire = Sound(sounds["fire"], volume=0.9, loop=True, min_distance=1.5, max_distance=45.0)
    world.create_entity(Transform(position=campfire), fire)
    water = Sound(sounds["water"], volume=0.7, loop=True, min_distance=2.0, max_distance=40.0)
    x, z = lake_centre
    scape = Soundscape(
        birds=ambient("birds", BIRDS),
        crickets=ambient("crickets", 0.0),
        wind=ambient("wind", WIND_CALM),
        water=world.create_entity(Transform(position=(x, lake_level, z)), water),
        lake_centre=(float(x), float(z)),
        lake_radius=float(lake_radius),
        lake_level=float(lake_level),
        footsteps=tuple(sounds[f"footstep{v}"] for v in range(FOOTSTEP_VARIANTS)),
        rng=np.random.default_rng(7),
    )
    world.set_resource(scape)
    mark_footsteps(clips)
    app.add_system(SoundscapeSystem())
    return scape


def daylight(hours: float) -> float:
    """1 by day, 0 by night, easing over dawn (5:30-7:00) and dusk (18:30-20:00)."""

    def ease(a: float, b: float) -> float:
        u = min(max((hours - a) / (b - a), 0.0), 1.0)
        return u * u * (3.0 - 2.0 * u)

    return ease(5.5, 7.0) * (1.0 - ease(18.5, 20.0))


def gust(seconds: float) -> float:
    """0 (calm) to 1 (a gust): slow waves of incommensurate periods, so gusts never repeat."""
    wave = (
        math.sin(seconds * 0.21)
        + 0.6 * math.sin(seconds * 0.53 + 1.3)
        + 0.3 * math.sin(seconds * 1.37)
    )
    return min(max((wave + 0.6) / 2.2, 0.0), 1.0)


class SoundscapeSystem(System):
    """Each step: the mute key, the day's and the wind's volumes, where the water is heard,
    and a footstep for each marker the last animation step passed."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        scape = world.try_resource(Soundscape)
        if scape is None:
            return
        inp, settings = world.try_resource(Input), world.try_resource(AudioSettings)
        if inp is not None and settings is not None and MUTE_KEY in inp.keys_pressed:
            settings.muted = not settings.muted
        time = world.try_resource(TimeOfDay)
        day = daylight(time.hours if time is not None else 12.0)
        _set(world, scape.birds, volume=BIRDS * day)
        _set(world, scape.crickets, volume=CRICKETS * (1.0 - day))
        clock = world.try_resource(Clock)
        g = gust(clock.time if clock is not None else 0.0)
        _set(
            world, scape.wind, volume=WIND_CALM + (WIND_GUST - WIND_CALM) * g, pitch=0.9 + 0.25 * g
        )
        self._place_water(world, scape)
        self._footsteps(world, scape)

    def _place_water(self, world: World, scape: Soundscape) -> None:
        """The water's sound at the point of the shore nearest the listener."""
        listener = _listener_position(world)
        water = world.try_component(scape.water, Transform)
        if listener is None or water is None:
            return
        cx, cz = scape.lake_centre
        dx, dz = listener[0] - cx, listener[2] - cz
        reach = math.hypot(dx, dz)
        inner = max(scape.lake_radius - SHORE_OFFSET, 0.0)
        scale = min(inner / reach, 1.0) if reach > 1e-6 else 0.0
        water.position = (cx + dx * scale, scape.lake_level, cz + dz * scale)

    def _footsteps(self, world: World, scape: Soundscape) -> None:
        events = world.try_resource(AnimationEvents)
        if events is None:
            return
        for event in events.named(FOOTSTEP):
            transform = world.try_component(event.entity, Transform)
            if transform is None:
                continue
            step = scape.footsteps[int(scape.rng.integers(len(scape.footsteps)))]
            play_sound(
                world,
                step,
                position=transform.world_position.copy(),
                volume=STEP_VOLUME.get(event.clip, 0.4),
                pitch=float(scape.rng.uniform(0.9, 1.12)),
                max_distance=30.0,
            )


def _set(world: World, entity: int, **values: float) -> None:
    sound = world.try_component(entity, Sound)
    if sound is not None:
        for name, value in values.items():
            setattr(sound, name, value)


def _listener_position(world: World) -> np.ndarray | None:
    camera = world.try_resource(ActiveCamera)
    if camera is None or camera.entity is None:
        return None
    transform = world.try_component(camera.entity, Transform)
    return None if transform is None else transform.world_position
