"""Terrain: a square height grid in the world, and the textures its blend map mixes.

Plain data, no GL. ``heights[i, j]`` is the height of the vertex at world
``(origin[0] + size * j / (n - 1), origin[1] + size * i / (n - 1))``. The blend map stretches
once over the square (image row 0 at the smallest z, like a heightmap): its red, green and blue
choose ``layers[1:]`` and what is left (black) chooses ``layers[0]``, the background. Each layer
tiles at its own scale in world units, so neighbouring terrains continue their textures.

``layers`` takes one to four layers (a TerrainLayer, or an ImageData tiled every 4 m); fewer
than four are padded with the background, so a blend-map channel with no layer of its own
shows the background. Given no layers, a terrain is drawn with the engine's own ground
(:mod:`engine.terrain.ground`: grass, dirt, rock), and given no blend map either, it gets one
painted from its slopes at construction (dirt where the ground tilts, rock where it is steep).
Layers assigned later (``terrain.layers = (...)``) are checked and padded the same way.

Heights are read when the terrain's chunks are first built; after editing them in place, bump
``revision`` (or assign a new array) so the renderer rebuilds them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.assets.mesh import ImageData

LAYER_NAMES = ("background", "red", "green", "blue")
DEFAULT_CHUNK_CELLS = 64
DEFAULT_MAX_LOD = 3


@dataclass(eq=False, slots=True)
class TerrainLayer:
    """One texture of the blend, repeated every ``tile`` world units (white when None)."""

    texture: ImageData | None = None
    tile: float = 4.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.tile) and self.tile > 0):
            raise ValueError(f"terrain layer tile must be positive and finite, got {self.tile}")


def _is_painted(image: ImageData) -> bool:
    from engine.terrain.ground import PAINTED_SOURCE

    return isinstance(image, ImageData) and image.source == PAINTED_SOURCE


def checked_layers(layers: object) -> tuple[TerrainLayer, ...]:
    """``layers`` as the four the renderer draws: one to four TerrainLayers (or ImageData,
    tiled every 4 m), padded with the first; none (an empty sequence or None) gives the
    engine's ground. Anything else is refused with what to pass."""
    if layers is None:
        layers = ()
    if isinstance(layers, (TerrainLayer, ImageData)):
        layers = (layers,)
    try:
        given = list(layers)  # type: ignore[call-overload]
    except TypeError:
        raise TypeError(
            f"terrain layers must be a sequence of 1 to 4 TerrainLayer, got {layers!r}"
        ) from None
    if not given:
        from engine.terrain.ground import ground_layers

        given = list(ground_layers())
    if len(given) > len(LAYER_NAMES):
        raise ValueError(
            f"a terrain takes 1 to {len(LAYER_NAMES)} layers {LAYER_NAMES}, got {len(given)}"
        )
    out = []
    for index, layer in enumerate(given):
        if isinstance(layer, ImageData):
            layer = TerrainLayer(layer)
        elif not isinstance(layer, TerrainLayer):
            raise TypeError(
                f"terrain layer {index} ({LAYER_NAMES[index]}) must be a TerrainLayer or an "
                f"ImageData, got {type(layer).__name__}"
            )
        out.append(layer)
    out += [out[0]] * (len(LAYER_NAMES) - len(out))
    return tuple(out)


@dataclass(eq=False, slots=True)
class Terrain:
    """A height grid spread over a ``size`` x ``size`` square whose corner is ``origin``."""

    heights: np.ndarray
    size: float = 100.0
    origin: tuple[float, float] = (0.0, 0.0)
    blend_map: ImageData | None = None
    layers: tuple[TerrainLayer, ...] = ()  # 1 to 4, padded; none: the engine's ground
    normals: np.ndarray | None = None  # (n, n, 3); derived from the heights when None
    chunk_cells: int = DEFAULT_CHUNK_CELLS
    max_lod: int = DEFAULT_MAX_LOD  # 0 draws every chunk at full detail
    lod_distance: float | None = None  # where LOD 1 starts; None: 64 vertex spacings
    # Beyond this distance the red, green and blue layers are drawn in their average colour
    # (three texture taps fewer a pixel, where mipmaps have nearly averaged them anyway).
    detail_distance: float | None = 50.0
    shine_damper: float = 8.0
    reflectivity: float = 0.03
    revision: int = 0

    def __post_init__(self) -> None:
        heights = np.asarray(self.heights, dtype=np.float32)
        if heights.ndim != 2 or heights.shape[0] != heights.shape[1]:
            raise ValueError(f"terrain heights must be a square 2-D grid, got {heights.shape}")
        if heights.shape[0] < 2:
            raise ValueError(f"terrain heights need at least 2x2 vertices, got {heights.shape}")
        if not np.isfinite(heights).all():
            raise ValueError("terrain heights must all be finite")
        self.heights = heights
        if not (math.isfinite(self.size) and self.size > 0):
            raise ValueError(f"terrain size must be positive and finite, got {self.size}")
        origin = tuple(float(v) for v in self.origin)
        if len(origin) != 2 or not all(math.isfinite(v) for v in origin):
            raise ValueError(f"terrain origin must be finite (x, z), got {self.origin!r}")
        self.origin = origin  # type: ignore[assignment]
        if self.blend_map is not None and not isinstance(self.blend_map, ImageData):
            raise TypeError(
                f"terrain blend_map must be an ImageData (or None), got "
                f"{type(self.blend_map).__name__}"
            )
        if self.blend_map is None:
            from engine.terrain.ground import ground_layers, paint_ground

            if self.layers[:3] == ground_layers():  # given no layers
                self.blend_map = paint_ground(self)
        if int(self.chunk_cells) != self.chunk_cells or self.chunk_cells < 1:
            raise ValueError(f"chunk_cells must be a positive integer, got {self.chunk_cells}")
        if int(self.max_lod) != self.max_lod or not 0 <= self.max_lod <= 6:
            raise ValueError(f"max_lod must be an integer 0..6, got {self.max_lod}")
        if self.lod_distance is not None and not (
            math.isfinite(self.lod_distance) and self.lod_distance > 0
        ):
            raise ValueError(f"lod_distance must be positive and finite, got {self.lod_distance}")
        if self.detail_distance is not None and not self.detail_distance >= 0:
            raise ValueError(f"detail_distance must be >= 0, got {self.detail_distance}")
        if self.normals is not None:
            normals = np.asarray(self.normals, dtype=np.float32)
            if normals.shape != (*heights.shape, 3):
                raise ValueError(f"normals must be {(*heights.shape, 3)}, got {normals.shape}")
            self.normals = normals

    def __setattr__(self, name: str, value: object) -> None:
        if name == "layers":
            value = checked_layers(value)
            painted = getattr(self, "blend_map", None)
            if painted is not None and _is_painted(painted):
                from engine.terrain.ground import ground_layers

                if value[:3] != ground_layers():  # the painting was for the ground's layers
                    object.__setattr__(self, "blend_map", None)
        object.__setattr__(self, name, value)

    @property
    def resolution(self) -> int:
        """Vertices along each side."""
        return int(self.heights.shape[0])

    @property
    def spacing(self) -> float:
        """World distance between neighbouring vertices."""
        return self.size / (self.resolution - 1)

    @property
    def height_range(self) -> tuple[float, float]:
        """Lowest and highest vertex."""
        return float(self.heights.min()), float(self.heights.max())


@dataclass(slots=True)
class OnTerrain:
    """Keeps its entity on the ground: y = ground + ``offset`` (or at least that, ``floor_only``).

    For characters (stand on it) and free-flying cameras (``floor_only``: never below it).
    The App's own ``TerrainFollowSystem`` (one of its default systems, in the ground stage
    after the controllers) does it every fixed step; a fake world in a test needs one ticked
    (``tick(world, TerrainFollowSystem())``). Off every terrain, the height is kept.
    """

    offset: float = 0.0
    floor_only: bool = False
