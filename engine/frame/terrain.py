"""The terrain's part of the render queue: which chunks to draw, at which level of detail, lit
by which point lights. Plain data the terrain extraction writes; the chunks themselves (vertex
data cut from a Terrain, :class:`engine.terrain.chunks.TerrainChunk`) are built and cached by
the terrain package, and this module imports none of it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from engine.terrain.chunks import TerrainChunk


@dataclass(slots=True)
class TerrainDraws:
    """The frame's terrain: visible chunks front to back, and the ids of every live chunk.

    ``lods[k]`` is chunk k's level of detail, ``distances[k]`` how far its box is from the
    camera, and ``lights[k]`` indexes the point lights (in ``RenderQueue.lights``) that
    reach it.
    """

    chunks: list[TerrainChunk] = field(default_factory=list)
    lods: list[int] = field(default_factory=list)
    distances: list[float] = field(default_factory=list)
    lights: list[np.ndarray] = field(default_factory=list)
    live: set[int] = field(default_factory=set)
    culled: int = 0

    def lod(self, index: int) -> int:
        """Chunk ``index``'s level of detail (0 when none was chosen)."""
        return self.lods[index] if index < len(self.lods) else 0

    def distance(self, index: int) -> float:
        """How far chunk ``index`` is from the camera (0 when not measured)."""
        return self.distances[index] if index < len(self.distances) else 0.0

    @property
    def triangles(self) -> int:
        return sum(c.triangle_count(self.lod(k)) for k, c in enumerate(self.chunks))

    def edge_skirts(self) -> list[tuple[float, float, float, float]]:
        """Per chunk, how far its skirt hangs along each edge: first column, last column, first
        row, last row. Nothing where the chunk across is drawn at the same level of detail:
        their rims are then the same vertices, with no gap to hide, and on a CPU rasteriser
        a skirt's pixels cost as much as the ground's. The full skirt where the level differs,
        or the chunk across is not drawn (culled, or another terrain's)."""
        lod_at, lod_before_x, lod_before_z = {}, {}, {}
        for k, chunk in enumerate(self.chunks):
            (x, z), (cx, cz), owner = chunk.first, chunk.cells, id(chunk.terrain)
            lod_at[owner, x, z] = lod_before_x[owner, x + cx, z] = self.lod(k)
            lod_before_z[owner, x, z + cz] = self.lod(k)
        skirts = []
        for k, chunk in enumerate(self.chunks):
            (x, z), (cx, cz), owner = chunk.first, chunk.cells, id(chunk.terrain)
            across = (
                lod_before_x.get((owner, x, z)),
                lod_at.get((owner, x + cx, z)),
                lod_before_z.get((owner, x, z)),
                lod_at.get((owner, x, z + cz)),
            )
            lod = self.lod(k)
            left, right, near, far = (0.0 if a == lod else chunk.skirt for a in across)
            skirts.append((left, right, near, far))
        return skirts

    def select(self, keep: list[int]) -> TerrainDraws:
        """The same frame with only chunks ``keep`` (indices, in order) left to draw."""
        return TerrainDraws(
            chunks=[self.chunks[k] for k in keep],
            lods=[self.lod(k) for k in keep],
            distances=[self.distance(k) for k in keep],
            lights=[self.lights[k] for k in keep] if self.lights else [],
            live=self.live,
            culled=self.culled + len(self.chunks) - len(keep),
        )
