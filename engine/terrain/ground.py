"""The engine's own ground: what a Terrain given no layers is drawn with.

Grass (the background), dirt (red), rock (green) and grass again (blue), from the generated
textures of :mod:`engine.assets.textures`, made once per process. A Terrain given neither
layers nor a blend map gets one painted here from its slopes: grass on the flat, dirt where
the ground tilts, rock on steep faces, with a little noise along the edges, so any height
grid looks like land at once (and scatter rules that avoid "green" keep off its rock).
"""

from __future__ import annotations

import functools

import numpy as np

from engine.assets.mesh import ImageData

# Metres per repeat of grass, dirt, rock (as the demo tiles them).
GROUND_TILES = (6.0, 5.0, 7.0)
# Slopes in degrees where dirt and rock fade in (start, full).
DIRT_SLOPES = (12.0, 24.0)
ROCK_SLOPES = (28.0, 38.0)
MAX_PAINT_PIXELS = 512
# The ``source`` of a blend map painted here: a terrain given layers later drops it.
PAINTED_SOURCE = "<engine ground blend map>"
_TEXTURE_PIXELS = 256


@functools.cache
def ground_textures() -> tuple[ImageData, ImageData, ImageData]:
    """The engine's grass, dirt and rock textures (generated on first use, then shared)."""
    from engine.assets.textures import dirt_texture, grass_texture, rock_texture

    return (
        grass_texture(_TEXTURE_PIXELS),
        dirt_texture(_TEXTURE_PIXELS),
        rock_texture(_TEXTURE_PIXELS),
    )


@functools.cache
def ground_layers() -> tuple:
    """TerrainLayers grass (background), dirt (red) and rock (green), the same objects every
    call (shared by every terrain drawn with them); a Terrain pads blue with the grass."""
    from engine.components.terrain import TerrainLayer

    grass, dirt, rock = ground_textures()
    g, d, r = GROUND_TILES
    return (TerrainLayer(grass, g), TerrainLayer(dirt, d), TerrainLayer(rock, r))


def _smoothstep(lo: float, hi: float, t: np.ndarray) -> np.ndarray:
    u = np.clip((t - lo) / (hi - lo), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def paint_ground(terrain) -> ImageData:
    """A blend map for ``terrain`` from its slopes: red (dirt) where it tilts, green (rock)
    where it is steep; about two pixels a cell, at most MAX_PAINT_PIXELS a side."""
    from engine.assets.noise import tileable_fbm
    from engine.terrain.blend import blend_map_image, slope_field

    pixels = int(np.clip(2 * (terrain.resolution - 1), 16, MAX_PAINT_PIXELS))
    slope = slope_field(terrain, pixels)
    cells = max(2, min(16, pixels // 16))
    wobble = tileable_fbm(pixels, cells, octaves=3, seed=17)  # in [-1, 1]
    rock = _smoothstep(*ROCK_SLOPES, slope + 4.0 * wobble)
    dirt = _smoothstep(*DIRT_SLOPES, slope + 6.0 * wobble) * (1.0 - rock)
    return blend_map_image(dirt, rock, np.zeros_like(rock), source=PAINTED_SOURCE)
