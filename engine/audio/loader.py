"""load_sound: WAV through the standard library, Ogg Vorbis through soundfile (libsndfile).

The file's first bytes say what it is (RIFF/WAVE or OggS), not its suffix. WAV (PCM, 8 to 32
bits, any channel count) needs nothing beyond Python. pyglet decodes Ogg Vorbis only through
FFmpeg's libraries or PyOgg, neither of which a pip install brings, so Ogg goes through
soundfile, whose wheels carry libsndfile with Vorbis; where it cannot be imported an Ogg file
is an AssetError that says so. Like textures, a missing or unreadable file is lenient by
default (one warning, and the sound plays as silence) and an AssetError with ``strict=True``.
"""

from __future__ import annotations

import importlib.util
import logging
import struct
import wave
from pathlib import Path

import numpy as np

from engine.assets.limits import current_limits
from engine.audio.source import SoundSource
from engine.errors import AssetError

log = logging.getLogger("engine.assets")
MAX_CHANNELS = 8
MAX_RATE = 384_000
OGG_MISSING = (
    "Ogg Vorbis cannot be decoded here: the soundfile package (libsndfile) is not "
    "importable; install it (pip install soundfile), or convert the file to WAV"
)


def load_sound(path: str | Path, strict: bool = False) -> SoundSource:
    """The sound in the WAV or Ogg Vorbis file at ``path``, decoded to float samples.

    A missing, unreadable or broken file is an AssetError naming it with ``strict``; without,
    it is logged once (logger ``engine.assets``) and the sound is silence, so a game with a
    missing sound still runs, as it does with a missing texture.
    """
    try:
        return read_sound(Path(path))
    except AssetError as error:
        if strict:
            raise
        log.warning("%s; it plays as silence", error)
        return SoundSource.silence(str(path))


def read_sound(path: Path) -> SoundSource:
    """Decode ``path``; every failure is an AssetError naming it."""
    try:
        with open(path, "rb") as handle:
            head = handle.read(12)
    except FileNotFoundError:
        raise AssetError(path, "sound file not found") from None
    except OSError as exc:
        raise AssetError(path, f"cannot read the sound file ({exc.strerror or exc})") from None
    if head[:4] == b"RIFF" and head[8:12] == b"WAVE":
        return _read_wav(path)
    if head[:4] == b"OggS":
        if not ogg_decoder_available():
            raise AssetError(path, OGG_MISSING)
        return _read_ogg(path)
    raise AssetError(path, "not a sound file the engine reads (WAV or Ogg Vorbis)")


def _read_wav(path: Path) -> SoundSource:
    try:
        with wave.open(str(path), "rb") as reader:
            channels, width = reader.getnchannels(), reader.getsampwidth()
            rate, frames = reader.getframerate(), reader.getnframes()
            _check_format(path, channels, width, rate, frames)
            data = reader.readframes(frames)
    except (wave.Error, EOFError, struct.error, ValueError, OverflowError, RuntimeError) as exc:
        raise AssetError(path, f"broken or unsupported WAV ({exc or type(exc).__name__})") from None
    usable = len(data) - len(data) % (channels * width)  # a truncated file: its whole frames
    return SoundSource(_pcm_to_float(data[:usable], width, channels), rate, str(path))


def _check_format(path: Path, channels: int, width: int, rate: int, frames: int) -> None:
    if not 1 <= channels <= MAX_CHANNELS:
        raise AssetError(path, f"{channels} channels (1 to {MAX_CHANNELS} are read)")
    if width not in (1, 2, 3, 4):
        raise AssetError(path, f"{width * 8}-bit samples (8, 16, 24 or 32-bit PCM are read)")
    if not 1 <= rate <= MAX_RATE:
        raise AssetError(path, f"sample rate {rate} Hz is out of range (1 to {MAX_RATE})")
    limit = current_limits().max_elements
    if frames * channels > limit:
        raise AssetError(path, f"declares {frames * channels} samples, over the limit of {limit}")


def _pcm_to_float(data: bytes, width: int, channels: int) -> np.ndarray:
    """Little-endian PCM bytes (8-bit unsigned, 16/24/32-bit signed) as (frames, channels)."""
    raw = np.frombuffer(data, np.uint8)
    if width == 1:
        samples = (raw.astype(np.float32) - 128.0) / 128.0
    elif width == 3:
        triples = raw.reshape(-1, 3).astype(np.int32)
        joined = triples[:, 0] | (triples[:, 1] << 8) | (triples[:, 2] << 16)
        samples = ((joined ^ 0x800000) - 0x800000).astype(np.float32) / 2**23
    else:
        kind = np.int16 if width == 2 else np.int32
        samples = np.frombuffer(data, f"<{np.dtype(kind).char}").astype(np.float32)
        samples /= float(2 ** (8 * width - 1))
    return samples.reshape(-1, channels)


def ogg_decoder_available() -> bool:
    """Whether Ogg Vorbis can be decoded here (the soundfile package imports)."""
    return importlib.util.find_spec("soundfile") is not None


def _read_ogg(path: Path) -> SoundSource:
    import soundfile

    try:
        info = soundfile.info(str(path))
        _check_format(path, info.channels, 2, info.samplerate, info.frames)
        samples, rate = soundfile.read(str(path), dtype="float32", always_2d=True)
    except AssetError:
        raise
    except Exception as exc:  # soundfile.LibsndfileError, RuntimeError, ValueError
        raise AssetError(path, f"broken or unsupported Ogg ({exc or type(exc).__name__})") from None
    return SoundSource(samples, rate, str(path))
