"""Lit, instanced entities: the first scene pass, drawn front to back."""

from __future__ import annotations

import moderngl

from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform, write_frame_uniforms
from engine.render.queue import MAX_POINT_LIGHTS, RenderQueue


class EntityPass(RenderPass):
    name = "entities"
    program_name = "entity"

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        ctx = renderer.ctx
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.disable(moderngl.BLEND)
        lights = min(len(queue.lights.point_positions), MAX_POINT_LIGHTS)
        program = renderer.shaders.get(self.program_name, POINT_LIGHTS=lights)
        write_frame_uniforms(program, queue)
        set_uniform(program, "u_texture", 0)
        for batch in queue.batches:
            material = batch.material
            set_uniform(program, "u_base_color", tuple(material.base_color))
            set_uniform(program, "u_shine_damper", material.shine_damper)
            set_uniform(program, "u_reflectivity", material.reflectivity)
            set_uniform(program, "u_atlas_rows", 1)
            renderer.textures.get(material.texture).use(0)
            if material.double_sided:
                ctx.disable(moderngl.CULL_FACE)
            vao = renderer.batch_vertex_array(batch, program)
            vao.render(moderngl.TRIANGLES, instances=batch.instance_count)
            renderer.stats_draw(batch)
            if material.double_sided:
                ctx.enable(moderngl.CULL_FACE)
