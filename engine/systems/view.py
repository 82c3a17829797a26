"""The view system: the frame's camera, its lights, its fog and the quality knobs the passes
read, which every other section is seen from (so it runs first of the frame's extraction)."""

from __future__ import annotations

import logging

import numpy as np

from engine.components.camera import Camera
from engine.components.transform import Transform
from engine.frame.builder import FrameBuilder
from engine.frame.detail import DetailSettings
from engine.frame.queue import CameraView
from engine.math.matrices import perspective, view_from_world
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Environment, Viewport
from engine.systems.base import ExtractionSystem
from engine.systems.lights import gather_lights
from engine.world import World

log = logging.getLogger("engine")


class ViewSystem(ExtractionSystem):
    """Writes the view section: ``camera``, ``lights``, the fog and ``detail`` (from the
    world's QualitySettings, read each frame).

    With no camera to draw from it warns once (and again each time a camera is lost after
    one was found), rather than drawing a silent fog-coloured frame.
    """

    stage = "view"

    def __init__(self) -> None:
        self._warned = False

    def extract(self, world: World, frame: FrameBuilder) -> None:
        env = world.try_resource(Environment) or Environment()
        entity, problem = active_camera(world)
        if problem is None:
            self._warned = False
        elif not self._warned:
            self._warned = True
            log.warning("%s", problem)
        frame.write(
            camera=camera_view(world, entity),
            lights=gather_lights(world, env.ambient),
            fog_color=env.fog_color,
            fog_density=env.fog_density,
            fog_gradient=env.fog_gradient,
            detail=DetailSettings.of(world.try_resource(QualitySettings) or QualitySettings()),
        )


def active_camera(world: World) -> tuple[int | None, str | None]:
    """The entity the frame is drawn from: the ActiveCamera's when it has a Transform and a
    Camera, else the first entity that has both, else None; and what is wrong, if anything
    (None when the ActiveCamera names a camera, or names none and there is only one)."""
    active = world.try_resource(ActiveCamera)
    entity = active.entity if active else None
    if entity is not None:
        if (
            world.entity_exists(entity)
            and world.has_component(entity, Transform)
            and world.has_component(entity, Camera)
        ):
            return entity, None
        problem = f"the active camera, entity {entity}, has no Transform and Camera (deleted?)"
    else:
        problem = "no camera is active (app.set_camera(entity) was not called)"
    found = world.get_components(Transform, Camera)
    if len(found) == 1 and entity is None:
        return found[0][0], None  # the only camera: nothing to choose between
    if found:
        return found[0][0], f"{problem}; drawing from entity {found[0][0]}, the first camera"
    return None, (
        f"{problem} and no entity has a Transform and a Camera: the frame shows only fog. "
        "Create one, e.g. cam = world.create_entity(Transform(position=(0, 2, 8)), Camera()), "
        "then app.set_camera(cam)"
    )


def camera_view(world: World, entity: int | None = None) -> CameraView:
    """The matrices of camera ``entity`` (by default :func:`active_camera`'s); a default
    camera at the origin looking down -Z when there is none."""
    viewport = world.try_resource(Viewport) or Viewport()
    if entity is None:
        entity = active_camera(world)[0]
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
