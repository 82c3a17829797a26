"""The AudioSystem on fake worlds with the silent backend: distance attenuation, stereo pan,
loops, the voice cap, one-shots, mute and a failing device; and load_sound's WAV reading,
its lenient and strict failures, and Ogg where no decoder is installed."""

from __future__ import annotations

import logging
import wave
from pathlib import Path

import numpy as np
import pytest

import engine as ng
from engine.audio import SilentBackend, SoundSource, load_sound
from engine.audio.spatial import attenuation
from engine.components import Camera, Sound, Transform
from engine.errors import AssetError
from engine.resources import ActiveCamera
from engine.systems.audio import AudioSettings, AudioSystem, play_sound
from engine.systems.transform import TransformSystem
from engine.testing import make_world, tick

RATE = 1000


def tone(seconds: float = 1.0, name: str = "tone") -> SoundSource:
    t = np.arange(int(seconds * RATE)) / RATE
    return SoundSource(0.5 * np.sin(2 * np.pi * 50 * t), RATE, name)


def listening_world(facing_right: tuple[float, ...] = (0, 0, 0, 1)):
    """A world whose camera is at the origin (looking down -z, so +x is its right), with the
    Transform and Audio systems; the audio system's backend is silent."""
    world = make_world()
    camera = world.create_entity(Transform(rotation=facing_right), Camera())
    world.resource(ActiveCamera).entity = camera
    audio = AudioSystem()
    return world, [TransformSystem(), audio], audio


def place(world, position, **options) -> Sound:
    sound = Sound(options.pop("source", None) or tone(), loop=True, **options)
    world.create_entity(Transform(position=position), sound)
    return sound


def test_gain_follows_openal_clamped_inverse_distance():
    world, systems, audio = listening_world()
    near = place(world, (0, 0, -0.5), min_distance=2.0)
    mid = place(world, (0, 0, -10), min_distance=2.0, rolloff=1.0)
    far = place(world, (0, 0, -30), min_distance=2.0, max_distance=20.0)
    tick(world, systems)
    assert near.gain == pytest.approx(1.0)  # inside min_distance: full volume
    assert mid.gain == pytest.approx(2.0 / (2.0 + 8.0))
    assert far.gain == 0.0 and far.pan == 0.0  # past max_distance: culled
    assert len(audio.backend.voices) == 2
    gains = sorted(v.gain for v in audio.backend.voices.values())
    assert gains == pytest.approx([0.2, 1.0])


def test_attenuation_holds_at_max_distance_and_rolloff_steepens_it():
    d = np.array([1.0, 5.0, 50.0])
    gentle = attenuation(d, np.full(3, 1.0), np.full(3, 10.0), np.full(3, 0.5))
    steep = attenuation(d, np.full(3, 1.0), np.full(3, 10.0), np.full(3, 2.0))
    assert gentle[0] == steep[0] == 1.0
    assert (steep[1:] < gentle[1:]).all()
    assert attenuation(np.array([50.0]), 1.0, 10.0, 1.0) == attenuation(
        np.array([10.0]), 1.0, 10.0, 1.0
    )


def test_pan_is_from_the_cameras_right_and_turns_with_it():
    world, systems, _ = listening_world()
    right = place(world, (5, 0, 0))
    left = place(world, (-5, 0, 0))
    ahead = place(world, (0, 0, -5))
    tick(world, systems)
    assert right.pan == pytest.approx(1.0) and left.pan == pytest.approx(-1.0)
    assert ahead.pan == pytest.approx(0.0, abs=1e-6)
    camera = world.resource(ActiveCamera).entity
    half = np.sqrt(0.5)
    world.component(camera, Transform).rotation = (0, half, 0, half)  # 90 degrees left
    tick(world, systems)
    assert ahead.pan == pytest.approx(1.0)  # what was ahead is now on the right
    assert right.pan == pytest.approx(0.0, abs=1e-5)


def test_a_sound_without_position_is_heard_at_its_volume_everywhere():
    world, systems, _ = listening_world()
    wind = Sound(tone(), loop=True, volume=0.4, positional=False)
    world.create_entity(Transform(position=(500, 0, 0)), wind)
    tick(world, systems)
    assert wind.gain == pytest.approx(0.4) and wind.pan == 0.0


def test_loops_wrap_and_others_stop_at_their_end():
    world, systems, audio = listening_world()
    looped = place(world, (0, 0, -1), source=tone(0.25))
    once = Sound(tone(0.25))
    entity = world.create_entity(Transform(position=(0, 0, -1)), once)
    tick(world, systems, dt=0.1, steps=3)
    assert looped.time == pytest.approx(0.05)
    assert once.state == "stopped" and once.gain == 0.0
    assert world.entity_exists(entity)  # not a one-shot: it stays, ready to play again
    assert len(audio.backend.voices) == 1
    once.play()
    tick(world, systems, dt=0.1)
    assert once.time == pytest.approx(0.1) and len(audio.backend.voices) == 2
    assert audio.backend.started == 3  # the replay is a new voice


def test_pitch_speeds_the_clock_and_pause_holds_it():
    world, systems, audio = listening_world()
    sound = place(world, (0, 0, -1), source=tone(10.0), pitch=2.0)
    tick(world, systems, dt=0.1, steps=2)
    assert sound.time == pytest.approx(0.4)
    sound.pause()
    tick(world, systems, dt=0.1, steps=2)
    assert sound.time == pytest.approx(0.4) and sound.gain == 0.0 and not audio.backend.voices
    sound.play()
    tick(world, systems, dt=0.1)
    assert sound.time == pytest.approx(0.6)
    assert audio.backend.started == 2  # a paused voice is let go; it comes back where it was
    sound.stop()
    tick(world, systems, dt=0.1)
    assert sound.time == 0.0 and not audio.backend.voices


def test_the_voice_cap_keeps_the_loudest_then_the_nearest():
    world, systems, audio = listening_world()
    audio.max_voices = 3
    far_loud = place(world, (0, 0, -8), volume=1.0, min_distance=10.0)  # gain 1 at 8 m
    quiet = [place(world, (0, 0, -2 - i), volume=0.1) for i in range(4)]
    nearest = place(world, (0, 0, -0.5), volume=1.0)
    tick(world, systems)
    voiced = {id(s) for s in [far_loud, nearest, *quiet] if s.gain > 0.0}
    assert voiced == {id(far_loud), id(nearest), id(quiet[0])}
    assert len(audio.backend.voices) == 3
    assert all(s.gain == 0.0 for s in quiet[1:])
    assert all(s.time > 0.0 for s in quiet)  # culled voices keep time


def test_one_shots_play_once_and_their_entity_goes():
    world, systems, audio = listening_world()
    entity = play_sound(world, tone(0.15), position=(3, 0, 0), volume=0.5)
    tick(world, systems, dt=0.1)
    sound = world.component(entity, Sound)
    assert sound.gain == pytest.approx(0.5 / 3.0) and sound.pan == pytest.approx(1.0)
    tick(world, systems, dt=0.1)
    assert not world.entity_exists(entity) and not audio.backend.voices
    everywhere = play_sound(world, tone(0.15))
    tick(world, systems, dt=0.1)
    assert world.component(everywhere, Sound).gain == pytest.approx(1.0)


def test_mute_and_master_volume():
    world, systems, audio = listening_world()
    sound = place(world, (0, 0, -1), volume=0.8)
    world.set_resource(AudioSettings(volume=0.5))
    tick(world, systems)
    assert sound.gain == pytest.approx(0.4)
    assert world.resource(AudioSettings).voices[0]["gain"] == pytest.approx(0.4)
    world.resource(AudioSettings).muted = True
    tick(world, systems)
    assert sound.gain == 0.0 and not audio.backend.voices


class BrokenDevice:
    name = "broken"
    closed = False

    def sync(self, voices):
        raise OSError("the device went away")

    def close(self):
        self.closed = True
        raise OSError("and cannot be closed either")


def test_a_failing_device_falls_back_to_silence_with_one_warning(caplog):
    world, systems, audio = listening_world()
    broken = audio.backend = BrokenDevice()
    sound = place(world, (0, 0, -1))
    with caplog.at_level(logging.WARNING, "engine.audio"):
        tick(world, systems, steps=3)
    assert isinstance(audio.backend, SilentBackend) and len(audio.backend.voices) == 1
    assert sound.gain == pytest.approx(1.0)
    assert len([r for r in caplog.records if "went away" in r.getMessage()]) == 1
    assert broken.closed  # asked to stop what it had started


def test_sound_checks_its_fields():
    with pytest.raises(ValueError, match="min_distance"):
        Sound(tone(), min_distance=5.0, max_distance=1.0)
    with pytest.raises(ValueError, match="state"):
        Sound(tone(), state="loud")


def test_the_engine_exports_sound():
    assert ng.Sound is Sound and ng.AudioSystem is AudioSystem and ng.play_sound is play_sound
    assert ng.load_sound is load_sound


# -- load_sound ---------------------------------------------------------------------------------


def write_wav(path: Path, samples: np.ndarray, width: int = 2, rate: int = 8000) -> Path:
    frames = samples if samples.ndim == 2 else samples[:, None]
    scaled = frames * (2 ** (8 * width - 1) - 1)
    if width == 1:
        data = (scaled + 128).astype(np.uint8).tobytes()
    elif width == 3:
        ints = scaled.astype("<i4").tobytes()
        data = b"".join(ints[i : i + 3] for i in range(0, len(ints), 4))
    else:
        data = scaled.astype("<i2" if width == 2 else "<i4").tobytes()
    with wave.open(str(path), "wb") as writer:
        writer.setnchannels(frames.shape[1])
        writer.setsampwidth(width)
        writer.setframerate(rate)
        writer.writeframes(data)
    return path


@pytest.mark.parametrize("width", [1, 2, 3, 4])
def test_wav_of_every_pcm_width_reads_back(tmp_path, width):
    stereo = np.stack([np.linspace(-0.9, 0.9, 200), np.linspace(0.5, -0.5, 200)], axis=1)
    source = load_sound(write_wav(tmp_path / "a.wav", stereo, width), strict=True)
    assert source.rate == 8000 and source.channels == 2 and source.frames == 200
    assert np.allclose(source.samples, stereo, atol=2 / 2 ** (8 * width - 1) + 1e-6)
    assert source.duration == pytest.approx(0.025)


def test_a_truncated_wav_keeps_its_whole_frames(tmp_path):
    path = write_wav(tmp_path / "cut.wav", np.zeros(100))
    path.write_bytes(path.read_bytes()[:-51])
    assert load_sound(path, strict=True).frames == 74  # 200 - 51 bytes: 74 whole frames


def test_a_missing_sound_is_silence_and_a_warning_unless_strict(tmp_path, caplog):
    missing = tmp_path / "gone.wav"
    with caplog.at_level(logging.WARNING, "engine.assets"):
        source = load_sound(missing)
    assert source.frames == 0 and "gone.wav" in caplog.text and "not found" in caplog.text
    with pytest.raises(AssetError, match=r"gone\.wav: sound file not found"):
        load_sound(missing, strict=True)


def test_a_file_that_is_no_sound_names_itself(tmp_path):
    junk = tmp_path / "junk.wav"
    junk.write_bytes(b"not a sound at all")
    with pytest.raises(AssetError, match=r"junk\.wav: not a sound file"):
        load_sound(junk, strict=True)


def test_ogg_vorbis_reads_back_close_to_what_was_written(tmp_path):
    import soundfile

    t = np.arange(22050) / 22050.0
    stereo = np.stack([np.sin(2 * np.pi * 440 * t), 0.5 * np.sin(2 * np.pi * 660 * t)], 1)
    ogg = tmp_path / "tone.ogg"
    soundfile.write(ogg, (0.5 * stereo).astype(np.float32), 22050, format="OGG", subtype="VORBIS")
    sound = load_sound(ogg, strict=True)
    assert sound.rate == 22050 and sound.samples.shape[1] == 2
    assert abs(len(sound.samples) - 22050) < 2048  # Vorbis pads to its blocks
    rms = np.sqrt((sound.samples**2).mean(axis=0))
    np.testing.assert_allclose(rms, [0.5 / np.sqrt(2), 0.25 / np.sqrt(2)], rtol=0.05)


def test_a_broken_ogg_names_itself_and_a_missing_decoder_says_what_to_install(
    tmp_path, monkeypatch
):
    ogg = tmp_path / "birds.ogg"
    ogg.write_bytes(b"OggS" + bytes(60))
    with pytest.raises(AssetError, match=r"birds\.ogg: broken or unsupported Ogg"):
        load_sound(ogg, strict=True)
    monkeypatch.setattr("engine.audio.loader.ogg_decoder_available", lambda: False)
    with pytest.raises(AssetError, match=r"birds\.ogg: Ogg Vorbis cannot be decoded.*soundfile"):
        load_sound(ogg, strict=True)


def test_the_benchmarks_naive_baseline_hears_the_same_gains():
    from engine.bench.audio_ticks import EngineAudio, NaiveAudio

    engine, naive = EngineAudio(60), NaiveAudio(60)
    try:
        for _ in range(3):
            engine.tick()
            naive.tick()
        fast = np.array([s.gain for s in engine.sounds])
        slow = np.array([s["gain"] for s in naive.sounds])
    finally:
        engine.world.close()
    np.testing.assert_allclose(fast, slow, atol=1e-6)
    assert np.count_nonzero(fast) == 32  # the cap held
    pans = np.array([s.pan for s in engine.sounds])
    np.testing.assert_allclose(
        pans[fast > 0], [s["pan"] for s in naive.sounds if s["gain"]], atol=1e-5
    )


@pytest.mark.parametrize(
    "field, value", [("volume", -0.5), ("pitch", 0.0), ("rolloff", float("nan"))]
)
def test_a_sound_with_an_impossible_number_is_refused_by_name(field, value):
    source = SoundSource(np.zeros((8, 1), np.float32), 8000, "tick")
    with pytest.raises(ValueError, match=field):
        Sound(source, **{field: value})
