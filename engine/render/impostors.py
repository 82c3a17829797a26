"""Impostor atlases: VIEWS side views of a mesh, baked once at first use (or read back from
the asset cache, engine.assets.cache) and kept per (mesh, material) while drawn.

Each view looks horizontally at the mesh's bounds centre from an angle about +Y (view k from
mesh-space direction (sin, 0, cos) of k / VIEWS turns), through an orthographic camera as
wide as the bounds sphere, into one cell of a row: one atlas of albedo (sRGB-encoded, alpha
the coverage) and one of mesh-space normals, so the impostor pass relights them.
"""

from __future__ import annotations

import hashlib
import math
import sys
from dataclasses import dataclass

import moderngl
import numpy as np

from engine.assets.cache import cached_arrays
from engine.assets.mesh import Material, MeshData
from engine.color import srgb_to_linear
from engine.data_dirs import SHADER_DIR
from engine.math.matrices import look_at, orthographic
from engine.render.gpu_mesh import GpuMesh
from engine.render.mipmaps import mip_chain, upload_mipmaps
from engine.render.passes.common import set_matrix, set_uniform
from engine.render.textures import GL_SRGB8_ALPHA8, MIP_NEAREST

VIEWS = 8
CELL = 128  # pixels a side of each view
MIP_LEVELS = 4  # coarser ones would bleed one view into the next
IDLE_FRAMES = 600  # an atlas not drawn for this long is released


@dataclass(slots=True)
class Impostor:
    """One baked model: its atlases and the bounds (mesh space) its views were fitted to."""

    mesh: MeshData
    material: Material
    albedo: moderngl.Texture
    normals: moderngl.Texture
    centre: np.ndarray
    radius: float
    views: int = VIEWS  # cells in the atlases' row
    last_used: int = 0

    def release(self) -> None:
        self.albedo.release()
        self.normals.release()


def bake_key(mesh: MeshData, material: Material) -> str:
    """What a bake depends on, hashed: the mesh's arrays, what the bake reads of the material
    (its texture's pixels among them) and the bake shaders' source."""
    # SHA-1 over the arrays' own memory: twice blake2b's speed here and no copies; the demo's
    # 17 bakes hashed for 7 ms of its first frame.
    digest = hashlib.sha1()
    for array in (mesh.positions, mesh.normals, mesh.uvs, mesh.indices):
        digest.update(np.ascontiguousarray(array).data)
    fields = (material.base_color, material.alpha_cutoff, material.fake_lighting)
    digest.update(repr((fields, material.double_sided, VIEWS, CELL)).encode())
    if material.texture is not None:
        digest.update(np.ascontiguousarray(material.texture.pixels).data)
    for stage in ("vert", "frag"):
        digest.update((SHADER_DIR / f"impostor_bake.{stage}").read_bytes())
    return digest.hexdigest()[:24]


def _valid_bake(arrays: dict[str, np.ndarray]) -> bool:
    """Both atlases, and their MIP_LEVELS levels, of the sizes this code bakes."""
    for name in ("albedo", "normals"):
        for k in range(MIP_LEVELS + 1):
            key, shape = f"{name}{k or ''}", (CELL >> k, (CELL * VIEWS) >> k, 4)
            if key not in arrays or arrays[key].shape != shape or arrays[key].dtype != np.uint8:
                return False
    return True


def view_matrices(centre: np.ndarray, radius: float, views: int = VIEWS) -> list[np.ndarray]:
    """The bake's view-projection per view: from mesh-space direction (sin, 0, cos) of
    ``k / views`` turns, looking at ``centre`` orthographically over the bounds sphere."""
    radius = max(float(radius), 1e-4)
    projection = orthographic(-radius, radius, -radius, radius, 0.0, 4.0 * radius)
    out = []
    for k in range(views):
        angle = 2.0 * math.pi * k / views
        direction = np.array([math.sin(angle), 0.0, math.cos(angle)])
        eye = np.asarray(centre, dtype=np.float64) + direction * 2.0 * radius
        out.append(projection @ look_at(eye, centre))
    return out


class ImpostorCache:
    """Baked impostors per (mesh, material), owned by the Renderer."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._entries: dict[tuple[int, int], Impostor] = {}
        self._frame = 0

    def __len__(self) -> int:
        return len(self._entries)

    def get(self, renderer, mesh: MeshData, material: Material) -> Impostor:
        """The impostor of ``mesh`` drawn with ``material``, baked now if it is new. Binds
        other framebuffers: the caller uses its target again after."""
        key = (id(mesh), id(material))
        entry = self._entries.get(key)
        if entry is None or entry.mesh is not mesh or entry.material is not material:
            if entry is not None:
                entry.release()
            entry = self._entries[key] = self._bake(renderer, mesh, material)
        entry.last_used = self._frame
        return entry

    def end_frame(self) -> None:
        self._frame += 1
        idle = [k for k, e in self._entries.items() if self._frame - e.last_used > IDLE_FRAMES]
        for key in idle:
            self._entries.pop(key).release()

    def _bake(self, renderer, mesh: MeshData, material: Material) -> Impostor:
        """The atlases, read from the asset cache when this mesh and material were baked
        before (a start draws the demo's far forest without rendering 17 bakes anew)."""
        ctx = self.ctx
        centre, radius = mesh.bounds()
        key = bake_key(mesh, material)
        arrays = cached_arrays(
            f"impostor-{key}",
            key,
            lambda: self._render(renderer, mesh, material, centre, radius),
            (sys.modules[__name__],),
            valid=_valid_bake,
        )
        size = (CELL * VIEWS, CELL)
        # The albedo's sRGB texels decode to linear as they are sampled, for no pow a pixel.
        # The arrays themselves, not .tobytes() copies (0.5 MB each, 34 a warm start).
        albedo = ctx.texture(size, 4, arrays["albedo"], internal_format=GL_SRGB8_ALPHA8)
        normals = ctx.texture(size, 4, arrays["normals"])
        # Levels made on the CPU: GL's own generation costs llvmpipe about 12 ms an atlas.
        for texture, name, internal in (
            (albedo, "albedo", GL_SRGB8_ALPHA8),
            (normals, "normals", None),
        ):
            levels = [arrays[f"{name}{k}"] for k in range(1, MIP_LEVELS + 1)]
            upload_mipmaps(texture, arrays[name], internal, levels=levels)
            texture.filter = MIP_NEAREST  # a far tree's quad shows no mip steps, on any GPU
            texture.repeat_x = texture.repeat_y = False
        return Impostor(mesh, material, albedo, normals, centre.astype(np.float32), radius)

    def _render(
        self, renderer, mesh: MeshData, material: Material, centre: np.ndarray, radius: float
    ) -> dict[str, np.ndarray]:
        """Render the views; their pixels (rows bottom first, as GL keeps them)."""
        ctx = self.ctx
        size = (CELL * VIEWS, CELL)
        albedo = ctx.texture(size, 4, internal_format=GL_SRGB8_ALPHA8)
        normals = ctx.texture(size, 4)
        depth = ctx.depth_renderbuffer(size)
        fbo = ctx.framebuffer(color_attachments=[albedo, normals], depth_attachment=depth)
        program = renderer.shaders.get("impostor_bake")
        set_uniform(program, "u_base_color", srgb_to_linear(material.base_color))
        set_uniform(program, "u_alpha_cutoff", material.alpha_cutoff)
        set_uniform(program, "u_fake_lighting", material.fake_lighting)
        set_uniform(program, "u_texture", 0)
        renderer.textures.get(material.texture).use(0)
        gpu = GpuMesh(ctx, mesh)
        vao = gpu.vertex_array(program)
        scissor, previous = ctx.scissor, ctx.fbo
        ctx.scissor = None
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND)
        if material.double_sided:
            ctx.disable(moderngl.CULL_FACE)
        else:
            ctx.enable(moderngl.CULL_FACE)
        try:
            fbo.use()
            fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
            for k, matrix in enumerate(view_matrices(centre, radius)):
                fbo.viewport = (k * CELL, 0, CELL, CELL)
                set_matrix(program, "u_view_projection", matrix)
                vao.render(moderngl.TRIANGLES)
            shape = (CELL, CELL * VIEWS, 4)
            baked = {}
            for name, texture, srgb in (("albedo", albedo, True), ("normals", normals, False)):
                pixels = np.frombuffer(texture.read(), np.uint8).reshape(shape).copy()
                baked[name] = pixels
                for k, level in enumerate(mip_chain(pixels, srgb)[:MIP_LEVELS], start=1):
                    baked[f"{name}{k}"] = level
            return baked
        finally:
            previous.use()  # never leave a released framebuffer bound
            ctx.scissor = scissor
            ctx.enable(moderngl.CULL_FACE)
            for gl_object in (vao, fbo, depth, albedo, normals):
                gl_object.release()
            gpu.release()

    def release(self) -> None:
        for entry in self._entries.values():
            entry.release()
        self._entries.clear()
