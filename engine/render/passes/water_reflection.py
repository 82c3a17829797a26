"""The water reflection (a pre pass): each water height's reflection queue (the mirrored
camera, clipped at the surface) drawn through ``Renderer.draw_scene`` into a framebuffer a
fraction of the target's size, scissored to the part the water covers. A height whose
surface the depth test hid completely in the previous frame (the water pass's occlusion
query, in ``renderer.outputs.water_hidden``) is skipped, so a lake behind a hill costs
nothing but that query. What it draws goes to ``renderer.outputs.reflections``.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.frame.queue import RenderQueue
from engine.frame.water import WaterLevel, height_key
from engine.render.framebuffer import TextureTarget, resized, scaled, scissor_box, target_size
from engine.render.passes.base import RenderPass


class WaterReflectionPass(RenderPass):
    """Pre pass: each water height's reflection, into framebuffers shared by its tiles."""

    name = "water_reflection"

    def __init__(self) -> None:
        self._targets: list[TextureTarget | None] = []

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        frame = queue.water
        if frame is None:  # no water in the world: its targets go
            self.release()
            return
        for reflection in self._targets[len(frame.levels) :]:  # heights that left
            if reflection is not None:
                reflection.release()
        del self._targets[len(frame.levels) :]
        outputs = renderer.outputs
        size = scaled(target_size(target), frame.reflection_scale)
        for index, level in enumerate(frame.levels):
            hidden = height_key(level.height) in outputs.water_hidden
            if level.reflection is not None and not hidden:
                outputs.reflections[index] = self._reflect(renderer, index, level, size)
        target.use()

    def _reflect(self, renderer, index: int, level: WaterLevel, size: tuple[int, int]):
        while len(self._targets) <= index:
            self._targets.append(None)
        reflection = resized(renderer.ctx, self._targets[index], size, depth_texture=False)
        self._targets[index] = reflection
        x0, y0, x1, y1 = level.screen_rect
        box = scissor_box((x0, -y1, x1, -y0), size)  # the mirrored view sees it upside down
        reflection.fbo.scissor = box
        label = self.name if renderer.profile else None
        try:
            renderer.draw_scene(level.reflection, reflection.fbo, label)
        finally:
            reflection.fbo.scissor = None
        half = 0.5 / np.array(size, dtype=np.float64)
        uv = (
            box[0] / size[0] + half[0],
            box[1] / size[1] + half[1],
            (box[0] + box[2]) / size[0] - half[0],
            (box[1] + box[3]) / size[1] - half[1],
        )
        return reflection.color, uv

    def release(self) -> None:
        for reflection in self._targets:
            if reflection is not None:
                reflection.release()
        self._targets.clear()
