"""Sound: sources decoded to numpy, and the backends the AudioSystem plays them through.

``load_sound(path)`` reads a WAV or Ogg Vorbis file into a :class:`SoundSource`; a ``Sound``
component plays one on an entity, and ``play_sound(world, source, position=...)`` plays a
one-shot (both in ``engine``). The silent backend is the default: it keeps the voices, so
tests and headless runs see what would sound; a window's App plays through pyglet.media.
"""

from engine.audio.backend import AudioBackend, SilentBackend, Voice
from engine.audio.loader import load_sound, ogg_decoder_available
from engine.audio.source import SoundSource

__all__ = [
    "AudioBackend",
    "SilentBackend",
    "SoundSource",
    "Voice",
    "load_sound",
    "ogg_decoder_available",
]
