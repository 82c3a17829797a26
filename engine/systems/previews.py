"""Preview windows: each GUI preview's model as a little scene of its own, for the frame.

The GUI frame lists its previews (``GuiFrame.previews``: a PreviewWindow, its rectangle and
its placeholder layer). For each this system builds a queue with a camera orbiting the
model's bounds (turning ``spin`` degrees a second), the sun and sky of the main view, no fog
and no shadows, and the model's parts as batches: posed by the entity's Skeleton when it
has one (the character as it walks), else at rest. Batches are kept per window, so their
GPU buffers are rewritten, not made anew.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from engine.assets.mesh import Model
from engine.components.animation import Skeleton
from engine.components.mesh_renderer import MeshRenderer
from engine.frame.builder import FrameBuilder
from engine.frame.gui import PreviewView
from engine.frame.queue import Batch, CameraView, RenderQueue
from engine.math.matrices import look_at, perspective
from engine.resources import Clock
from engine.systems.base import ExtractionSystem
from engine.world import World

FOV_Y = 35.0
_IDENTITY = np.eye(4, dtype=np.float32)


def orbit_camera(
    centre: np.ndarray, distance: float, yaw: float, pitch: float, size: tuple[int, int]
) -> CameraView:
    """A camera ``distance`` from ``centre`` at ``yaw``/``pitch`` degrees, looking at it."""
    yaw_r, pitch_r = math.radians(yaw), math.radians(pitch)
    offset = np.array(
        [
            math.sin(yaw_r) * math.cos(pitch_r),
            -math.sin(pitch_r),
            math.cos(yaw_r) * math.cos(pitch_r),
        ]
    )
    eye = np.asarray(centre, dtype=np.float64) + offset * distance
    view = look_at(eye, centre, (0.0, 1.0, 0.0)).astype(np.float32)
    near, far = max(distance * 0.02, 0.01), distance * 10.0 + 10.0
    projection = perspective(FOV_Y, size[0] / max(size[1], 1), near, far).astype(np.float32)
    return CameraView(view, projection, eye.astype(np.float32), near, far)


class PreviewSystem(ExtractionSystem):
    """The previews section, after the GUI frame is built."""

    stage = "gui"

    def __init__(self) -> None:
        self._batches: dict[tuple[int, int], Batch] = {}
        self._posed: dict[tuple[int, int], int] = {}  # the Skeleton version each batch shows

    def extract(self, world: World, frame: FrameBuilder) -> None:
        clock = world.try_resource(Clock)
        now = clock.time if clock is not None else 0.0
        views, live = [], set()
        for draw in frame.queue.gui.previews:
            model, skeleton = _subject(world, draw.preview)
            if model is None:
                continue
            parts = enumerate(model.parts)
            batches = [self._batch(draw.entity, i, part, skeleton) for i, part in parts]
            live.update((draw.entity, i) for i in range(len(model.parts)))
            preview = draw.preview
            centre, radius = model.bounds()
            distance = preview.distance if preview.distance > 0 else radius * 3.0
            camera = orbit_camera(
                centre, distance, preview.yaw + preview.spin * now, preview.pitch, draw.size
            )
            queue = dataclasses.replace(
                RenderQueue(),
                camera=camera,
                lights=frame.queue.lights,
                fog_color=tuple(preview.background[:3]),
                fog_density=0.0,
                batches=[b for b in batches if b.palettes is None],
                skinned=[b for b in batches if b.palettes is not None],
            )
            frame.keep(batches)
            views.append(PreviewView(draw.entity, draw.layer, draw.size, queue))
        self._batches = {k: b for k, b in self._batches.items() if k in live}
        self._posed = {k: v for k, v in self._posed.items() if k in live}
        frame.write(previews=views)

    def _batch(self, key: int, index: int, part, skeleton: Skeleton | None) -> Batch:
        batch = self._batches.get((key, index))
        posed = skeleton is not None and part.mesh.joints is not None
        if batch is None or batch.mesh is not part.mesh:
            matrix = _IDENTITY if posed else part.matrix.astype(np.float32)
            batch = Batch(part.mesh, part.material, np.zeros(1, np.int64), _IDENTITY)
            batch.matrices = matrix[None].copy()
            batch.atlas = np.zeros(1, np.float32)
            centre, radius = part.mesh.bounds()
            batch.centre = (matrix[:3, :3] @ centre + matrix[:3, 3]).astype(np.float32)
            batch.radius = radius * 1.5
            self._batches[(key, index)] = batch
        if posed and self._posed.get((key, index)) != skeleton.version:
            batch.palettes = np.ascontiguousarray(skeleton.palette[None, :, :3], np.float32)
            self._posed[(key, index)] = skeleton.version
            batch.version += 1
        return batch


def _subject(world: World, preview) -> tuple[Model | None, Skeleton | None]:
    """The model a preview shows and the Skeleton posing it (its entity's), if any."""
    if preview.entity is not None and world.entity_exists(preview.entity):
        renderer = world.try_component(preview.entity, MeshRenderer)
        skeleton = world.try_component(preview.entity, Skeleton)
        if renderer is not None:
            return renderer.model, skeleton
    model = preview.model if isinstance(preview.model, Model) else None
    return model, None
