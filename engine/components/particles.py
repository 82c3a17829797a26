"""Emitter: where particles come from and how they look over their lives.

An Emitter on an entity with a Transform spawns at the entity's position (its volume and
direction turn with it); the particles live in world space, so a moving emitter leaves a
trail. The ParticleSystem keeps every particle of an emitter in numpy arrays (``state``);
``ParticleRenderSystem`` hands them to the GPU as one instanced draw.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from engine.assets.mesh import ImageData
from engine.particles.curves import Curve
from engine.particles.state import ParticleState

VOLUMES = ("point", "box", "sphere")
BLENDS = ("alpha", "additive")


def _range(value: tuple[float, float], what: str, low: float = 0.0) -> tuple[float, float]:
    a, b = (float(v) for v in value)
    if not (math.isfinite(a) and math.isfinite(b)) or a > b:
        raise ValueError(f"emitter {what} must be a (low, high) pair, got {value!r}")
    if a < low:
        raise ValueError(f"emitter {what} must not be below {low:g}, got {value!r}")
    return a, b


@dataclass(eq=False, slots=True)
class Emitter:
    """Particle parameters, each drawn at random within its (low, high) range at birth.

    ``rate`` particles a second (fractions carry over between steps) plus ``burst`` at the
    next step (then reset to 0), up to ``max_particles`` alive. Each leaves at a ``speed``
    along ``direction`` within ``cone`` degrees of it, from a point or from inside the
    ``volume`` ("box": half extents ``extent``; "sphere": radius ``extent[0]``). ``gravity``
    scales 9.81 m/s^2 downwards (negative rises, like smoke); ``drag`` (1/s) slows them by
    exp(-drag * dt) a step. ``wind`` (1/s) is how fast a particle takes up the world's
    ``Wind`` across the ground: its horizontal velocity closes on the wind's there by a
    fraction 1 - exp(-wind * dt) a step (0: the wind does not touch it). ``size``
    (metres across) is scaled by ``size_over_life``,
    ``color_over_life`` gives RGBA multipliers (sRGB colour, alpha), ``rotation`` and
    ``spin`` are degrees and degrees a second. ``texture`` is an atlas of ``atlas`` (rows,
    columns) frames played over each life, blending neighbouring frames. ``blend`` is
    "alpha" (sorted back to front) or "additive" (fire, glows); ``lit`` particles take the
    sun and ambient of the hour (smoke is dark at night), unlit ones glow. ``seed`` makes
    runs repeat.
    """

    rate: float = 10.0
    burst: int = 0
    lifetime: tuple[float, float] = (1.0, 2.0)
    speed: tuple[float, float] = (0.5, 1.0)
    direction: tuple[float, float, float] = (0.0, 1.0, 0.0)
    cone: float = 20.0
    volume: str = "point"
    extent: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gravity: float = 0.0
    drag: float = 0.0
    wind: float = 0.0
    size: tuple[float, float] = (0.3, 0.5)
    size_over_life: Curve = field(default_factory=lambda: Curve.constant(1.0))
    rotation: tuple[float, float] = (0.0, 360.0)
    spin: tuple[float, float] = (0.0, 0.0)
    color_over_life: Curve = field(default_factory=lambda: Curve.constant(1.0, 1.0, 1.0, 1.0))
    texture: ImageData | None = None
    atlas: tuple[int, int] = (1, 1)
    blend: str = "alpha"
    lit: bool = True
    max_particles: int = 1000
    emitting: bool = True
    seed: int = 0
    state: ParticleState = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate) and self.rate >= 0.0):
            raise ValueError(f"emitter rate must be >= 0 particles a second, got {self.rate!r}")
        if self.burst < 0:
            raise ValueError(f"emitter burst must be >= 0, got {self.burst!r}")
        if self.max_particles < 0:
            raise ValueError(f"emitter max_particles must be >= 0, got {self.max_particles!r}")
        self.lifetime = _range(self.lifetime, "lifetime")
        if self.lifetime[1] <= 0.0:
            raise ValueError(f"emitter lifetime must be positive, got {self.lifetime!r}")
        self.speed = _range(self.speed, "speed")
        self.size = _range(self.size, "size")
        self.rotation = _range(self.rotation, "rotation", -math.inf)
        self.spin = _range(self.spin, "spin", -math.inf)
        if not 0.0 <= self.cone <= 180.0:
            raise ValueError(f"emitter cone must be 0-180 degrees, got {self.cone!r}")
        if self.volume not in VOLUMES:
            raise ValueError(f"emitter volume must be one of {VOLUMES}, got {self.volume!r}")
        if self.blend not in BLENDS:
            raise ValueError(f"emitter blend must be one of {BLENDS}, got {self.blend!r}")
        if not (math.isfinite(self.wind) and self.wind >= 0.0):
            raise ValueError(f"emitter wind must be >= 0 (1/s), got {self.wind!r}")
        if min(self.extent) < 0.0:
            raise ValueError(f"emitter extent must not be negative, got {self.extent!r}")
        direction = np.asarray(self.direction, dtype=np.float64)
        if direction.shape != (3,) or not np.linalg.norm(direction) > 0.0:
            raise ValueError(f"emitter direction must be a non-zero 3-vector, got {direction!r}")
        if self.size_over_life.channels != 1 or self.color_over_life.channels != 4:
            raise ValueError("size_over_life has 1 channel, color_over_life 4 (RGBA)")
        _check_atlas(self.texture, self.atlas)
        self.state = ParticleState(self.max_particles, self.seed)

    @property
    def frames(self) -> int:
        return self.atlas[0] * self.atlas[1]

    @property
    def count(self) -> int:
        """Particles alive now."""
        return self.state.count


def _check_atlas(texture: ImageData | None, atlas: tuple[int, int]) -> None:
    rows, columns = atlas
    if rows < 1 or columns < 1:
        raise ValueError(f"emitter atlas must be at least (1, 1) rows and columns, got {atlas}")
    if texture is None:
        if (rows, columns) != (1, 1):
            raise ValueError(f"emitter atlas {atlas} needs a texture")
        return
    if not isinstance(texture, ImageData):
        raise TypeError(f"emitter texture must be ImageData (load_image), not {texture!r}")
    if texture.height % rows or texture.width % columns:
        raise ValueError(
            f"emitter atlas {rows}x{columns} does not divide {texture.source}'s "
            f"{texture.width}x{texture.height} pixels"
        )
