"""The water refraction (a post pass, before the surface): what lies under the water, colour
and depth. "copy" (the default) copies the main target's colour and depth once the opaque
scene is drawn, with no second scene render; "pass" draws the scene under the surface
itself. What it makes goes to ``renderer.outputs.refractions``.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.frame.queue import RenderQueue
from engine.frame.water import WaterFrame, WaterLevel, height_key
from engine.render.framebuffer import (
    TextureTarget,
    can_copy_depth,
    resized,
    scaled,
    scissor_box,
    target_size,
)
from engine.render.passes.base import RenderPass

# A scissored blit leaves llvmpipe's memcpy path for a drawn one: measured at 1280x720,
# ~1.2 ms for the whole frame unscissored, ~11 ms a frame's worth scissored. So only water
# covering at most this share of the screen copies its rectangle alone.
COPY_SCISSOR_MAX = 0.08


class WaterRefractionPass(RenderPass):
    """Post pass, before the surface: what lies under the water, colour and depth."""

    name = "water_refraction"

    def __init__(self) -> None:
        self._copy: TextureTarget | None = None
        self._drawn: list[TextureTarget | None] = []

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        frame = queue.water
        if frame is None:  # no water in the world: its targets go
            self.release()
            return
        for drawn in self._drawn[len(frame.levels) :]:  # heights that left
            if drawn is not None:
                drawn.release()
        del self._drawn[len(frame.levels) :]
        hidden = renderer.outputs.water_hidden
        shown = [
            i for i, level in enumerate(frame.levels) if height_key(level.height) not in hidden
        ]
        if not shown:
            return
        results = renderer.outputs.refractions
        if frame.refraction == "copy" and can_copy_depth(target):
            self._copy_main(renderer.ctx, target, [frame.levels[i].screen_rect for i in shown])
            for index in shown:
                results[index] = (self._copy.color, self._copy.depth)
        else:
            for index in shown:
                results[index] = self._render(renderer, index, frame.levels[index], frame, target)
        target.use()

    def _copy_main(self, ctx: moderngl.Context, target: moderngl.Framebuffer, rects) -> None:
        """Copy the target's colour and depth; a blit obeys the scissor, so a little water
        copies only its rectangle (padded for the waves)."""
        size = target_size(target)
        # Same size as the target, so nearest texels: a quarter of a bilinear tap's work.
        self._copy = resized(ctx, self._copy, size, True, nearest=True)
        r = np.array(rects)
        union = (*r[:, :2].min(axis=0), *r[:, 2:].max(axis=0))
        box = scissor_box(union, size)
        if box[2] * box[3] <= COPY_SCISSOR_MAX * size[0] * size[1]:
            self._copy.fbo.scissor = box
        self._copy.fbo.use()
        try:
            ctx.copy_framebuffer(self._copy.fbo, target)
        finally:
            self._copy.fbo.scissor = None

    def _render(self, renderer, index: int, level: WaterLevel, frame: WaterFrame, target):
        while len(self._drawn) <= index:
            self._drawn.append(None)
        size = scaled(target_size(target), frame.refraction_scale)
        drawn = resized(renderer.ctx, self._drawn[index], size, depth_texture=True)
        self._drawn[index] = drawn
        drawn.fbo.scissor = scissor_box(level.screen_rect, size)
        try:
            label = self.name if renderer.profile else None
            renderer.draw_scene(level.refraction, drawn.fbo, label)
        finally:
            drawn.fbo.scissor = None
        return drawn.color, drawn.depth

    def release(self) -> None:
        for drawn in [self._copy, *self._drawn]:
            if drawn is not None:
                drawn.release()
        self._copy = None
        self._drawn.clear()
