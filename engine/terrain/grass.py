"""Grass blades placed on a terrain, a square tile of ground at a time, in numpy.

A tile's blades depend only on the terrain, its Grass, the tile's place and the density:
the same tile comes back the same however often it is made again (its random generator is
seeded by them), so tiles can be dropped as the camera leaves and made when it returns.
Each blade has a random rank in [0, 1); a tile's blades are sorted by it, so thinning the
field with distance is drawing a prefix of them (the CPU) and shrinking the last of that
prefix to nothing (the shader), with no edge where a whole tile appears.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.components.grass import Grass
from engine.components.terrain import LAYER_NAMES, Terrain
from engine.terrain.queries import blend_weights_at, height_at, normal_at

TILE = 8.0  # metres along a tile's side
BLADE_FIELDS = 7  # x, y, z of the root; yaw, height, rank, shade


@dataclass(eq=False, slots=True)
class GrassTile:
    """One tile's blades, (N, BLADE_FIELDS) float32 sorted by rank, and their bounds."""

    blades: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    @property
    def count(self) -> int:
        return len(self.blades)


def make_tile(terrain: Terrain, grass: Grass, tile: tuple[int, int], density: float) -> GrassTile:
    """The blades of ``tile`` (column, row of TILE-metre squares from the terrain's origin)
    at ``density`` blades a square metre where the grass layer is whole; fewer where its
    blend weight is lower or the ground is steeper than ``grass.max_slope``."""
    column, row = tile
    rng = np.random.default_rng([grass.seed, column + 1_000_003, row + 1_000_003])
    candidates = rng.poisson(density * TILE * TILE)
    x0, z0 = terrain.origin[0] + column * TILE, terrain.origin[1] + row * TILE
    x = x0 + rng.random(candidates) * TILE
    z = z0 + rng.random(candidates) * TILE
    weight = blend_weights_at(terrain, x, z)[:, LAYER_NAMES.index(grass.layer)]
    upright = normal_at(terrain, x, z)[:, 1]
    keep = (rng.random(candidates) < weight) & (upright >= math.cos(math.radians(grass.max_slope)))
    x, z = x[keep], z[keep]
    y = np.asarray(height_at(terrain, x, z), dtype=np.float64).reshape(-1)
    n = len(x)
    low, high = grass.height
    blades = np.empty((n, BLADE_FIELDS), np.float32)
    blades[:, 0], blades[:, 1], blades[:, 2] = x, y, z
    blades[:, 3] = rng.random(n) * 2.0 * math.pi
    blades[:, 4] = low + (high - low) * rng.random(n) * weight[keep]
    blades[:, 5] = rng.random(n)
    blades[:, 6] = 0.8 + 0.4 * rng.random(n)
    blades = blades[np.argsort(blades[:, 5], kind="stable")]
    if n == 0:
        return GrassTile(blades, np.array([x0, 0.0, z0]), np.array([x0, 0.0, z0]))
    lo = np.array([x0, float(y.min()), z0])
    hi = np.array([x0 + TILE, float(y.max()) + high, z0 + TILE])
    return GrassTile(blades, lo, hi)


def tiles_within(terrain: Terrain, centre: tuple[float, float], reach: float) -> np.ndarray:
    """(column, row) of every tile over ``terrain`` with a point within ``reach`` of
    ``centre`` (x, z), as an (N, 2) int array."""
    per_side = math.ceil(terrain.size / TILE)
    cx, cz = (centre[0] - terrain.origin[0]) / TILE, (centre[1] - terrain.origin[1]) / TILE
    span = reach / TILE
    columns = np.arange(max(math.floor(cx - span), 0), min(math.ceil(cx + span), per_side))
    rows = np.arange(max(math.floor(cz - span), 0), min(math.ceil(cz + span), per_side))
    grid = np.stack(np.meshgrid(columns, rows, indexing="ij"), axis=-1).reshape(-1, 2)
    gap = tile_gaps(grid, (cx, cz)) * TILE
    return grid[gap <= reach]


def tile_gaps(tiles: np.ndarray, centre_tiles: tuple[float, float]) -> np.ndarray:
    """Each tile's nearest point's distance (in tiles) from ``centre_tiles`` across the
    ground (tile units from the terrain's origin)."""
    tiles = np.asarray(tiles, dtype=np.float64).reshape(-1, 2)
    dx = np.maximum(np.maximum(tiles[:, 0] - centre_tiles[0], centre_tiles[0] - tiles[:, 0] - 1), 0)
    dz = np.maximum(np.maximum(tiles[:, 1] - centre_tiles[1], centre_tiles[1] - tiles[:, 1] - 1), 0)
    return np.hypot(dx, dz)


def kept_fraction(gap: np.ndarray | float, distance: float) -> np.ndarray:
    """Of a tile's blades, the share drawn at ``gap`` metres from the eye: all within
    FULL_SHARE of ``distance``, falling linearly to none at it (the rank each blade is
    compared with in the shader)."""
    start = FULL_SHARE * distance
    return np.clip((distance - np.asarray(gap)) / max(distance - start, 1e-6), 0.0, 1.0)


FULL_SHARE = 0.25  # of the grass distance within which every blade is drawn
