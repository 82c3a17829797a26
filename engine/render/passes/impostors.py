"""Impostors: far static instances as camera-facing quads, one instanced draw per batch.

Drawn in the scene stage right after the entities (so reflections draw them too), cut out
at half coverage with depth written, so they hide and are hidden like geometry; relit with
the sun and ambient from the baked normals and fogged like the entities.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from engine.frame.impostors import ImpostorDraw
from engine.frame.queue import RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import PassUniforms, lod_fade_edges, set_uniform, sway_defines
from engine.render.quads import InstancedQuads

ALBEDO_UNIT, NORMAL_UNIT = 0, 1
PUSH = 0.5  # of the bounds radius each quad is moved towards the eye (a trunk behind a crown)
_CORNERS = np.array([[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]], dtype=np.float32)
_INSTANCE_NAMES = ("in_origin", "in_yaw", "in_scale")


class ImpostorPass(RenderPass):
    name = "impostors"

    def __init__(self) -> None:
        self._quads = InstancedQuads(_CORNERS, "3f 1f 1f", _INSTANCE_NAMES)

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        if not queue.impostors:
            return
        ctx = renderer.ctx
        baked = [renderer.impostors.get(renderer, d.mesh, d.material) for d in queue.impostors]
        target.use()  # baking binds its own framebuffer
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND | moderngl.CULL_FACE)
        uniforms = PassUniforms(queue)
        try:
            for draw, impostor in zip(queue.impostors, baked, strict=True):
                program = self._program(renderer, uniforms, draw, queue)
                set_uniform(program, "u_centre", tuple(float(v) for v in impostor.centre))
                set_uniform(program, "u_radius", float(impostor.radius))
                set_uniform(program, "u_views", float(impostor.views))
                impostor.albedo.use(ALBEDO_UNIT)
                impostor.normals.use(NORMAL_UNIT)
                self._quads.draw(ctx, program, draw.rows)
                renderer.count_draw(2 * draw.instance_count, 4 * draw.instance_count)
        finally:
            ctx.enable(moderngl.CULL_FACE)

    @staticmethod
    def _program(
        renderer, uniforms: PassUniforms, draw: ImpostorDraw, queue: RenderQueue
    ) -> moderngl.Program:
        """The impostor shader, dithered in past ``fade_from`` for a band's instances and
        leaning with the wind where the material sways."""
        fade_from, detail = draw.fade_from, queue.detail
        fading = {"LOD_FADE": 1} if fade_from is not None else {}
        fading |= sway_defines(draw.material, queue)
        program = renderer.shaders.get("impostor", POINT_LIGHTS=0, SPECULAR=0, **fading)
        if "SWAY" in fading:
            set_uniform(program, "u_sway", (draw.material.sway, draw.material.flutter))
        if uniforms.first_use(program):
            set_uniform(program, "u_push", PUSH)
            set_uniform(program, "u_albedo", ALBEDO_UNIT)
            set_uniform(program, "u_normals", NORMAL_UNIT)
        if fade_from is not None:
            edges = lod_fade_edges(fade_from, math.inf, detail.lod_fade_fraction)
            set_uniform(program, "u_lod_edges", edges)
        return program

    def release(self) -> None:
        self._quads.release()
