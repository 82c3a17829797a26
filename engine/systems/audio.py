"""AudioSystem: every Sound's playback time, gain and pan each fixed step, and the voices.

The listener is the active camera: its world position, and its right vector for the stereo
pan. Gains are worked out in numpy for all sounds together (``engine.audio.spatial``); the
loudest, then nearest, ``max_voices`` sounds get a voice and the backend is handed exactly
those (``AudioBackend.sync``). The rest keep their time running, silent (gain 0), so one that
comes back into the cap is where it should be; a paused or stopped Sound has no voice (a
resumed one starts a new one at its time). The system runs last, after the Transform
system, so it hears where things are this step. A backend that fails is dropped for the
silent one with one warning: a sound device never stops the frame.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from engine.audio.backend import AudioBackend, SilentBackend, Voice, VoiceKey
from engine.audio.source import SoundSource
from engine.audio.spatial import attenuation, stereo_pan, voice_cap
from engine.components.audio import PLAYING, STOPPED, Sound
from engine.components.transform import Transform
from engine.resources import ActiveCamera
from engine.systems.base import System
from engine.world import World

log = logging.getLogger("engine.audio")
DEFAULT_VOICES = 32


@dataclass(slots=True)
class AudioSettings:
    """The world's master ``volume`` (0..1) and ``muted``: a game's mute key and volume
    slider write these, the AudioSystem reads them every step."""

    volume: float = 1.0
    muted: bool = False
    voices: list[dict] = field(default_factory=list)  # the last step's voices, for --stats


class AudioSystem(System):
    """Plays the world's Sounds through ``backend`` (silent unless given one, or until the
    App opens a device with :meth:`use_device`), at most ``max_voices`` at once."""

    stage = "transform"

    def __init__(
        self, backend: AudioBackend | None = None, max_voices: int = DEFAULT_VOICES
    ) -> None:
        if max_voices < 1:
            raise ValueError(f"max_voices must be at least 1, got {max_voices}")
        self.backend: AudioBackend = backend or SilentBackend()
        self.max_voices = max_voices

    def use_device(self) -> None:
        """Play through the sound device where there is one (else stay silent)."""
        from engine.audio.pyglet_backend import open_device_backend

        self.close()
        self.backend = open_device_backend()

    def close(self) -> None:
        """Stop every voice and let the device go (the App does this when it closes); a
        backend that fails even at that is only logged."""
        try:
            self.backend.close()
        except Exception:
            log.debug("closing audio backend %s", self.backend.name, exc_info=True)

    def update(self, world: World, dt: float) -> None:
        settings = world.try_resource(AudioSettings)
        if settings is None:
            settings = AudioSettings()
            world.set_resource(settings)
        sounds = world.get_component(Sound)
        ended = _advance(sounds, dt)
        for _, sound in sounds:
            sound.gain, sound.pan = 0.0, 0.0
        voices = self._voices(world, [(e, s) for e, s in sounds if s.state == PLAYING], settings)
        settings.voices = [_describe(key, voice) for key, voice in voices.items()]
        self._sync(voices)
        for entity in ended:
            world.delete_entity(entity)

    def _voices(
        self, world: World, sounds: list[tuple[int, Sound]], settings: AudioSettings
    ) -> dict[VoiceKey, Voice]:
        if not sounds:
            return {}
        gains, pans, distances = _spatial(world, sounds)
        master = 0.0 if settings.muted else max(settings.volume, 0.0)
        gains *= np.array([max(s.volume, 0.0) for _, s in sounds]) * master
        keep = voice_cap(gains, distances, self.max_voices)
        voices: dict[VoiceKey, Voice] = {}
        for i in np.flatnonzero(keep).tolist():
            entity, sound = sounds[i]
            sound.gain, sound.pan = float(gains[i]), float(pans[i])
            voices[(entity, sound.starts)] = Voice(
                sound.source,
                sound.gain,
                sound.pan,
                sound.pitch,
                sound.loop,
                sound.time,
                sound.positional,
            )
        return voices

    def _sync(self, voices: dict[VoiceKey, Voice]) -> None:
        try:
            self.backend.sync(voices)
        except Exception as exc:  # a device gone, a driver error: carry on in silence
            log.warning(
                "audio backend %s failed (%s: %s); sounds are silent from now on",
                self.backend.name,
                type(exc).__name__,
                exc,
            )
            self.close()  # players it made may still sound: stop what can be stopped
            self.backend = SilentBackend()
            self.backend.sync(voices)


def _advance(sounds: list[tuple[int, Sound]], dt: float) -> list[int]:
    """Move playing sounds' times on by ``dt * pitch``; loops wrap, others stop at their end.
    Returns the one-shots that ended (their entities go)."""
    ended = []
    for entity, sound in sounds:
        if sound.state != PLAYING:
            continue
        duration = sound.source.duration
        sound.time += dt * max(sound.pitch, 0.0)
        if sound.loop:
            sound.time = sound.time % duration if duration > 0.0 else 0.0
        elif sound.time >= duration:
            sound.state, sound.time = STOPPED, 0.0
            if sound.one_shot:
                ended.append(entity)
    return ended


def _spatial(
    world: World, sounds: list[tuple[int, Sound]]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance gain, pan and distance of each sound from the listener (1, 0, 0 for one
    heard everywhere: not positional, or without a Transform)."""
    count = len(sounds)
    gains, pans, distances = np.ones(count), np.zeros(count), np.zeros(count)
    with_transform = set(world.entities_with(Sound, Transform))
    placed = [
        i
        for i, (entity, sound) in enumerate(sounds)
        if sound.positional and entity in with_transform
    ]
    if not placed:
        return gains, pans, distances
    store = world.transforms
    rows = store.rows_of([sounds[i][0] for i in placed])
    listener, right = _listener(world)
    offsets = store.world[rows, :3, 3].astype(np.float64) - listener
    d = np.linalg.norm(offsets, axis=1)
    params = np.array([[s.min_distance, s.max_distance, s.rolloff] for _, s in sounds])[placed]
    gain = attenuation(d, params[:, 0], params[:, 1], params[:, 2])
    gains[placed] = np.where(d > params[:, 1], 0.0, gain)  # culled past max_distance
    pans[placed] = stereo_pan(offsets, right)
    distances[placed] = d
    return gains, pans, distances


def _listener(world: World) -> tuple[np.ndarray, np.ndarray]:
    """The active camera's world position and unit right vector (the origin and +x when
    there is no camera)."""
    camera = world.try_resource(ActiveCamera)
    entity = camera.entity if camera is not None else None
    transform = None if entity is None else world.try_component(entity, Transform)
    if transform is None:
        return np.zeros(3), np.array([1.0, 0.0, 0.0])
    matrix = transform.world_matrix.astype(np.float64)
    right = matrix[:3, 0]
    norm = np.linalg.norm(right)
    return matrix[:3, 3].copy(), right / norm if norm > 1e-9 else np.array([1.0, 0.0, 0.0])


def _describe(key: VoiceKey, voice: Voice) -> dict:
    return {
        "entity": key[0],
        "sound": voice.source.name,
        "gain": round(voice.gain, 4),
        "pan": round(voice.pan, 4),
        "loop": voice.loop,
    }


def play_sound(
    world: World,
    source: SoundSource,
    position: tuple[float, float, float] | np.ndarray | None = None,
    volume: float = 1.0,
    pitch: float = 1.0,
    **options: float,
) -> int:
    """Play ``source`` once and forget it: a new entity with a one-shot Sound (at
    ``position`` when given, else heard everywhere), deleted when the sound ends. ``options``
    are Sound's distance fields (min_distance, max_distance, rolloff). Returns the entity."""
    sound = Sound(
        source,
        volume=volume,
        pitch=pitch,
        positional=position is not None,
        one_shot=True,
        **options,
    )
    if position is None:
        return world.create_entity(sound)
    return world.create_entity(Transform(position=tuple(position)), sound)
