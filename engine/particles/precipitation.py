"""Rain and snow emitters: a box of falling particles for an entity that follows the camera.

The WeatherSystem keeps one entity of each near the active camera and sets their rates
from the weather, so precipitation costs particles only round the viewer, never across the
whole land. Rain is thin streaks falling fast, snow soft flakes drifting down slowly; both
are lit (dark at night) and alpha-blended. The textures are generated once and shared.
"""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import ImageData
from engine.components.particles import Emitter
from engine.particles.curves import Curve

# Where the drops start: anywhere in a column SPAWN_HEIGHT tall from a little under the
# camera (so the air is full of them from the first second, and those born low fall out of
# sight under the ground), SPAWN_HALF_WIDTH each way round it.
SPAWN_HEIGHT = 10.0
SPAWN_BELOW = 2.0
SPAWN_HALF_WIDTH = 11.0
RAIN_SPEED = 11.0  # m/s: drops near their terminal speed
SNOW_SPEED = 1.1
_FADE = Curve.keys(
    (0.0, (1.0, 1.0, 1.0, 0.0)), (0.08, (1.0, 1.0, 1.0, 1.0)), (1.0, (1.0, 1.0, 1.0, 1.0))
)
_TEXTURES: dict[str, ImageData] = {}


def _texture(name: str, alpha: np.ndarray, rgb: tuple[int, int, int]) -> ImageData:
    if name not in _TEXTURES:
        pixels = np.empty((*alpha.shape, 4), dtype=np.uint8)
        pixels[..., :3] = rgb
        pixels[..., 3] = np.clip(alpha * 255.0 + 0.5, 0, 255).astype(np.uint8)
        _TEXTURES[name] = ImageData(pixels, f"<generated {name}>")
    return _TEXTURES[name]


def rain_texture(size: int = 32) -> ImageData:
    """A thin vertical streak, brightest in its middle: a raindrop blurred by its fall."""
    axis = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    across = np.exp(-((axis / 0.07) ** 2))
    along = np.clip(1.0 - axis**2, 0.0, 1.0)
    return _texture("rain", along[:, None] * across[None, :] * 0.55, (200, 210, 225))


def snow_texture(size: int = 16) -> ImageData:
    """A soft round flake."""
    axis = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    r = np.hypot(axis[:, None], axis[None, :])
    return _texture("snow", np.clip(1.0 - r, 0.0, 1.0) ** 1.5, (250, 250, 255))


def _lifetime(speed: float) -> tuple[float, float]:
    """Long enough to fall from the top of the column to its bottom."""
    return (SPAWN_HEIGHT * 0.8 / speed, SPAWN_HEIGHT / speed)


def centre(eye) -> tuple[float, float, float]:
    """Where the emitter's column is centred for a camera at ``eye``."""
    return (float(eye[0]), float(eye[1]) + SPAWN_HEIGHT / 2.0 - SPAWN_BELOW, float(eye[2]))


def rain(max_particles: int, seed: int = 0) -> Emitter:
    """Falling streaks; the WeatherSystem sets ``rate`` (0 to start)."""
    return Emitter(
        rate=0.0,
        lifetime=_lifetime(RAIN_SPEED),
        speed=(RAIN_SPEED * 0.9, RAIN_SPEED * 1.1),
        direction=(0.0, -1.0, 0.0),
        cone=3.0,
        volume="box",
        extent=(SPAWN_HALF_WIDTH, SPAWN_HEIGHT / 2.0, SPAWN_HALF_WIDTH),
        size=(0.28, 0.4),
        rotation=(0.0, 0.0),
        color_over_life=_FADE,
        texture=rain_texture(),
        blend="alpha",
        lit=True,
        max_particles=max_particles,
        seed=seed,
    )


def snow(max_particles: int, seed: int = 0) -> Emitter:
    """Drifting flakes; the WeatherSystem sets ``rate`` (0 to start)."""
    return Emitter(
        rate=0.0,
        lifetime=_lifetime(SNOW_SPEED),
        speed=(SNOW_SPEED * 0.7, SNOW_SPEED * 1.3),
        direction=(0.0, -1.0, 0.0),
        cone=25.0,
        volume="box",
        extent=(SPAWN_HALF_WIDTH, SPAWN_HEIGHT / 2.0, SPAWN_HALF_WIDTH),
        size=(0.08, 0.15),
        spin=(-90.0, 90.0),
        color_over_life=_FADE,
        texture=snow_texture(),
        blend="alpha",
        lit=True,
        max_particles=max_particles,
        seed=seed + 1,
    )


def rate_for(emitter: Emitter, amount: float) -> float:
    """Particles a second that keep ``amount`` (0-1) of the emitter's capacity alive."""
    return max(amount, 0.0) * emitter.max_particles / emitter.lifetime[1]
