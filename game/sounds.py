"""The demo's sounds, synthesised here in numpy: birdsong, crickets, wind, a crackling fire,
water lapping and footsteps. Nothing is recorded or copied.

The loops are made periodic (noise shaped in the frequency domain, events placed round the
loop's end), so they repeat without a click. All are mono at RATE, generated at first use and
kept in the asset cache as 16-bit samples (about 1.4 MB in all), so a warm start reads them
back in a few milliseconds.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

import numpy as np

from engine.assets.cache import cached_arrays
from engine.audio.source import SoundSource

RATE = 22050
FOOTSTEP_VARIANTS = 3
_SOURCES = (sys.modules[__name__],)


def _shaped_noise(rng: np.random.Generator, frames: int, gain: Callable) -> np.ndarray:
    """White noise whose spectrum is scaled by ``gain(frequency_hz)``: periodic in
    ``frames``, so it loops seamlessly; normalised to unit peak."""
    spectrum = np.fft.rfft(rng.standard_normal(frames))
    freqs = np.fft.rfftfreq(frames, 1.0 / RATE)
    out = np.fft.irfft(spectrum * gain(freqs), frames)
    return out / max(np.abs(out).max(), 1e-9)


def _band(low: float, high: float) -> Callable:
    """A soft band-pass from ``low`` to ``high`` Hz."""
    return lambda f: 1.0 / (1.0 + (low / np.maximum(f, 1.0)) ** 2) / (1.0 + (f / high) ** 2)


def _add_at(loop: np.ndarray, start: int, sound: np.ndarray) -> None:
    """Mix ``sound`` into ``loop`` from ``start``, wrapping round its end."""
    index = (start + np.arange(len(sound))) % len(loop)
    np.add.at(loop, index, sound)


def _window(frames: int, attack: float = 0.3) -> np.ndarray:
    """A smooth rise over ``attack`` of the length and a fall over the rest."""
    t = np.linspace(0.0, 1.0, frames)
    rise = np.clip(t / attack, 0.0, 1.0)
    fall = np.clip((1.0 - t) / (1.0 - attack), 0.0, 1.0)
    return np.sin(0.5 * np.pi * rise) ** 2 * np.sin(0.5 * np.pi * fall) ** 2


def _sweep(f0: float, f1: float, seconds: float, wobble: float = 0.0) -> np.ndarray:
    """A sine gliding from ``f0`` to ``f1`` Hz, with a fast vibrato of ``wobble`` Hz."""
    t = np.arange(int(seconds * RATE)) / RATE
    freq = np.linspace(f0, f1, len(t)) + wobble * np.sin(2 * np.pi * 38.0 * t)
    phase = 2 * np.pi * np.cumsum(freq) / RATE
    return np.sin(phase) + 0.18 * np.sin(2 * phase)


def birdsong(rng: np.random.Generator, seconds: float = 7.0) -> np.ndarray:
    """Phrases of quick chirps from a few birds near and far, and a two-note whistle."""
    loop = np.zeros(int(seconds * RATE))
    for _ in range(9):
        start, level = rng.uniform(0, seconds), rng.uniform(0.25, 1.0)
        base = rng.uniform(2600, 4600)
        for note in range(int(rng.integers(2, 6))):
            length = rng.uniform(0.04, 0.12)
            top = base * rng.uniform(1.05, 1.35)
            chirp = _sweep(top, base * rng.uniform(0.8, 1.0), length, wobble=rng.uniform(0, 180))
            at = start + note * (length + rng.uniform(0.02, 0.06))
            _add_at(loop, int(at * RATE), level * chirp * _window(len(chirp), 0.2))
    for _ in range(2):
        start, pitch = rng.uniform(0, seconds), rng.uniform(2500, 3200)
        for k, ratio in enumerate((1.0, 0.8)):
            note = _sweep(pitch * ratio, pitch * ratio * 0.97, 0.28)
            _add_at(loop, int((start + 0.34 * k) * RATE), 0.5 * note * _window(len(note), 0.15))
    return loop


def crickets(rng: np.random.Generator, seconds: float = 4.0) -> np.ndarray:
    """Two crickets chirping in pulses of three, and a faint chorus further off."""
    frames = int(seconds * RATE)
    loop = 0.04 * _shaped_noise(rng, frames, _band(3500, 5500))
    t = np.arange(int(0.016 * RATE)) / RATE
    for carrier, period, level in ((4700.0, 0.52, 1.0), (4300.0, 0.67, 0.6)):
        pulse = np.sin(2 * np.pi * carrier * t) * np.sin(np.pi * t / t[-1]) ** 2
        chirps = round(seconds / period)
        for c in range(chirps):
            start = c * seconds / chirps + rng.uniform(-0.02, 0.02)
            for p in range(3):
                _add_at(loop, int((start + 0.03 * p) * RATE), level * pulse)
    return loop


def wind(rng: np.random.Generator, seconds: float = 8.0) -> np.ndarray:
    """Low rushing noise swelling and easing twice a loop, a whistle of higher air in it."""
    frames = int(seconds * RATE)
    rush = _band(150, 700)
    body = _shaped_noise(rng, frames, lambda f: rush(f) / np.sqrt(1.0 + f / 100.0))
    air = _shaped_noise(rng, frames, _band(900, 2200))
    t = np.arange(frames) / frames
    swell = 0.65 + 0.25 * np.sin(2 * np.pi * 2 * t) + 0.1 * np.sin(2 * np.pi * 5 * t + 1.0)
    return body * swell + 0.12 * air * swell**2


def fire(rng: np.random.Generator, seconds: float = 5.0) -> np.ndarray:
    """A soft roar under many small crackles and a few louder pops."""
    frames = int(seconds * RATE)
    loop = 0.22 * _shaped_noise(rng, frames, lambda f: 1.0 / (1.0 + (f / 250.0) ** 2))
    hiss = _shaped_noise(rng, frames, _band(2000, 7000))
    for _ in range(int(28 * seconds)):
        length = int(rng.uniform(0.002, 0.009) * RATE)
        start = int(rng.integers(0, frames))
        decay = np.exp(-np.arange(length) / (0.25 * length))
        level = min(rng.pareto(2.5) * 0.25 + 0.1, 1.0)
        _add_at(loop, start, level * hiss[start : start + length] * decay[: len(hiss[start:])])
    for _ in range(int(2 * seconds)):
        t = np.arange(int(0.05 * RATE)) / RATE
        pop = np.sin(2 * np.pi * rng.uniform(400, 1200) * t) * np.exp(-t / 0.008)
        _add_at(loop, int(rng.integers(0, frames)), rng.uniform(0.4, 0.9) * pop)
    return loop


def water(rng: np.random.Generator, seconds: float = 6.0) -> np.ndarray:
    """Small waves lapping at the shore: swells of filtered noise, and a trickle between."""
    frames = int(seconds * RATE)
    wash = _shaped_noise(rng, frames, _band(180, 1400))
    envelope = np.zeros(frames)
    lap = np.arange(int(1.1 * RATE)) / RATE
    shape = (1.0 - np.exp(-lap / 0.12)) * np.exp(-lap / 0.35)
    at = 0.0
    while at < seconds - 0.2:
        _add_at(envelope, int(at * RATE), rng.uniform(0.6, 1.0) * shape / shape.max())
        at += rng.uniform(1.1, 1.8)
    trickle = _shaped_noise(rng, frames, _band(1500, 4000))
    return wash * (0.15 + envelope) + 0.05 * trickle


def footstep(rng: np.random.Generator) -> np.ndarray:
    """A boot on a forest path: a dull thud and the crunch of litter under it."""
    frames = int(0.24 * RATE)
    t = np.arange(frames) / RATE
    thud = np.sin(2 * np.pi * rng.uniform(70, 110) * t) * np.exp(-t / 0.03)
    crunch = _shaped_noise(rng, frames, _band(700, 3500))
    grains = (rng.random(frames) < 0.25) * 0.7 + 0.3
    crunch *= grains * np.exp(-t / rng.uniform(0.045, 0.07)) * (1.0 - np.exp(-t / 0.004))
    return 0.8 * thud + 0.6 * crunch


LOOPS: dict[str, Callable[[np.random.Generator], np.ndarray]] = {
    "birds": birdsong,
    "crickets": crickets,
    "wind": wind,
    "fire": fire,
    "water": water,
}


def _pcm(samples: np.ndarray) -> np.ndarray:
    peak = max(float(np.abs(samples).max()), 1e-9)
    return np.round(samples * (0.89 / peak) * 32767).astype(np.int16)


def _build(seed: int) -> dict[str, np.ndarray]:
    arrays = {name: _pcm(make(np.random.default_rng([seed, i]))) for i, (name, make) in
              enumerate(LOOPS.items())}  # fmt: skip
    for v in range(FOOTSTEP_VARIANTS):
        arrays[f"footstep{v}"] = _pcm(footstep(np.random.default_rng([seed, 100 + v])))
    return arrays


def _valid(arrays: dict[str, np.ndarray]) -> bool:
    names = [*LOOPS, *(f"footstep{v}" for v in range(FOOTSTEP_VARIANTS))]
    return all(n in arrays and arrays[n].dtype == np.int16 and arrays[n].ndim == 1 for n in names)


def demo_sounds(seed: int = 0) -> dict[str, SoundSource]:
    """Every sound of the demo by name (LOOPS' names, "footstep0"...), through the cache."""
    arrays = cached_arrays(f"sounds-{seed}", (seed, RATE), lambda: _build(seed), _SOURCES, _valid)
    return {
        name: SoundSource(pcm.astype(np.float32) / 32767.0, RATE, f"<demo {name}>")
        for name, pcm in arrays.items()
    }
