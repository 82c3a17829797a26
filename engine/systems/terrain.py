"""The terrain system: which chunks the camera sees (extraction; keeping entities on the ground
is :mod:`engine.systems.terrain_follow`).

Extraction is plain numpy. Chunks are built once per terrain and cached by the TerrainSystem
(:class:`TerrainChunkCache`), rebuilt only when a Terrain is added or removed, or its heights,
normals, revision or layout change; each frame then costs one frustum test over all chunk
boxes and a sort of the visible ones, nearest first.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.components.terrain import Terrain
from engine.deprecation import moved
from engine.frame.builder import FrameBuilder, ViewRequest
from engine.frame.queue import CameraView, Lights, RenderQueue
from engine.frame.terrain import TerrainDraws
from engine.lights import box_lights
from engine.math.frustum import boxes_visible, frustum_planes
from engine.systems.base import ExtractionSystem
from engine.terrain.chunks import TerrainChunk, build_chunks
from engine.world import World

AUTO_LOD_SPACINGS = 64.0  # LOD 1 starts this many vertex spacings from the camera


def _terrain_key(terrain: Terrain) -> tuple:
    normals = terrain.normals
    return (
        id(terrain.heights),
        None if normals is None else id(normals),
        terrain.revision,
        terrain.chunk_cells,
        terrain.max_lod,
        terrain.lod_distance,
        terrain.size,
        tuple(terrain.origin),
    )


@dataclass(slots=True)
class TerrainChunkCache:
    """The chunks of every terrain, and their boxes as arrays for culling."""

    generation: int = -1
    entries: dict[int, tuple[Terrain, tuple, list[TerrainChunk]]] = field(default_factory=dict)
    chunks: list[TerrainChunk] = field(default_factory=list)
    lo: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    hi: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    lod_distance: np.ndarray = field(default_factory=lambda: np.zeros(0))
    max_lod: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))

    def refresh(self, world: World) -> None:
        terrains = [t for _, t in world.get_component(Terrain)]
        generation = world.generation(Terrain)
        if generation == self.generation and all(
            id(t) in self.entries and self.entries[id(t)][1] == _terrain_key(t) for t in terrains
        ):
            return
        fresh = {}
        for terrain in terrains:
            key = _terrain_key(terrain)
            old = self.entries.get(id(terrain))
            if old is not None and old[0] is terrain and old[1] == key:
                fresh[id(terrain)] = old
            else:
                fresh[id(terrain)] = (terrain, key, build_chunks(terrain))
        self.entries = fresh
        self.generation = generation
        self.chunks = [c for _, _, chunks in fresh.values() for c in chunks]
        self.lo = np.array([c.lo for c in self.chunks]).reshape(-1, 3)
        self.hi = np.array([c.hi for c in self.chunks]).reshape(-1, 3)
        self.lod_distance = np.array([lod_distance(c.terrain) for c in self.chunks])
        self.max_lod = np.array([c.terrain.max_lod for c in self.chunks], dtype=np.int64)


def lod_distance(terrain: Terrain) -> float:
    """Distance from the camera where a chunk of ``terrain`` drops to LOD 1 (and doubles on)."""
    if terrain.lod_distance is not None:
        return float(terrain.lod_distance)
    return AUTO_LOD_SPACINGS * terrain.spacing


def choose_lods(distance: np.ndarray, start: np.ndarray, max_lod: np.ndarray) -> np.ndarray:
    """LOD 0 nearer than ``start``, then one level coarser each time the distance doubles."""
    ratio = np.maximum(distance / start, 1e-9)
    lods = np.where(ratio < 1.0, 0, np.floor(np.log2(ratio)).astype(np.int64) + 1)
    return np.minimum(lods, max_lod)


class TerrainSystem(ExtractionSystem):
    """The terrain section: the chunks in the camera's frustum, nearest first, with their
    levels of detail and point lights; and the same for a secondary view that asks."""

    stage = "terrain"

    def __init__(self) -> None:
        self.cache = TerrainChunkCache()

    def extract(self, world: World, frame: FrameBuilder) -> None:
        self.cache.refresh(world)
        frame.write(terrain=self.draws(frame.queue.camera, frame.queue.lights))
        frame.provide_view("terrain", self._view_terrain)

    def _view_terrain(self, view: ViewRequest, main: RenderQueue) -> dict[str, object]:
        return {"terrain": above(self.draws(view.culling, main.lights), view.clip_plane)}

    def draws(self, camera: CameraView, lights: Lights | None = None) -> TerrainDraws:
        """The chunks inside ``camera``'s frustum, nearest first, with the point lights (at
        most MAX_POINT_LIGHTS, nearest first) whose range reaches each."""
        cache = self.cache
        if not cache.chunks:
            return TerrainDraws()
        mask = boxes_visible(frustum_planes(camera.view_projection), cache.lo, cache.hi)
        index = np.flatnonzero(mask)
        eye = np.asarray(camera.position, dtype=np.float64)
        nearest = np.clip(eye, cache.lo[index], cache.hi[index])
        distance = np.sqrt(np.sum((nearest - eye) ** 2, axis=1))
        sort = np.argsort(distance, kind="stable")
        order = index[sort]
        lods = choose_lods(distance[sort], cache.lod_distance[order], cache.max_lod[order])
        return TerrainDraws(
            chunks=[cache.chunks[k] for k in order],
            lods=lods.tolist(),
            distances=distance[sort].tolist(),
            lights=box_lights(cache.lo[order], cache.hi[order], lights),
            live={c.id for c in cache.chunks},
            culled=len(cache.chunks) - len(order),
        )


def above(draws: TerrainDraws, plane: np.ndarray) -> TerrainDraws:
    """Drop chunks wholly on the clipped side of a horizontal ``plane`` (a, b, c, d)."""
    keep = [i for i, chunk in enumerate(draws.chunks) if chunk.hi[1] * plane[1] + plane[3] >= 0]
    if len(keep) == len(draws.chunks):
        return draws
    return TerrainDraws(
        chunks=[draws.chunks[i] for i in keep],
        lods=[draws.lods[i] for i in keep] if draws.lods else draws.lods,
        distances=[draws.distances[i] for i in keep] if draws.distances else draws.distances,
        lights=[draws.lights[i] for i in keep],
        live=draws.live,
        culled=draws.culled + len(draws.chunks) - len(keep),
    )


# Old names, for one release (each warns once).
__getattr__ = moved(
    __name__, {"TerrainFollowSystem": "engine.systems.terrain_follow:TerrainFollowSystem"}
)
