"""Lit, instanced entities: the first scene pass, drawn front to back.

Each batch picks the shader variant its material and lights need (normal map, specular map,
alpha test, 0-4 point lights), so a plain rock pays for none of what a lit fern uses.
"""

from __future__ import annotations

import moderngl

from engine.assets.mesh import Material, MeshData
from engine.color import srgb_to_linear
from engine.frame.detail import DetailSettings
from engine.frame.queue import Batch, RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import (
    PassUniforms,
    bind_lod_fade,
    bind_palette,
    bind_sway,
    lod_fade_defines,
    set_uniform,
    skinning_defines,
    sway_defines,
)
from engine.render.passes.shadow import receivers

_CHANNEL_MASKS = {
    "r": (1.0, 0.0, 0.0, 0.0),
    "g": (0.0, 1.0, 0.0, 0.0),
    "b": (0.0, 0.0, 1.0, 0.0),
    "a": (0.0, 0.0, 0.0, 1.0),
}
TEXTURE_UNIT, NORMAL_UNIT, SPECULAR_UNIT = 0, 1, 2


def variant(material: Material, point_lights: int) -> dict[str, int]:
    """The shader defines a batch needs."""
    defines = {"POINT_LIGHTS": point_lights}
    if material.reflectivity <= 0.0 and material.specular_map is None:
        defines["SPECULAR"] = 0
    if material.normal_map is not None:
        defines["NORMAL_MAP"] = 1
    if material.specular_map is not None:
        defines["SPECULAR_MAP"] = 1
    if material.alpha_cutoff > 0.0:
        defines["ALPHA_TEST"] = 1
    if material.unlit:
        defines |= {"UNLIT": 1, "POINT_LIGHTS": 0, "SPECULAR": 0}
        defines.pop("NORMAL_MAP", None)
        defines.pop("SPECULAR_MAP", None)
    if any(material.emissive):
        defines["EMISSIVE"] = 1
    return defines


def receives_shadows(material: Material) -> bool:
    """Light sources take no shadow: an unlit surface has no light to shade, and an emissive
    one (a lamp's glass) would show the shadow of its own lamp post."""
    return not (material.unlit or any(material.emissive))


def lod_mesh_for(batch: Batch, gap: float, detail: DetailSettings) -> MeshData:
    """The batch's stand-in when the extraction marked it ``far`` or all of it is the LOD
    distance from the eye (``gap``, from ``Batch.gap_to``; views whose batches were not
    split), else its mesh; always its mesh where stand-ins are off."""
    if batch.lod_mesh is None or batch.near or not detail.stand_ins:
        return batch.mesh
    return batch.lod_mesh if batch.far or gap > detail.lod_distance else batch.mesh


class EntityPass(RenderPass):
    name = "entities"
    program_name = "entity"

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        ctx = renderer.ctx
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.disable(moderngl.BLEND)
        uniforms = PassUniforms(queue)
        shadows = receivers(renderer, queue)
        eye = queue.camera.position.tolist()
        holds: dict[int, Material] = {}  # program -> the material whose uniforms it has
        textured: Material | None = None  # whose textures are on the units
        for batch in (*queue.batches, *queue.skinned):
            gap = batch.gap_to(eye) if batch.gap is None else batch.gap
            receiving = (
                shadows.defines(gap, batch.material.vertex_shadows)
                if receives_shadows(batch.material)
                else {}
            )
            defines = variant(batch.material, len(batch.lights)) | receiving
            defines |= lod_fade_defines(batch) | sway_defines(batch.material, queue, gap)
            program = renderer.shaders.get(self.program_name, **defines, **skinning_defines(batch))
            if uniforms.first_use(program) and receiving:
                renderer.outputs.shadows.bind(program, queue.shadows)
            uniforms.point_lights(program, batch.lights)
            if holds.get(id(program)) is not batch.material:
                self._material_uniforms(program, batch.material)
                holds[id(program)] = batch.material
            if textured is not batch.material:
                self._bind_textures(renderer, batch.material)
                textured = batch.material
            bind_palette(renderer, program, batch)
            bind_lod_fade(renderer, program, batch, queue.detail.lod_fade_fraction)
            bind_sway(renderer, program, batch, queue, gap)
            if batch.material.double_sided:
                ctx.disable(moderngl.CULL_FACE)
            mesh = lod_mesh_for(batch, gap, queue.detail)
            vao = renderer.batch_vertex_array(batch, program, mesh)
            vao.render(moderngl.TRIANGLES, instances=batch.instance_count)
            renderer.count_draw(
                mesh.triangle_count * batch.instance_count, mesh.vertex_count * batch.instance_count
            )
            if batch.material.double_sided:
                ctx.enable(moderngl.CULL_FACE)

    @staticmethod
    def _material_uniforms(program: moderngl.Program, material: Material) -> None:
        """The material's values, written when a program last drew another material."""
        set_uniform(program, "u_base_color", srgb_to_linear(material.base_color))
        set_uniform(program, "u_shine_damper", material.shine_damper)
        set_uniform(program, "u_reflectivity", material.reflectivity)
        set_uniform(program, "u_atlas_rows", material.atlas_rows)
        set_uniform(program, "u_alpha_cutoff", material.alpha_cutoff)
        set_uniform(program, "u_fake_lighting", material.fake_lighting)
        if any(material.emissive):
            set_uniform(program, "u_emissive", srgb_to_linear(material.emissive))
        set_uniform(program, "u_texture", TEXTURE_UNIT)
        if material.normal_map is not None:
            set_uniform(program, "u_normal_map", NORMAL_UNIT)
        if material.specular_map is not None:
            set_uniform(program, "u_specular_map", SPECULAR_UNIT)
            set_uniform(program, "u_specular_mask", _CHANNEL_MASKS[material.specular_channel])

    @staticmethod
    def _bind_textures(renderer, material: Material) -> None:
        """The material's textures on their units, when the last draw's were another's."""
        renderer.textures.get(material.texture).use(TEXTURE_UNIT)
        if material.normal_map is not None:
            renderer.textures.get(material.normal_map, srgb=False).use(NORMAL_UNIT)
        if material.specular_map is not None:
            renderer.textures.get(material.specular_map, srgb=False).use(SPECULAR_UNIT)
