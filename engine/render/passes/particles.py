"""Particles: each emitter's camera-facing quads in one instanced draw, farthest first.

Depth is tested but not written, so particles hide behind the scene and not behind each
other; alpha-blended emitters arrive sorted back to front, additive ones (fire) in any
order. Lit particles (smoke) take the sun and ambient of the hour, so they darken at night.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.frame.particles import ParticleDraw
from engine.frame.queue import RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import PassUniforms, set_uniform
from engine.render.quads import InstancedQuads

TEXTURE_UNIT = 0
SUN_SHARE = 0.6  # of the sun's light a particle takes: smoke is lit through, not faced
_CORNERS = np.array([[-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]], dtype=np.float32)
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
        self._quads = InstancedQuads(_CORNERS, "3f 1f 1f 4f 2f", _INSTANCE_NAMES)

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
            renderer.ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA
        else:
            renderer.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self._quads.draw(renderer.ctx, program, draw.instances)
        renderer.count_draw(2 * draw.count, 4 * draw.count)

    def release(self) -> None:
        self._quads.release()
