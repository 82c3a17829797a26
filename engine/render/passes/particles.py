"""Particles: each emitter's camera-facing quads in one instanced draw, farthest first.

Depth is tested but not written, so particles hide behind the scene and not behind each
other; alpha-blended emitters arrive sorted back to front, additive ones (fire) in any
order. Lit particles (smoke) take the sun and ambient of the hour, so they darken at night.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.frame.particles import INSTANCE_WIDTH, ParticleDraw
from engine.frame.queue import RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import PassUniforms, set_uniform

TEXTURE_UNIT = 0
SUN_SHARE = 0.6  # of the sun's light a particle takes: smoke is lit through, not faced
_CORNERS = np.array([[-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]], dtype=np.float32)
_INSTANCE_FORMAT = "3f 1f 1f 4f 2f/i"
_INSTANCE_NAMES = ("in_centre", "in_size", "in_rotation", "in_color", "in_frame")


def light_of(queue: RenderQueue, draw: ParticleDraw) -> tuple[float, float, float]:
    """The linear light a draw's particles take."""
    if not draw.lit:
        return (1.0, 1.0, 1.0)
    lights = queue.lights
    light = lights.ambient + np.asarray(lights.sun_color, dtype=np.float64) * SUN_SHARE
    return tuple(float(c) for c in light)


class ParticlePass(RenderPass):
    name = "particles"

    def __init__(self) -> None:
        self._corners: moderngl.Buffer | None = None
        self._instances: moderngl.Buffer | None = None
        self._vaos: dict[int, moderngl.VertexArray] = {}

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        if not queue.particles:
            return
        ctx = renderer.ctx
        ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
        ctx.disable(moderngl.CULL_FACE)
        target.depth_mask = False
        uniforms = PassUniforms(queue)
        try:
            for draw in queue.particles:
                self._draw(renderer, uniforms, queue, draw)
        finally:
            target.depth_mask = True
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
            ctx.disable(moderngl.BLEND)
            ctx.enable(moderngl.CULL_FACE)

    def _draw(self, renderer, uniforms: PassUniforms, queue, draw: ParticleDraw) -> None:
        defines = {"ADDITIVE": 1} if draw.additive else {}
        if draw.atlas != (1, 1):
            defines["ATLAS"] = 1
        program = renderer.shaders.get("particle", **defines)
        uniforms.first_use(program)
        set_uniform(program, "u_atlas", (float(draw.atlas[0]), float(draw.atlas[1])))
        set_uniform(program, "u_light", light_of(queue, draw))
        set_uniform(program, "u_texture", TEXTURE_UNIT)
        renderer.textures.get(draw.texture).use(TEXTURE_UNIT)
        if draw.additive:
            renderer.ctx.blend_func = moderngl.ONE, moderngl.ONE
        else:
            renderer.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self._upload(renderer.ctx, draw.instances)
        self._vao(renderer.ctx, program).render(
            moderngl.TRIANGLE_STRIP, vertices=4, instances=draw.count
        )
        renderer.count_draw(2 * draw.count)

    def _upload(self, ctx: moderngl.Context, rows: np.ndarray) -> None:
        data = np.ascontiguousarray(rows, dtype=np.float32).reshape(-1, INSTANCE_WIDTH)
        if self._instances is None or self._instances.size < data.nbytes:
            if self._instances is not None:
                self._instances.release()
                self._release_vaos()
            self._instances = ctx.buffer(reserve=max(data.nbytes, 4096) * 2)
        self._instances.write(data.tobytes())

    def _vao(self, ctx: moderngl.Context, program: moderngl.Program) -> moderngl.VertexArray:
        vao = self._vaos.get(program.glo)
        if vao is None:
            if self._corners is None:
                self._corners = ctx.buffer(_CORNERS.tobytes())
            vao = ctx.vertex_array(
                program,
                [
                    (self._corners, "2f", "in_corner"),
                    (self._instances, _INSTANCE_FORMAT, *_INSTANCE_NAMES),
                ],
            )
            self._vaos[program.glo] = vao
        return vao

    def _release_vaos(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()

    def release(self) -> None:
        self._release_vaos()
        for buffer in (self._corners, self._instances):
            if buffer is not None:
                buffer.release()
        self._corners = self._instances = None
