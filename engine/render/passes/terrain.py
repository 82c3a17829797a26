"""Terrain chunks: a scene pass after the entities, so trees in front hide the ground early.

GPU objects are made once and cached by the pass: per chunk size one grid buffer and one index
buffer shared by every chunk of that size, per chunk a buffer of heights and normals, per
terrain texture one texture. Chunks that leave the world (``TerrainDraws.live``) are released.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.mesh import ImageData
from engine.components.terrain import LAYER_NAMES, Terrain
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform, write_frame_uniforms, write_point_lights
from engine.render.queue import RenderQueue
from engine.render.textures import upload_image
from engine.terrain.chunks import TerrainChunk
from engine.terrain.grid import chunk_grid, chunk_indices

BLEND_UNIT = 0
_LAYER_UNIFORMS = tuple(f"u_{name}" for name in LAYER_NAMES)  # units 1-4


class _ChunkGpu:
    __slots__ = ("buffer", "terrain", "vaos")

    def __init__(self, buffer: moderngl.Buffer, terrain: Terrain) -> None:
        self.buffer = buffer
        self.terrain = terrain
        self.vaos: dict[int, moderngl.VertexArray] = {}

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.buffer.release()


class TerrainPass(RenderPass):
    name = "terrain"
    program_name = "terrain"

    def __init__(self) -> None:
        self._shapes: dict[tuple[int, int], tuple[moderngl.Buffer, moderngl.Buffer]] = {}
        self._chunks: dict[int, _ChunkGpu] = {}
        self._textures: dict[int, tuple[ImageData, moderngl.Texture]] = {}
        self._white: moderngl.Texture | None = None

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        draws = queue.terrain
        if draws.chunks:
            ctx = renderer.ctx
            ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
            ctx.disable(moderngl.BLEND)
            ready: set[int] = set()
            bound: tuple[int, int] | None = None
            for chunk, lights in zip(draws.chunks, draws.lights, strict=True):
                terrain = chunk.terrain
                program = renderer.shaders.get(
                    self.program_name,
                    POINT_LIGHTS=len(lights),
                    BLEND_MAP=int(terrain.blend_map is not None),
                )
                if id(program) not in ready:
                    write_frame_uniforms(program, queue)
                    ready.add(id(program))
                    bound = None
                if bound != (id(program), id(terrain)):
                    self._bind_terrain(renderer, program, terrain)
                    bound = (id(program), id(terrain))
                write_point_lights(program, queue.lights, lights)
                set_uniform(program, "u_chunk_first", tuple(float(v) for v in chunk.first))
                self._vertex_array(renderer.ctx, chunk, program).render(moderngl.TRIANGLES)
                renderer.stats.draw_calls += 1
                renderer.stats.triangles += chunk.triangle_count
        self._evict(draws.live)

    def _bind_terrain(self, renderer, program: moderngl.Program, terrain: Terrain) -> None:
        last = terrain.resolution - 1
        ox, oz = terrain.origin
        set_uniform(program, "u_origin", (ox, oz))
        set_uniform(program, "u_far_edge", (ox + terrain.size, oz + terrain.size))
        set_uniform(program, "u_spacing", terrain.spacing)
        set_uniform(program, "u_last", float(last))
        set_uniform(program, "u_shine_damper", terrain.shine_damper)
        set_uniform(program, "u_reflectivity", terrain.reflectivity)
        set_uniform(program, "u_tile_inverse", tuple(1.0 / layer.tile for layer in terrain.layers))
        if terrain.blend_map is not None:
            set_uniform(program, "u_blend_map", BLEND_UNIT)
            self._texture(renderer, terrain.blend_map, srgb=False).use(BLEND_UNIT)
        for unit, (name, layer) in enumerate(zip(_LAYER_UNIFORMS, terrain.layers, strict=True), 1):
            if program.get(name, None) is None:
                continue
            set_uniform(program, name, unit)
            self._texture(renderer, layer.texture, srgb=True).use(unit)

    def _texture(self, renderer, image: ImageData | None, srgb: bool) -> moderngl.Texture:
        if image is None:
            if self._white is None:
                white = ImageData(np.full((1, 1, 4), 255, np.uint8), "<white>")
                self._white = upload_image(renderer.ctx, white, mipmaps=False)
            return self._white
        entry = self._textures.get(id(image))
        if entry is None or entry[0] is not image:
            anisotropy = renderer.textures.anisotropy
            texture = upload_image(renderer.ctx, image, anisotropy=anisotropy, srgb=srgb)
            entry = (image, texture)
            self._textures[id(image)] = entry
        return entry[1]

    def _vertex_array(
        self, ctx: moderngl.Context, chunk: TerrainChunk, program: moderngl.Program
    ) -> moderngl.VertexArray:
        gpu = self._chunks.get(chunk.id)
        if gpu is None:
            data = np.ascontiguousarray(chunk.surface).tobytes()
            gpu = _ChunkGpu(ctx.buffer(data), chunk.terrain)
            self._chunks[chunk.id] = gpu
        vao = gpu.vaos.get(id(program))
        if vao is None:
            grid, indices = self._shape(ctx, chunk.cells)
            content = [(grid, "2f", "in_grid"), (gpu.buffer, "3f", "in_surface")]
            vao = ctx.vertex_array(program, content, indices, index_element_size=4)
            gpu.vaos[id(program)] = vao
        return vao

    def _shape(self, ctx: moderngl.Context, cells: tuple[int, int]):
        shape = self._shapes.get(cells)
        if shape is None:
            grid = ctx.buffer(chunk_grid(*cells).tobytes())
            indices = ctx.buffer(chunk_indices(*cells).tobytes())
            shape = self._shapes[cells] = (grid, indices)
        return shape

    def _evict(self, live: set[int]) -> None:
        gone = [key for key in self._chunks if key not in live]
        for key in gone:
            self._chunks.pop(key).release()
        if not gone:
            return
        if not self._chunks:
            self._release_shared()
            return
        terrains = {id(g.terrain): g.terrain for g in self._chunks.values()}.values()
        used = {id(t.blend_map) for t in terrains} | {
            id(layer.texture) for t in terrains for layer in t.layers
        }
        for key in [k for k in self._textures if k not in used]:
            self._textures.pop(key)[1].release()

    def _release_shared(self) -> None:
        for grid, indices in self._shapes.values():
            grid.release()
            indices.release()
        self._shapes.clear()
        for _, texture in self._textures.values():
            texture.release()
        self._textures.clear()

    def release(self) -> None:
        for gpu in self._chunks.values():
            gpu.release()
        self._chunks.clear()
        self._release_shared()
        if self._white is not None:
            self._white.release()
            self._white = None
