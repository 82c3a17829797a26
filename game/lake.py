"""The demo's lake: a water tile filling the terrain's basin, and a view across it.

The basin's shore rises a little above the lake level and the land beyond it falls again,
so the tile is sized to the waterline (where the bowl crosses the level) plus a margin that
stays on the shore; the depth test hides the parts over dry ground.
"""

from __future__ import annotations

import math

from engine.app import App
from engine.components import FreeFlyController, Transform
from engine.components.terrain import Terrain
from engine.components.water import WaterSurface
from engine.terrain import height_at
from engine.terrain.basin import WATER_REACH

# Half the tile's side as a share of the basin's radius, as the engine sizes a basin's water:
# the tile's corners (at sqrt(2) times that) stay on the shore, above the water.
TILE_REACH = WATER_REACH
LAKE_TINT = (0.09, 0.24, 0.25)


def add_lake(app: App, centre: tuple[float, float], radius: float, level: float) -> int:
    """A WaterSurface at ``level`` over the basin of ``radius`` at ``centre``; its entity."""
    water = WaterSurface(
        size=2.0 * TILE_REACH * radius,
        height=level,
        centre=centre,
        tint=LAKE_TINT,
        texture_tile=7.0,
    )
    return app.world.create_entity(water)


def lake_view(app: App, seed: int = 0) -> int:
    """The demo scene with the camera on the basin's rim looking across the lake (for
    screenshots and ``python -m engine.bench scene --scene game.lake:lake_view``)."""
    from game.scene import build_scene

    camera = build_scene(app, seed=seed)
    terrain = app.world.get_component(Terrain)[0][1]
    water = app.world.get_component(WaterSurface)[0][1]
    radius = water.size / (2.0 * TILE_REACH)
    x, z = water.centre[0] + 0.15 * radius, water.centre[1] + 0.95 * radius
    t = app.world.component(camera, Transform)
    t.position = (x, float(height_at(terrain, x, z)) + 1.8, z)
    controller = app.world.component(camera, FreeFlyController)
    controller.yaw = math.degrees(math.atan2(0.15, 0.95)) + 4.0
    controller.pitch = -9.0
    return camera
