"""The device backend: a pyglet.media Player per voice, made when the voice starts.

pyglet picks the driver (OpenAL, PulseAudio, XAudio2, DirectSound); where it finds none it
offers its own silent driver, and :func:`open_device_backend` returns the engine's
SilentBackend instead, so the bookkeeping is the same as headless. The AudioSystem already
worked out each voice's gain and pan, so a player is given ``volume`` = gain and a
``position`` on the unit circle in front of the listener that pans it, with a min distance
past that circle so the driver adds no attenuation of its own. Sources reach pyglet as
in-memory WAV files, decoded once each into a StaticSource.
"""

from __future__ import annotations

import io
import logging
import math
import wave

from engine.audio.backend import AudioBackend, SilentBackend, Voice, VoiceKey
from engine.audio.source import SoundSource

log = logging.getLogger("engine.audio")


class PygletBackend:
    """Voices on pyglet.media players; sources turned into pyglet buffers once each."""

    name = "pyglet"

    def __init__(self, media: object) -> None:
        self._media = media
        self._players: dict[VoiceKey, object] = {}
        self._buffers: dict[tuple[int, bool], tuple[SoundSource, object]] = {}

    def sync(self, voices: dict[VoiceKey, Voice]) -> None:
        for key in self._players.keys() - voices.keys():
            self._release(key)
        for key, voice in voices.items():
            player = self._players.get(key)
            if player is None:
                player = self._players[key] = self._start(voice)
            player.volume = voice.gain
            player.pitch = max(voice.pitch, 0.01)
            player.position = (voice.pan, 0.0, -math.sqrt(max(0.0, 1.0 - voice.pan**2)))

    def _start(self, voice: Voice) -> object:
        player = self._media.Player()
        player.min_distance = 2.0  # the unit circle is inside it: no driver attenuation
        player.queue(self._buffer(voice.source, mono=voice.positional))
        player.loop = voice.loop
        if voice.time > 0.0:
            player.seek(voice.time)
        player.play()
        return player

    def _buffer(self, source: SoundSource, mono: bool) -> object:
        """The source as a pyglet StaticSource, decoded from an in-memory 16-bit WAV (the
        public way to hand pyglet samples), mono where it is panned: drivers pan only mono
        sources."""
        key = (id(source), mono)
        cached = self._buffers.get(key)
        if cached is None or cached[0] is not source:
            samples = source.samples.mean(axis=1, keepdims=True) if mono else source.samples
            data = io.BytesIO()
            with wave.open(data, "wb") as writer:
                writer.setnchannels(samples.shape[1])
                writer.setsampwidth(2)
                writer.setframerate(source.rate)
                writer.writeframes((samples * 32767.0).astype("<i2").tobytes())
            data.seek(0)
            static = self._media.load(f"{source.name}.wav", file=data, streaming=False)
            cached = self._buffers[key] = (source, static)
        return cached[1]

    def _release(self, key: VoiceKey) -> None:
        player = self._players.pop(key)
        player.pause()
        player.delete()

    def close(self) -> None:
        for key in list(self._players):
            self._release(key)
        self._buffers.clear()


def open_device_backend() -> AudioBackend:
    """A PygletBackend where pyglet finds an audio device, else a SilentBackend (logged once:
    a game without sound is not an error)."""
    try:
        import pyglet.media

        driver = pyglet.media.get_audio_driver()
    except Exception as exc:  # no display for pyglet.media's imports, a broken driver...
        log.warning("no audio (%s: %s); sounds are silent", type(exc).__name__, exc)
        return SilentBackend()
    if driver is None or type(driver).__name__ == "SilentDriver":
        log.info("no audio device; sounds are silent")
        return SilentBackend()
    return PygletBackend(pyglet.media)
