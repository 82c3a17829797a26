"""The upscale: the 3D frame, drawn at the render scale, brought to the output size.

The first pass of the ``post`` stage. It runs only when the Renderer drew the 3D stages
into a target smaller than the output (``renderer.outputs.scene``); at scale 1 they drew
into the output itself and there is nothing to do.
"""

from __future__ import annotations

import moderngl

from engine.frame.queue import RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform

SCENE_UNIT = 0


class UpscalePass(RenderPass):
    """Bilinear from whole texels, sharpened by the frame's ``upscale`` setting."""

    name = "upscale"

    def __init__(self) -> None:
        self._vao: moderngl.VertexArray | None = None
        self._vao_program: int | None = None

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        scene = renderer.outputs.scene
        if scene is None:
            return
        upscale = renderer.outputs.upscale
        defines = {"SHARPEN": 1} if upscale.sharpen else {}
        program = renderer.shaders.get("upscale", **defines)
        ctx = renderer.ctx
        target.use()
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        scene.use(SCENE_UNIT)
        set_uniform(program, "u_scene", SCENE_UNIT)
        set_uniform(program, "u_source_size", (float(scene.width), float(scene.height)))
        set_uniform(program, "u_sharpness", float(upscale.sharpness))
        self._vertex_array(ctx, program).render(moderngl.TRIANGLES, vertices=3)
        renderer.count_draw(1, 3)

    def _vertex_array(self, ctx: moderngl.Context, program: moderngl.Program):
        if self._vao is None or self._vao_program != program.glo:
            if self._vao is not None:
                self._vao.release()
            self._vao = ctx.vertex_array(program, [])
            self._vao_program = program.glo
        return self._vao

    def release(self) -> None:
        if self._vao is not None:
            self._vao.release()
        self._vao = None
