"""The ChaseCameraSystem: third-person cameras that swing in behind their character and keep
out of the ground."""

from __future__ import annotations

import numpy as np

from engine.components.character import CharacterController, ChaseCamera
from engine.components.transform import Transform
from engine.math.matrices import forward_from_yaw_pitch
from engine.resources import Input
from engine.systems.base import System
from engine.systems.camera import CameraSystem
from engine.systems.character import ground_heights
from engine.world import World

SAMPLES = 16  # points tested for ground along the line from the target to the camera
WALKING = 0.05  # m/s: a target slower than this is standing, and the camera waits


class ChaseCameraSystem(System):
    """Places every ChaseCamera (see :class:`engine.components.ChaseCamera`): the mouse
    turns and zooms it as an orbit; while the target walks, its yaw closes on the one
    behind the target's CharacterController; then it is pulled in front of any ground
    between it and the target, and lifted to ``clearance`` above the ground under it."""

    stage = "camera"

    def update(self, world: World, dt: float) -> None:
        inp = world.try_resource(Input) or Input()
        for _, (t, chase) in world.get_components(Transform, ChaseCamera):
            walker = (
                world.try_component(chase.target, CharacterController) if chase.target else None
            )
            if walker is not None and chase.start_behind and not chase.placed:
                chase.yaw = (walker.yaw + 180.0) % 360.0
            elif walker is not None and walker.speed > WALKING:
                behind = walker.yaw + 180.0
                gap = (behind - chase.yaw + 180.0) % 360.0 - 180.0
                chase.yaw += gap * min(1.0, chase.swing_rate * dt)
            chase.placed = chase.placed or walker is not None
            CameraSystem.orbit(world, t, chase, inp)
            self._clear_ground(world, t, chase)

    @staticmethod
    def _clear_ground(world: World, t: Transform, chase: ChaseCamera) -> None:
        camera = t.position.astype(np.float64)
        target = camera + forward_from_yaw_pitch(chase.yaw, -chase.pitch) * chase.distance
        share = np.linspace(1.0 / SAMPLES, 1.0, SAMPLES)
        points = target + (camera - target) * share[:, None]
        ground = ground_heights(world, points[:, 0], points[:, 2])
        under = np.flatnonzero(points[:, 1] < ground + chase.clearance)
        if len(under):  # the first sample in the ground: the camera stops short of it
            reach = share[under[0] - 1] if under[0] else 0.0
            camera = target + (camera - target) * reach
        floor = ground_heights(world, camera[:1], camera[2:])[0]
        if not np.isnan(floor):
            camera[1] = max(camera[1], floor + chase.clearance)
        t.position = camera
