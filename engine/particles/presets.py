"""Ready-made emitters: a campfire's flames, its smoke and sparks, and leaves falling from
a crown. Each function returns a configured Emitter (or, for leaves, one per kind of leaf)
for an entity with a Transform at the effect's source; tune any field afterwards.

Their textures are the procedural atlases of engine.particles.atlases, generated once per
seed (through the asset cache on disk) and shared, so many fires upload one texture.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from engine.assets import noise as noise_module
from engine.assets.cache import cached_image
from engine.assets.mesh import ImageData
from engine.components.particles import Emitter
from engine.particles import atlases as atlases_module
from engine.particles.atlases import FIRE_ATLAS, SMOKE_ATLAS, leaf_cells
from engine.particles.curves import Curve
from engine.particles.state import GRAVITY

_SOURCES = (atlases_module, noise_module)
_TEXTURES: dict[tuple[str, int], ImageData] = {}


def _texture(name: str, seed: int, make: Callable[[], ImageData]) -> ImageData:
    key = (name, seed)
    if key not in _TEXTURES:
        _TEXTURES[key] = cached_image(f"particles-{name}-{seed}", make, _SOURCES)
    return _TEXTURES[key]


def fire_texture(seed: int = 0) -> ImageData:
    """The shared flame atlas for ``seed``."""
    return _texture("fire", seed, lambda: atlases_module.fire_atlas(seed))


def smoke_texture(seed: int = 0) -> ImageData:
    """The shared smoke atlas for ``seed``."""
    return _texture("smoke", seed, lambda: atlases_module.smoke_atlas(seed))


def leaf_textures(seed: int = 0) -> list[ImageData]:
    """The shared leaf images for ``seed``, one per kind (atlases.LEAF_KINDS)."""
    key = ("leaf-cells", seed)
    if key not in _TEXTURES:
        atlas = _texture("leaves", seed, lambda: atlases_module.leaf_atlas(seed))
        for k, cell in enumerate(leaf_cells(atlas)):
            _TEXTURES[(f"leaf-{k}", seed)] = cell
        _TEXTURES[key] = atlas
    return [_TEXTURES[(f"leaf-{k}", seed)] for k in range(len(atlases_module.LEAF_KINDS))]


def spark_texture() -> ImageData:
    """The shared ember glow."""
    return _texture("spark", 0, atlases_module.spark_texture)


def _capacity(rate: float, lifetime: tuple[float, float]) -> int:
    """Enough room for every particle ``rate`` keeps alive, with a margin for bursts."""
    return max(16, math.ceil(rate * lifetime[1] * 1.25) + 8)


# A flame: born white-yellow and fading in fast, orange by mid-life, dark red and gone at
# death (sRGB multipliers on the atlas's own heat colours; additive, so alpha is strength).
FIRE_COLOUR = Curve.keys(
    (0.0, (1.0, 0.95, 0.75, 0.0)),
    (0.1, (1.0, 0.9, 0.66, 0.6)),
    (0.3, (1.0, 0.72, 0.4, 0.72)),
    (0.65, (0.95, 0.42, 0.16, 0.5)),
    (1.0, (0.55, 0.12, 0.04, 0.0)),
)
FIRE_SIZE = Curve.keys((0.0, 0.55), (0.25, 1.0), (0.6, 0.9), (1.0, 0.45))


def fire(seed: int = 0, scale: float = 1.0) -> Emitter:
    """A campfire's flames, about ``scale`` metres across and as high: additive, unlit.

    Tongues leave a small ball fast and upwards, drag slows them to a buoyant drift within a
    few tenths of a second, and each lives 0.6-1.1 s: white-yellow to orange to dark red,
    growing and then shrinking, kept upright (the flame atlas is drawn tip up).
    """
    rate = 55.0 * scale * scale
    lifetime = (0.6, 1.1)
    return Emitter(
        rate=rate,
        lifetime=lifetime,
        speed=(0.9 * scale, 1.6 * scale),
        direction=(0.0, 1.0, 0.0),
        cone=12.0,
        volume="sphere",
        extent=(0.22 * scale, 0.0, 0.0),
        gravity=-0.12 * scale,
        drag=2.2,
        size=(0.45 * scale, 0.7 * scale),
        size_over_life=FIRE_SIZE,
        rotation=(-10.0, 10.0),
        spin=(-15.0, 15.0),
        color_over_life=FIRE_COLOUR,
        texture=fire_texture(seed),
        atlas=FIRE_ATLAS,
        blend="additive",
        lit=False,
        max_particles=_capacity(rate, lifetime),
        seed=seed,
    )


SMOKE_COLOUR = Curve.keys(
    (0.0, (0.7, 0.68, 0.66, 0.0)),
    (0.1, (0.78, 0.77, 0.76, 0.5)),
    (0.45, (0.88, 0.88, 0.88, 0.36)),
    (0.75, (0.92, 0.92, 0.93, 0.16)),
    (1.0, (0.94, 0.94, 0.96, 0.0)),
)
SMOKE_SIZE = Curve.keys((0.0, 0.6), (0.4, 1.8), (1.0, 3.2))


def smoke(seed: int = 0, scale: float = 1.0, drift: tuple[float, float] = (0.25, 0.08)) -> Emitter:
    """Smoke above a fire: grey puffs rising slowly, spreading and drifting, lit by the hour.

    Buoyancy (negative gravity) against drag holds them near 0.5 m/s up; ``drift`` (x, z)
    tilts their start; in a world with a ``Wind`` the puffs take it up (``wind``), so the
    column bends downwind with the trees. Each lives
    3-6 s, growing from about half a metre to nearly three times that, its alpha from 0.5
    to nothing.
    """
    rate = 7.0 * scale
    lifetime = (3.0, 6.0)
    return Emitter(
        rate=rate,
        lifetime=lifetime,
        speed=(0.35 * scale, 0.6 * scale),
        direction=(drift[0], 1.0, drift[1]),
        cone=14.0,
        volume="sphere",
        extent=(0.15 * scale, 0.0, 0.0),
        gravity=-0.03 * scale,
        drag=0.5,
        wind=0.4,
        size=(0.5 * scale, 0.8 * scale),
        size_over_life=SMOKE_SIZE,
        rotation=(0.0, 360.0),
        spin=(-18.0, 18.0),
        color_over_life=SMOKE_COLOUR,
        texture=smoke_texture(seed),
        atlas=SMOKE_ATLAS,
        blend="alpha",
        lit=True,
        max_particles=_capacity(rate, lifetime),
        seed=seed,
    )


SPARK_COLOUR = Curve.keys(
    (0.0, (1.0, 0.9, 0.6, 1.0)),
    (0.5, (1.0, 0.6, 0.2, 0.9)),
    (1.0, (0.8, 0.2, 0.05, 0.0)),
)


def sparks(seed: int = 0, scale: float = 1.0) -> Emitter:
    """Embers flung up out of the flames, fast at first, cooling from yellow to red."""
    rate = 10.0 * scale
    lifetime = (0.8, 1.8)
    return Emitter(
        rate=rate,
        lifetime=lifetime,
        speed=(1.6 * scale, 3.2 * scale),
        direction=(0.0, 1.0, 0.0),
        cone=22.0,
        volume="box",
        extent=(0.15 * scale, 0.05 * scale, 0.15 * scale),
        gravity=-0.05,
        drag=1.2,
        size=(0.03 * scale, 0.06 * scale),
        color_over_life=SPARK_COLOUR,
        texture=spark_texture(),
        blend="additive",
        lit=False,
        max_particles=_capacity(rate, lifetime),
        seed=seed,
    )


LEAF_FADE = Curve.keys(
    (0.0, (1.0, 1.0, 1.0, 0.0)),
    (0.04, (1.0, 1.0, 1.0, 1.0)),
    (0.9, (1.0, 1.0, 1.0, 1.0)),
    (1.0, (1.0, 1.0, 1.0, 0.0)),
)
LEAF_GRAVITY = 0.12  # of g: with LEAF_DRAG, a fall of about 0.6 m/s
LEAF_DRAG = 2.0


def falling_leaves(
    seed: int = 0, area: tuple[float, float] = (1.5, 1.5), height: float = 4.0, rate: float = 4.0
) -> list[Emitter]:
    """Leaves let go from a crown: one emitter per kind of leaf, for entities placed at the
    crown's centre ``height`` metres above the ground.

    Each spawns in a box ``area`` (half x, half z) wide and half a metre deep, drifts out a
    little and falls slowly (light gravity, strong drag: about 0.6 m/s), spinning, carried
    by the world's ``Wind`` where there is one; it lives
    about as long as the fall to the ground takes, fading in its last tenth. Lit and
    alpha-blended, with clean-cut edges. ``rate`` leaves a second in all.
    """
    fall = GRAVITY * LEAF_GRAVITY / LEAF_DRAG
    depth = 0.25
    lifetime = (max(height - depth, 0.5) / fall, (height + depth) / fall)
    textures = leaf_textures(seed)
    each = rate / len(textures)
    return [
        Emitter(
            rate=each,
            lifetime=lifetime,
            speed=(0.1, 0.5),
            direction=(0.0, -1.0, 0.0),
            cone=80.0,
            volume="box",
            extent=(area[0], depth, area[1]),
            gravity=LEAF_GRAVITY,
            drag=LEAF_DRAG,
            wind=1.2,
            size=(0.18, 0.28),
            rotation=(0.0, 360.0),
            spin=(-120.0, 120.0),
            color_over_life=LEAF_FADE,
            texture=texture,
            blend="alpha",
            lit=True,
            max_particles=_capacity(each, lifetime),
            seed=seed * 31 + k,
        )
        for k, texture in enumerate(textures)
    ]
