"""The pyglet side of sound, in a fresh interpreter under Xvfb (pyglet.media needs a display
to import): the device backend's players on pyglet's own silent driver (made lazily, given
the voice's volume, pan position, pitch and loop, let go when the voice leaves), pyglet's
decoder reading what the engine's WAV reader reads, and the App's fallback to the silent
backend where pyglet finds no audio device."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import skip_or_fail

pytestmark = pytest.mark.window
ROOT = Path(__file__).resolve().parent.parent

SCRIPT = """
import json, sys, wave
from pathlib import Path
import numpy as np
import pyglet.media
from engine.audio import SilentBackend, SoundSource, Voice, load_sound
import soundfile
from engine.audio.pyglet_backend import PygletBackend
from engine.systems.audio import AudioSystem

out = {"driver": type(pyglet.media.get_audio_driver()).__name__}
backend = PygletBackend(pyglet.media)
stereo = SoundSource(np.zeros((2205, 2), np.float32), 22050, "stereo")
backend.sync({
    (1, 0): Voice(stereo, 0.5, -0.6, 1.25, True, 0.05, True),
    (2, 0): Voice(stereo, 1.0, 0.0, 1.0, False, 0.0, False),
})
players = backend._players
out["made"] = len(players)
p = players[(1, 0)]
out["first"] = [p.volume, list(p.position), p.pitch, p.loop, p.playing]
out["channels"] = [players[k].source.audio_format.channels for k in sorted(players)]
backend.sync({(1, 0): Voice(stereo, 0.25, 1.0, 1.0, True, 0.1, True)})
out["after"] = [len(players), players[(1, 0)] is p, p.volume, list(p.position)]
backend.close()
out["closed"] = len(players)

path = Path(sys.argv[2])
t = np.arange(800) / 8000
pcm = (np.sin(2 * np.pi * 440 * t) * 20000).astype("<i2")
with wave.open(str(path), "wb") as w:
    w.setnchannels(1); w.setsampwidth(2); w.setframerate(8000); w.writeframes(pcm.tobytes())
ours = load_sound(path, strict=True)
theirs, rate = soundfile.read(str(path), dtype="float32", always_2d=True)
out["decoded"] = [rate, len(theirs), float(np.abs(ours.samples - theirs).max())]

audio = AudioSystem()
audio.use_device()
out["device"] = type(audio.backend).__name__
json.dump(out, open(sys.argv[1], "w"))
"""


def test_the_pyglet_backend_and_decoder_on_pyglets_silent_driver(tmp_path):
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        skip_or_fail("xvfb-run is not installed (Debian package xvfb)")
    out, wav = tmp_path / "out.json", tmp_path / "tone.wav"
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["PYGLET_AUDIO"] = "silent"  # the same driver on every machine, device or not
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    cmd = [xvfb, "-a", sys.executable, "-c", SCRIPT, str(out), str(wav)]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    found = json.loads(out.read_text())
    assert found["driver"] == "SilentDriver" and found["made"] == 2
    volume, position, pitch, loop, playing = found["first"]
    assert volume == 0.5 and pitch == 1.25 and loop and playing
    assert position == pytest.approx([-0.6, 0.0, -0.8])  # on the unit circle, to the left
    assert found["channels"] == [1, 2]  # the panned voice mixed to mono, the other kept
    assert found["after"] == [1, True, 0.25, pytest.approx([1.0, 0.0, 0.0])]
    assert found["closed"] == 0
    rate, frames, difference = found["decoded"]
    assert (rate, frames) == (8000, 800) and difference < 1e-4
    assert found["device"] == "SilentBackend"  # pyglet found no device: the engine's silence
