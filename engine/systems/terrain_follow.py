"""TerrainFollowSystem: entities with OnTerrain kept on the ground under them, each fixed step."""

from __future__ import annotations

import numpy as np

from engine.components.terrain import OnTerrain, Terrain
from engine.components.transform import Transform
from engine.systems.base import System
from engine.terrain.queries import contains, height_at
from engine.world import World


class TerrainFollowSystem(System):
    """Puts entities with OnTerrain on the ground under them (or keeps them above it).

    One of the App's default systems (``engine.simulation.default_simulation``): an OnTerrain
    component works with no set-up, as a Transform does. Runs in the "ground" stage, after
    the game-stage systems that move characters and the camera stage's controllers, and
    before the transforms, so what is rendered stands on the ground whatever order the
    systems were added in. Entities off every terrain keep their height.
    """

    stage = "ground"

    def update(self, world: World, dt: float) -> None:
        followers = world.get_components(Transform, OnTerrain)
        terrains = [t for _, t in world.get_component(Terrain)]
        if not followers or not terrains:
            return
        store = world.transforms
        rows = store.rows_of([entity for entity, _ in followers])
        offsets = np.array([f.offset for _, (_, f) in followers])
        floor_only = np.array([f.floor_only for _, (_, f) in followers])
        pos = store.position[rows].astype(np.float64)
        ground = np.full(len(rows), np.nan)
        for terrain in terrains:
            todo = np.isnan(ground) & contains(terrain, pos[:, 0], pos[:, 2])
            if todo.any():
                ground[todo] = height_at(terrain, pos[todo, 0], pos[todo, 2])
        target = ground + offsets
        lift = ~np.isnan(target) & (~floor_only | (pos[:, 1] < target))
        if lift.any():
            y = store.position[:, 1]
            y[rows[lift]] = target[lift]
