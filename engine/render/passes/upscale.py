"""The upscale: the 3D frame, drawn at the render scale, brought to the output size.

The last pass of the ``post`` stage, after the effects (engine.render.passes.post). It runs
only when the Renderer drew the 3D stages into a target of its own (``renderer.outputs
.scene``): smaller than the output, or at scale 1 for post effects (then a plain copy). At
scale 1 with no effect on they drew into the output itself and there is nothing to do.
"""

from __future__ import annotations

import moderngl

from engine.frame.queue import RenderQueue
from engine.render.framebuffer import target_size
from engine.render.fullscreen import FullscreenTriangle
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform

SCENE_UNIT = 0


class UpscalePass(RenderPass):
    """Bilinear from whole texels, sharpened by the frame's ``upscale`` setting."""

    name = "upscale"

    def __init__(self) -> None:
        self._triangle = FullscreenTriangle()

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        scene = renderer.outputs.scene
        if scene is None:
            return
        upscale = renderer.outputs.upscale
        if (scene.width, scene.height) == target_size(target):
            defines = {"COPY": 1}  # post effects at scale 1
        else:
            defines = {"SHARPEN": 1} if upscale.sharpen else {}
        program = renderer.shaders.get("upscale", **defines)
        ctx = renderer.ctx
        target.use()
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        scene.use(SCENE_UNIT)
        set_uniform(program, "u_scene", SCENE_UNIT)
        set_uniform(program, "u_source_size", (float(scene.width), float(scene.height)))
        set_uniform(program, "u_sharpness", float(upscale.sharpness))
        self._triangle.draw(ctx, program)
        renderer.count_draw(1, 3)

    def release(self) -> None:
        self._triangle.release()
