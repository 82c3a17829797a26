"""Fuzzing load_sound: small WAVs (8, 16 and 24-bit, mono and stereo) mutated as bytes, and
with a header field (channels, rate, bit width, data size) set to an odd value. Each case
decodes into a valid SoundSource or is an AssetError (see tests/fuzzing.py); strict loads,
so no failure hides behind the lenient silence."""

from __future__ import annotations

import functools
import io
import struct
import wave

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from engine.audio import SoundSource, load_sound
from tests.fuzzing import FUZZ, INTERESTING, mutated_bytes, outcome

# Byte offsets of the fields in a canonical 44-byte WAV header, and their struct formats.
FIELDS = {"channels": (22, "<H"), "rate": (24, "<I"), "width": (34, "<H"), "size": (40, "<I")}


def _wav(channels: int, width: int) -> bytes:
    t = np.linspace(0.0, 1.0, 40)
    samples = np.sin(np.outer(t * 20.0, np.arange(1, channels + 1))) * 0.8
    ints = (samples * (2 ** (8 * width - 1) - 1)).astype("<i4")
    if width == 1:
        data = (ints + 128).astype(np.uint8).tobytes()
    else:
        data = b"".join(v.to_bytes(4, "little", signed=True)[:width] for v in ints.ravel().tolist())
    out = io.BytesIO()
    with wave.open(out, "wb") as writer:
        writer.setnchannels(channels)
        writer.setsampwidth(width)
        writer.setframerate(8000)
        writer.writeframes(data)
    return out.getvalue()


@functools.cache
def _seeds() -> dict[str, bytes]:
    return {f"{c}ch-{w * 8}bit": _wav(c, w) for c in (1, 2) for w in (1, 2, 3)}


@st.composite
def _header_edit(draw: st.DrawFn, seed: bytes) -> bytes:
    offset, form = FIELDS[draw(st.sampled_from(sorted(FIELDS)))]
    bits = struct.calcsize(form) * 8
    value = draw(st.sampled_from([v for v in INTERESTING if 0 <= v < 2**bits]))
    return seed[:offset] + struct.pack(form, value) + seed[offset + struct.calcsize(form) :]


def check_sound(source: SoundSource) -> None:
    samples = source.samples
    assert samples.dtype == np.float32 and samples.ndim == 2
    assert 1 <= samples.shape[1] <= 8
    assert np.isfinite(samples).all() and np.abs(samples).max(initial=0.0) <= 1.0
    assert source.rate > 0 and source.duration >= 0.0


def test_the_seeds_decode() -> None:
    for name, data in _seeds().items():
        with wave.open(io.BytesIO(data)) as reader:
            assert reader.getnframes() == 40, name


@FUZZ
@given(data=st.data())
def test_mutated_wavs(tmp_path_factory, data: st.DataObject) -> None:
    seeds = _seeds()
    seed = seeds[data.draw(st.sampled_from(sorted(seeds)))]
    if data.draw(st.booleans()):
        mutated = data.draw(_header_edit(seed))
    else:
        mutated = data.draw(mutated_bytes(seed))
    folder = tmp_path_factory.getbasetemp() / "fuzz-sounds"
    folder.mkdir(exist_ok=True)
    path = folder / "case.wav"
    path.write_bytes(mutated)
    outcome(lambda: load_sound(path, strict=True), check_sound)
