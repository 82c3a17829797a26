"""The view system: the frame's camera, its lights, its fog and the quality knobs the passes
read, which every other section is seen from (so it runs first of the frame's extraction)."""

from __future__ import annotations

import logging

import numpy as np

from engine.cameras import active_camera
from engine.components.camera import Camera
from engine.components.transform import Transform
from engine.frame.builder import FrameBuilder
from engine.frame.detail import DetailSettings
from engine.frame.queue import CameraView
from engine.frame.wind import WindFrame
from engine.lights import gather_lights
from engine.math.matrices import perspective, view_from_world
from engine.quality import QualitySettings
from engine.resources import Clock, Environment, Viewport
from engine.systems.base import ExtractionSystem
from engine.systems.weather import weather_frame
from engine.wind import Wind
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
        quality = world.try_resource(QualitySettings) or QualitySettings()
        frame.write(
            camera=camera_view(world, entity),
            lights=gather_lights(world, env.ambient),
            fog_color=env.fog_color,
            fog_density=env.fog_density,
            fog_gradient=env.fog_gradient,
            detail=DetailSettings.of(quality),
            weather=weather_frame(world),
            wind=wind_frame(world, quality),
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


def wind_frame(world: World, quality: QualitySettings) -> WindFrame | None:
    """The wind section: the world's Wind at the simulated time, or None where nothing
    sways (no Wind, a calm one, or sway off in the quality settings)."""
    wind = world.try_resource(Wind)
    if wind is None or wind.strength <= 0.0 or not quality.sway:
        return None
    clock = world.try_resource(Clock) or Clock()
    return WindFrame(wind.uniforms(clock.time), quality.sway_shadows, quality.sway_distance)
