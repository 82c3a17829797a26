"""The water refraction (a surface pass, before the surface): what lies under the water,
colour and depth. "copy" (the default) copies the main target's colour and depth once the
opaque scene is drawn, with no second scene render; "pass" draws the scene under the surface
itself. What it makes goes to ``renderer.outputs.refractions``.

The copy is drawn (shaders/refraction_copy) where the target's colour and depth are
textures, as the App's and the render scale's targets are: a blit on a CPU rasteriser is a
memcpy that first waits, on the main thread, for the rasteriser to finish the whole opaque
scene (25-35 ms a frame of the demo at 1280x720), where a draw only queues behind it.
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
from engine.render.fullscreen import FullscreenTriangle
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform

# A scissored blit leaves llvmpipe's memcpy path for a drawn one: measured at 1280x720,
# ~1.2 ms for the whole frame unscissored, ~11 ms a frame's worth scissored. So only water
# covering at most this share of the screen copies its rectangle alone.
COPY_SCISSOR_MAX = 0.08
COPY_COLOR_UNIT, COPY_DEPTH_UNIT = 0, 1


class CopyTarget:
    """The drawn copy's target: the colour, and the depth as a float colour."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]) -> None:
        self.size = size
        self.color = ctx.texture(size, 4)
        self.depth = ctx.texture(size, 1, dtype="f4")
        for texture in (self.color, self.depth):
            texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
            texture.repeat_x = texture.repeat_y = False
        self.fbo = ctx.framebuffer(color_attachments=[self.color, self.depth])

    def release(self) -> None:
        self.fbo.release()
        self.color.release()
        self.depth.release()


def drawable_copy(target: moderngl.Framebuffer) -> bool:
    """Whether ``target``'s colour and depth are textures a copy can be drawn from."""
    colors = target.color_attachments
    return bool(colors) and all(
        isinstance(t, moderngl.Texture) for t in (colors[0], target.depth_attachment)
    )


class WaterRefractionPass(RenderPass):
    """Surface pass, before the surface: what lies under the water, colour and depth."""

    name = "water_refraction"

    def __init__(self) -> None:
        self._copy: TextureTarget | None = None
        self._drawn_copy: CopyTarget | None = None
        self._triangle = FullscreenTriangle()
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
        rects = [frame.levels[i].screen_rect for i in shown]
        if frame.refraction == "copy" and drawable_copy(target):
            copy = self._draw_copy(renderer, target, rects)
            for index in shown:
                results[index] = (copy.color, copy.depth)
        elif frame.refraction == "copy" and can_copy_depth(target):
            self._copy_main(renderer.ctx, target, rects)
            for index in shown:
                results[index] = (self._copy.color, self._copy.depth)
        else:
            for index in shown:
                results[index] = self._render(renderer, index, frame.levels[index], frame, target)
        target.use()

    def _draw_copy(self, renderer, target: moderngl.Framebuffer, rects) -> CopyTarget:
        """Draw the target's colour and depth into our copy, over the water's rectangle
        alone (padded for the waves): the draw costs by the pixel."""
        ctx = renderer.ctx
        size = target_size(target)
        if self._drawn_copy is None or self._drawn_copy.size != size:
            if self._drawn_copy is not None:
                self._drawn_copy.release()
            self._drawn_copy = CopyTarget(ctx, size)
        program = renderer.shaders.get("refraction_copy")
        r = np.array(rects)
        copy = self._drawn_copy
        copy.fbo.use()
        copy.fbo.scissor = scissor_box((*r[:, :2].min(axis=0), *r[:, 2:].max(axis=0)), size)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        target.color_attachments[0].use(COPY_COLOR_UNIT)
        target.depth_attachment.use(COPY_DEPTH_UNIT)
        set_uniform(program, "u_color", COPY_COLOR_UNIT)
        set_uniform(program, "u_depth", COPY_DEPTH_UNIT)
        try:
            self._triangle.draw(ctx, program)
        finally:
            copy.fbo.scissor = None
        ctx.enable(moderngl.DEPTH_TEST)
        return copy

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
        for drawn in [self._copy, self._drawn_copy, *self._drawn]:
            if drawn is not None:
                drawn.release()
        self._triangle.release()
        self._copy = self._drawn_copy = None
        self._drawn.clear()
