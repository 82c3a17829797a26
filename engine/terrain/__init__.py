"""Terrain: procedural and heightmap heights, chunked meshes, ground queries and scattering.

The component is :class:`engine.components.terrain.Terrain`; these modules make, query and
dress it. Nothing here touches the GPU.
"""

from engine.terrain.basin import Basin, carve_basin
from engine.terrain.blend import (
    blend_map_image,
    height_field,
    path_distance,
    pixel_centres,
    slope_field,
    smooth_path,
)
from engine.terrain.build import terrain_from_function, terrain_from_heightmap
from engine.terrain.generator import (
    DEFAULT_OCTAVES,
    HeightGenerator,
    cosine_interpolate,
    lattice_noise,
    relief_spread,
    smooth_noise,
)
from engine.terrain.ground import ground_layers, paint_ground
from engine.terrain.queries import (
    blend_weights_at,
    contains,
    ground_height,
    height_at,
    normal_at,
    slope_at,
)
from engine.terrain.scattering import Scatter, ScatterRule, scatter, scatter_entities
from engine.terrain.stitching import stitch

__all__ = [
    "DEFAULT_OCTAVES",
    "Basin",
    "HeightGenerator",
    "Scatter",
    "ScatterRule",
    "blend_map_image",
    "blend_weights_at",
    "carve_basin",
    "contains",
    "cosine_interpolate",
    "ground_height",
    "ground_layers",
    "height_at",
    "height_field",
    "lattice_noise",
    "normal_at",
    "paint_ground",
    "path_distance",
    "pixel_centres",
    "relief_spread",
    "scatter",
    "scatter_entities",
    "slope_at",
    "slope_field",
    "smooth_noise",
    "smooth_path",
    "stitch",
    "terrain_from_function",
    "terrain_from_heightmap",
]
