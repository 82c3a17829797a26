"""The demo's land: procedural hills from the seed, a lake basin near the start, a path, and a
blend map painted from slope, height and the path (grass, dirt, rock, path).

Heights are one function of world (x, z) (:class:`LandHeights`), so the terrain mesh, the
blend map and every placement agree. The basin is left dry: its floor lies below
``Land.lake_level``, where water can be added, and the blend map gives it a muddy bed.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

import engine.terrain as terrain_package
from engine.assets import noise, textures
from engine.assets.cache import cached_arrays, cached_image
from engine.assets.mesh import ImageData
from engine.assets.noise import tileable_fbm
from engine.assets.textures import path_texture
from engine.components.terrain import Terrain, TerrainLayer
from engine.terrain import (
    HeightGenerator,
    blend_map_image,
    carve_basin,
    height_field,
    path_distance,
    pixel_centres,
    slope_field,
    smooth_path,
    terrain_from_function,
)
from game import models

LAND_SIZE = 400.0  # metres along each side, centred on the origin
DEFAULT_RESOLUTION = 257  # vertices along a side: 256 cells of 1.56 m
BLEND_MAP_PIXELS = 512
# Chunks of about 50 m that drop a level of detail from 50 m on: on llvmpipe, where every
# triangle costs, that measured 7 ms a frame less than the engine's defaults (100 m chunks,
# from 100 m on; 118k -> 76k triangles a frame), and the screenshots differ only along the
# far hills' rim.
CHUNK_SIZE = 50.0
LOD_DISTANCE = 50.0
LAKE_CENTRE = (-17.0, -36.0)
LAKE_RADIUS = 15.0
LAKE_DEPTH = 4.2  # of the bowl below the levelled shore (engine.terrain.basin)
SHORE_ABOVE_WATER = 0.7  # the shore is this far above where a water surface would lie
VALLEY_DEPTH = 7.0
VALLEY_RADIUS = 75.0
PATH_POINTS = (
    (4.0, 40.0),
    (1.5, 14.0),
    (0.5, 0.0),
    (-1.0, -14.0),
    (3.0, -30.0),
    (2.0, -48.0),
    (-8.0, -64.0),
    (-30.0, -76.0),
    (-55.0, -90.0),
)
PATH_WIDTH = 1.6  # half width, metres
TILES = (6.0, 5.0, 7.0, 4.0)  # metres per repeat: grass, dirt, rock, path

# Editing the generators invalidates the cached land.
_SOURCES = (
    noise,
    textures,
    terrain_package.generator,
    terrain_package.build,
    terrain_package.basin,
    sys.modules[__name__],
)


@dataclass(frozen=True, slots=True)
class Land:
    """The demo terrain and the numbers scenes place things by."""

    terrain: Terrain
    lake_level: float
    lake_centre: tuple[float, float] = LAKE_CENTRE
    lake_radius: float = LAKE_RADIUS


def _smoothstep(lo: float, hi: float, t: np.ndarray) -> np.ndarray:
    u = np.clip((t - lo) / (hi - lo), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


class LandHeights:
    """The demo land's height function of world (x, z) for one seed.

    Seed-style hills, a broad valley sloping down to the lake, a levelled shore with a bowl
    below the water line, and an irregular ring of higher, steeper hills hiding the edge.
    """

    def __init__(self, seed: int) -> None:
        self.hills = HeightGenerator(seed=seed, amplitude=14.6, scale=3.0)
        self.ridge = HeightGenerator(seed=seed + 1, amplitude=43.8, scale=4.0)
        self.basin = carve_basin(
            self._valley, LAKE_CENTRE, LAKE_RADIUS, LAKE_DEPTH, freeboard=SHORE_ABOVE_WATER
        )
        self.lake_level = self.basin.water_level

    def _valley(self, xs: np.ndarray, zs: np.ndarray) -> np.ndarray:
        """The hills, sloping down to the lake over VALLEY_RADIUS."""
        d = np.hypot(xs[None, :] - LAKE_CENTRE[0], zs[:, None] - LAKE_CENTRE[1])
        return self.hills.grid(xs, zs) - VALLEY_DEPTH * np.exp(-((d / VALLEY_RADIUS) ** 2))

    def __call__(self, xs: np.ndarray, zs: np.ndarray) -> np.ndarray:
        h = self.basin(xs, zs)
        x, z = xs[None, :], zs[:, None]
        rim = (x**4 + z**4) ** 0.25 / (0.5 * LAND_SIZE)
        height = 12.0 + 0.6 * np.abs(self.ridge.grid(xs, zs))
        return h + height * _smoothstep(0.55, 0.95, rim) + 4.0 * _smoothstep(0.3, 0.6, rim)


def blend_map(terrain: Terrain, lake_level: float, seed: int, pixels: int = BLEND_MAP_PIXELS):
    """Red: dirt (the lake bed and bare patches), green: rock on steep ground, blue: the path."""
    slope = slope_field(terrain, pixels)
    height = height_field(terrain, pixels)
    noise = tileable_fbm(pixels, 16, octaves=4, seed=seed + 11)
    patches = tileable_fbm(pixels, 10, octaves=4, seed=seed + 12)
    rock = _smoothstep(24.0, 34.0, slope + 7.0 * noise)
    x, z = pixel_centres(terrain, pixels)
    lake = np.hypot(x - LAKE_CENTRE[0], z - LAKE_CENTRE[1]) / LAKE_RADIUS
    bed = _smoothstep(1.25, 0.95, lake + 0.12 * noise) * _smoothstep(
        lake_level + 1.2, lake_level + 0.4, height
    )
    bare = 0.8 * _smoothstep(0.25, 0.45, patches) + 0.18 * _smoothstep(-0.2, 0.3, noise)
    line = smooth_path(np.array(PATH_POINTS), step=1.0)
    dist = path_distance(terrain, pixels, line, PATH_WIDTH * 2.0)
    path = _smoothstep(PATH_WIDTH * 1.25, PATH_WIDTH * 0.55, dist + 0.5 * noise)
    path *= 1.0 - bed
    red = np.maximum(bed, bare * (1.0 - rock) * (1.0 - path) * (lake > 1.3))
    return blend_map_image(red, rock * (1.0 - bed), path, source=f"<demo blend map {seed}>")


def chunk_cells(resolution: int) -> int:
    """Cells a side of a chunk about CHUNK_SIZE across: a power of two, so every level of
    detail keeps the chunk's rim vertices, from 16 (coarse land) to 128 (a fine one)."""
    spacing = LAND_SIZE / (resolution - 1)
    return int(np.clip(2 ** round(np.log2(CHUNK_SIZE / spacing)), 16, 128))


def build_land(seed: int = 0, resolution: int = DEFAULT_RESOLUTION) -> Land:
    """The demo's terrain for ``seed``: hills, basin, blend map and the four textures."""
    half = LAND_SIZE / 2
    heights = LandHeights(seed)

    def build() -> dict[str, np.ndarray]:
        made = terrain_from_function(
            heights, resolution, LAND_SIZE, (-half, -half), layers=(TerrainLayer(),)
        )
        blend = blend_map(made, heights.lake_level, seed)
        return {"heights": made.heights, "normals": made.normals, "blend": blend.pixels}

    # Heights, normals and blend map are the slow part of a start: cached on disk.
    land = cached_arrays(f"land-{seed}-{resolution}", (seed, resolution), build, _SOURCES)
    path = cached_image(f"path-{seed}", lambda: path_texture(256, seed), _SOURCES)
    terrain = Terrain(
        heights=land["heights"],
        size=LAND_SIZE,
        origin=(-half, -half),
        normals=land["normals"],
        blend_map=ImageData(land["blend"], f"<demo blend map {seed}>"),
        layers=(
            TerrainLayer(models.texture("grass"), TILES[0]),
            TerrainLayer(models.texture("dirt"), TILES[1]),
            TerrainLayer(models.texture("rock"), TILES[2]),
            TerrainLayer(path, TILES[3]),
        ),
        chunk_cells=chunk_cells(resolution),
        lod_distance=LOD_DISTANCE,
    )
    return Land(terrain, heights.lake_level)
