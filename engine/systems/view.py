"""The view system: the frame's camera, its lights and its fog, which every other section
is seen from (so it runs first of the frame's extraction)."""

from __future__ import annotations

import numpy as np

from engine.components.camera import Camera
from engine.components.transform import Transform
from engine.frame.builder import FrameBuilder
from engine.frame.queue import CameraView
from engine.math.matrices import perspective, view_from_world
from engine.resources import ActiveCamera, Environment, Viewport
from engine.systems.base import ExtractionSystem
from engine.systems.lights import gather_lights
from engine.world import World


class ViewSystem(ExtractionSystem):
    """Writes the view section: ``camera``, ``lights`` and the fog."""

    stage = "view"

    def extract(self, world: World, frame: FrameBuilder) -> None:
        env = world.try_resource(Environment) or Environment()
        frame.write(
            camera=camera_view(world),
            lights=gather_lights(world, env.ambient),
            fog_color=env.fog_color,
            fog_density=env.fog_density,
            fog_gradient=env.fog_gradient,
        )


def camera_view(world: World) -> CameraView:
    """The active camera's matrices; a default camera at the origin when there is none."""
    viewport = world.try_resource(Viewport) or Viewport()
    active = world.try_resource(ActiveCamera)
    entity = active.entity if active else None
    if entity is None:
        found = world.get_components(Transform, Camera)
        entity = found[0][0] if found else None
    if entity is None:
        cam, matrix = Camera(), np.eye(4, dtype=np.float32)
    else:
        t = world.component(entity, Transform)
        cam, matrix = world.component(entity, Camera), t.world_matrix
    return CameraView(
        view=view_from_world(matrix),
        projection=perspective(cam.fov_y, viewport.aspect, cam.near, cam.far),
        position=matrix[:3, 3].astype(np.float32).copy(),
        near=cam.near,
        far=cam.far,
    )
