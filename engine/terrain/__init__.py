"""Terrain: procedural and heightmap heights, chunked meshes, ground queries and scattering.

The component is :class:`engine.components.terrain.Terrain`; these modules make, query and
dress it. Nothing here touches the GPU.
"""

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
    smooth_noise,
)
from engine.terrain.queries import (
    blend_weights_at,
    contains,
    ground_height,
    height_at,
    normal_at,
    slope_at,
)
from engine.terrain.scatter import Scatter, ScatterRule, scatter, scatter_entities
from engine.terrain.stitch import stitch

__all__ = [
    "DEFAULT_OCTAVES",
    "HeightGenerator",
    "Scatter",
    "ScatterRule",
    "blend_map_image",
    "blend_weights_at",
    "contains",
    "cosine_interpolate",
    "ground_height",
    "height_at",
    "height_field",
    "lattice_noise",
    "normal_at",
    "path_distance",
    "pixel_centres",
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
