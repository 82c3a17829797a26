"""The grass system: which tiles of grass blades the camera sees, and how many of each.

Tiles are made (``engine.terrain.grass.make_tile``) as the camera comes within the grass
distance of them, at most MAX_NEW_TILES a frame, nearest first (a jump across the map
fills in over a few frames rather than stalling one), kept while they stay within reach
and dropped past it. Each frame then costs a frustum test of the tiles' boxes and a share
of each tile's blades by its distance: no Python per blade.
"""

from __future__ import annotations

import math

import numpy as np

from engine.components.character import CharacterController
from engine.components.grass import Grass
from engine.components.terrain import Terrain
from engine.components.transform import Transform
from engine.frame.builder import FrameBuilder
from engine.frame.grass import GrassField, GrassFrame, GrassTileDraw
from engine.math.frustum import boxes_visible, frustum_planes
from engine.quality import QualitySettings
from engine.systems.base import ExtractionSystem
from engine.terrain.grass import (
    FULL_SHARE,
    TILE,
    GrassTile,
    kept_fraction,
    make_tile,
    tile_gaps,
    tiles_within,
)
from engine.world import World

MAX_NEW_TILES = 12  # tiles made a frame at most
PUSH_REACH = 2.5  # of a character's radius, how far round it blades bend away
MAX_PUSHERS = 4


class GrassSystem(ExtractionSystem):
    """Writes the ``grass`` section from every entity with a Terrain and a Grass, at the
    quality settings' ``grass_density`` and ``grass_distance`` (either 0: no grass)."""

    stage = "grass"

    def __init__(self) -> None:
        self._tiles: dict[tuple, GrassTile] = {}
        self._new_tiles = 0  # tiles still to be made this frame

    def extract(self, world: World, frame: FrameBuilder) -> None:
        quality = world.try_resource(QualitySettings) or QualitySettings()
        density, distance = quality.grass_density, quality.grass_distance
        fields = []
        if density > 0.0 and distance > 0.0:
            camera = frame.queue.camera
            planes = frustum_planes(camera.view_projection)
            eye = camera.position
            wanted: set[tuple] = set()
            self._new_tiles = MAX_NEW_TILES
            for _, (terrain, grass) in world.get_components(Terrain, Grass):
                tiles = self._field(terrain, grass, density, distance, eye, planes, wanted)
                fields.append(
                    GrassField(tiles, grass.width, grass.sway, grass.base_color, grass.tip_color)
                )
            self._tiles = {key: tile for key, tile in self._tiles.items() if key in wanted}
        if not fields:
            self._tiles.clear()
            frame.write(grass=None)
            return
        frame.write(grass=GrassFrame(fields, distance, FULL_SHARE * distance, pushers(world, eye)))

    def _field(
        self,
        terrain: Terrain,
        grass: Grass,
        density: float,
        distance: float,
        eye: np.ndarray,
        planes: np.ndarray,
        wanted: set[tuple],
    ) -> list[GrassTileDraw]:
        """The draws of one terrain's tiles in view; makes the nearest missing ones."""
        centre = (float(eye[0]), float(eye[2]))
        near = tiles_within(terrain, centre, distance)
        if len(near) == 0:
            return []
        eye_tiles = ((centre[0] - terrain.origin[0]) / TILE, (centre[1] - terrain.origin[1]) / TILE)
        gaps = tile_gaps(near, eye_tiles) * TILE
        order = np.argsort(gaps, kind="stable")
        base = (id(terrain), id(terrain.heights), terrain.revision, id(grass), density)
        held: list[tuple[int, tuple, GrassTile]] = []
        for index in order.tolist():
            column, row = (int(v) for v in near[index])
            key = (*base, column, row)
            wanted.add(key)
            tile = self._tiles.get(key)
            if tile is None:
                if self._new_tiles <= 0:
                    continue
                self._new_tiles -= 1
                tile = self._tiles[key] = make_tile(terrain, grass, (column, row), density)
            if tile.count:
                held.append((index, key, tile))
        if not held:
            return []
        # One frustum test and one share for every held tile, not a numpy call a tile.
        seen = boxes_visible(
            planes, np.array([t.lo for _, _, t in held]), np.array([t.hi for _, _, t in held])
        )
        shares = kept_fraction(gaps[[i for i, _, _ in held]], distance).tolist()
        draws = []
        for (_, key, tile), visible, share in zip(held, seen.tolist(), shares, strict=True):
            count = math.ceil(share * tile.count)
            if visible and count > 0:
                draws.append(GrassTileDraw(key, tile.blades, min(count, tile.count)))
        return draws


def pushers(world: World, eye: np.ndarray) -> np.ndarray:
    """Rows (x, y, z, reach) of the characters nearest the eye, MAX_PUSHERS at most; unused
    rows have reach 0."""
    rows = np.zeros((MAX_PUSHERS, 4), np.float32)
    found = [
        (*world.component(entity, Transform).world_matrix[:3, 3], body.radius * PUSH_REACH)
        for entity, body in world.get_component(CharacterController)
        if world.has_component(entity, Transform)
    ]
    if found:
        found.sort(key=lambda r: (r[0] - eye[0]) ** 2 + (r[2] - eye[2]) ** 2)
        chosen = np.array(found[:MAX_PUSHERS], np.float32)
        rows[: len(chosen)] = chosen
    return rows
