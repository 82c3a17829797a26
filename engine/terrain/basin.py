"""Lake basins carved into a height function, and the water that fills them.

A basin is a round bowl at ``centre`` (world x, z): inside ``radius`` the ground falls along
half a cosine to ``depth`` metres below a levelled shore at its middle; from ``radius`` out to
``radius * (1 + shore_width)`` the land eases from that shore level back to the heights it
was carved into. The shore's level is the carved function's height at the centre, so a basin
sits where it is put whatever the land there. The water lies ``freeboard`` metres below the
shore (a sixth of the depth unless given), so the shore is dry all round.

::

    hills = HeightGenerator(seed=7, amplitude=10.0, scale=2.0)
    lake = carve_basin(hills.grid, centre=(20.0, -30.0), radius=15.0, depth=4.0)
    land = terrain_from_function(lake, 129, 160.0, origin=(-80.0, -80.0))
    world.create_entity(land)
    world.create_entity(lake.water_surface(tint=(0.1, 0.25, 0.25)))

A basin is itself a height function, so basins compose: ``carve_basin(lake, ...)`` adds a
second one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.components.water import WaterSurface
from engine.terrain.build import GridFunction

# Half the water tile's side as a share of the radius: the tile's corners (sqrt(2) times that
# from the centre) stay on the levelled shore, above the water, and the depth test hides the
# tile wherever the ground is higher than the water.
WATER_REACH = 0.82


def _smoothstep(lo: float, hi: float, t: np.ndarray) -> np.ndarray:
    u = np.clip((t - lo) / (hi - lo), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


@dataclass(frozen=True, slots=True)
class Basin:
    """A height function (``basin(xs, zs)``, like :meth:`HeightGenerator.grid`) that is
    ``source`` with a lake bed carved at ``centre``; made by :func:`carve_basin`.

    ``shore`` is the levelled shore's height, ``water_level`` the height its water lies at.
    """

    source: GridFunction
    centre: tuple[float, float]
    radius: float
    depth: float
    shore_width: float
    shore: float
    water_level: float

    def __call__(self, xs: np.ndarray, zs: np.ndarray) -> np.ndarray:
        """Heights on the grid of ``xs`` by ``zs`` as (len(zs), len(xs)), carved."""
        xs, zs = np.asarray(xs, np.float64).reshape(-1), np.asarray(zs, np.float64).reshape(-1)
        h = np.asarray(self.source(xs, zs), dtype=np.float64)
        d = np.hypot(xs[None, :] - self.centre[0], zs[:, None] - self.centre[1])
        levelled = 1.0 - _smoothstep(self.radius, self.radius * (1.0 + self.shore_width), d)
        h = h + (self.shore - h) * levelled
        bowl = 0.5 * (1.0 + np.cos(np.pi * np.minimum(d / self.radius, 1.0)))
        return h - self.depth * bowl

    def water_surface(self, **fields: object) -> WaterSurface:
        """A WaterSurface at ``water_level`` over the basin, sized to it; ``fields`` go to
        WaterSurface (tint, texture_tile, wave_speed...)."""
        return WaterSurface(
            size=2.0 * WATER_REACH * self.radius,
            height=self.water_level,
            centre=self.centre,
            **fields,  # type: ignore[arg-type]
        )


def carve_basin(
    heights: GridFunction,
    centre: tuple[float, float],
    radius: float,
    depth: float,
    shore_width: float = 1.4,
    freeboard: float | None = None,
) -> Basin:
    """``heights`` (a height function of xs, zs) with a lake basin at ``centre`` (world x, z):
    a bowl ``radius`` metres across its rim and ``depth`` metres deep below a levelled shore,
    which eases back into the land over ``shore_width`` radii beyond the rim. The water lies
    ``freeboard`` metres below the shore (``depth / 6`` when None)."""
    cx, cz = (float(v) for v in centre)
    if not (math.isfinite(cx) and math.isfinite(cz)):
        raise ValueError(f"basin centre must be finite (x, z), got {centre!r}")
    for name, value in (("radius", radius), ("depth", depth), ("shore_width", shore_width)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"basin {name} must be positive and finite, got {value}")
    freeboard = depth / 6.0 if freeboard is None else float(freeboard)
    if not 0.0 <= freeboard < depth:
        raise ValueError(f"basin freeboard must lie in [0, depth {depth}), got {freeboard}")
    shore = float(np.asarray(heights(np.array([cx]), np.array([cz])), np.float64).reshape(-1)[0])
    if not math.isfinite(shore):
        raise ValueError(f"the height function gives {shore} at the basin's centre")
    return Basin(
        heights,
        (cx, cz),
        float(radius),
        float(depth),
        float(shore_width),
        shore,
        shore - freeboard,
    )
