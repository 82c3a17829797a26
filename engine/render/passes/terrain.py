"""Terrain chunks: a scene pass after the entities, so trees in front hide the ground early.

GPU objects are made once and cached by the pass: per chunk size one grid buffer and one index
buffer shared by every chunk of that size, per chunk a buffer of heights and normals. Chunks
that leave the world (``TerrainDraws.live``) are released; textures come from the renderer's
TextureCache (with single-mip filtering), which frees them once idle.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.mesh import ImageData
from engine.components.terrain import LAYER_NAMES, Terrain
from engine.render.passes.base import RenderPass
from engine.render.passes.common import (
    frame_uniforms,
    set_uniform,
    write_frame_uniforms,
    write_point_lights,
)
from engine.render.passes.shadow import SHADOW_UNIT, receivers
from engine.render.queue import RenderQueue
from engine.terrain.chunks import TerrainChunk
from engine.terrain.mesh import chunk_grid, chunk_indices

# Texture units: the blend map, then the four layers, all clear of the shadow map's unit.
BLEND_UNIT, *LAYER_UNITS = (unit for unit in range(6) if unit != SHADOW_UNIT)
_NO_LIGHTS = np.zeros(0, np.int64)
# One mip level per tap: trilinear filtering measured about twice the cost on llvmpipe, and
# the noisy ground textures hide the mip steps.
TERRAIN_FILTER = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
_LAYER_UNIFORMS = tuple(f"u_{name}" for name in LAYER_NAMES)


def variant(terrain: Terrain, lights: np.ndarray, distance: float) -> dict[str, int]:
    """Shader defines for a chunk: lit per vertex unless point lights reach it, and with the
    coloured layers in their average colour beyond the terrain's detail distance."""
    far = terrain.detail_distance is not None and distance > terrain.detail_distance
    return {
        "BLEND_MAP": int(terrain.blend_map is not None),
        "FAR": int(far and terrain.blend_map is not None),
        "PIXEL_LIGHTING": int(len(lights) > 0),
        "POINT_LIGHTS": len(lights),
    }


def srgb_decode(values: np.ndarray) -> np.ndarray:
    """sRGB-encoded [0, 1] values to linear light (the exact curve the sampler uses)."""
    return np.where(values <= 0.04045, values / 12.92, ((values + 0.055) / 1.055) ** 2.4)


def mean_linear_colour(image: ImageData | None) -> tuple[float, float, float]:
    """The average colour of a colour texture in linear light: what its last mip level holds."""
    if image is None:
        return (1.0, 1.0, 1.0)
    step = max(1, min(image.width, image.height) // 64)
    sample = image.pixels[::step, ::step, :3].astype(np.float64) / 255.0
    mean = srgb_decode(sample).reshape(-1, 3).mean(axis=0)
    return (float(mean[0]), float(mean[1]), float(mean[2]))


class _ChunkGpu:
    __slots__ = ("buffer", "terrain", "vaos")

    def __init__(self, buffer: moderngl.Buffer, terrain: Terrain) -> None:
        self.buffer = buffer
        self.terrain = terrain
        self.vaos: dict[tuple[int, int], moderngl.VertexArray] = {}

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.buffer.release()


class TerrainPass(RenderPass):
    name = "terrain"
    program_name = "terrain"

    def __init__(self) -> None:
        self._shared: dict[tuple, moderngl.Buffer] = {}
        self._chunks: dict[int, _ChunkGpu] = {}
        self._means: dict[int, tuple[ImageData | None, tuple[float, float, float]]] = {}

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        draws = queue.terrain
        if draws.chunks:
            ctx = renderer.ctx
            ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
            ctx.disable(moderngl.BLEND)
            ready: set[int] = set()
            frame = frame_uniforms(queue)
            bound: tuple[int, int] | None = None
            shadows = receivers(renderer, queue)
            skirts = draws.edge_skirts()
            for index, chunk in enumerate(draws.chunks):
                lights = draws.lights[index] if draws.lights else _NO_LIGHTS
                terrain = chunk.terrain
                distance = draws.distance(index)
                defines = variant(terrain, lights, distance) | shadows.defines(distance)
                program = renderer.shaders.get(self.program_name, **defines)
                if id(program) not in ready:
                    write_frame_uniforms(program, frame)
                    if "SHADOW_CASCADES" in defines:
                        renderer.pass_named("shadow").bind(program, queue.shadows)
                    ready.add(id(program))
                if bound != (id(program), id(terrain)):
                    self._bind_terrain(renderer, program, terrain)
                    bound = (id(program), id(terrain))
                if len(lights):
                    write_point_lights(program, queue.lights, lights)
                self._draw_chunk(renderer, program, chunk, draws.lod(index), skirts[index])
        self._evict(draws.live)

    def _draw_chunk(
        self, renderer, program: moderngl.Program, chunk: TerrainChunk, lod: int, skirts: tuple
    ) -> None:
        set_uniform(program, "u_chunk_first", (float(chunk.first[0]), float(chunk.first[1])))
        set_uniform(program, "u_chunk_cells", (float(chunk.cells[0]), float(chunk.cells[1])))
        set_uniform(program, "u_skirt_depth", skirts)
        self._vertex_array(renderer.ctx, chunk, lod, program).render(moderngl.TRIANGLES)
        renderer.stats.draw_calls += 1
        renderer.stats.triangles += chunk.triangle_count(lod)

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
        member = program.get("u_layer_mean", None)
        if member is not None:
            means = [self._mean(layer.texture) for layer in terrain.layers[1:]]
            member.write(np.array(means, dtype=np.float32).tobytes())
        if terrain.blend_map is not None:
            set_uniform(program, "u_blend_map", BLEND_UNIT)
            renderer.textures.get(terrain.blend_map, False, TERRAIN_FILTER).use(BLEND_UNIT)
        for unit, name, layer in zip(LAYER_UNITS, _LAYER_UNIFORMS, terrain.layers, strict=True):
            if program.get(name, None) is None:
                continue
            set_uniform(program, name, unit)
            renderer.textures.get(layer.texture, True, TERRAIN_FILTER).use(unit)

    def _mean(self, image: ImageData | None) -> tuple[float, float, float]:
        entry = self._means.get(id(image))
        if entry is None or entry[0] is not image:
            entry = self._means[id(image)] = (image, mean_linear_colour(image))
        return entry[1]

    def _vertex_array(
        self, ctx: moderngl.Context, chunk: TerrainChunk, lod: int, program: moderngl.Program
    ) -> moderngl.VertexArray:
        gpu = self._chunks.get(chunk.id)
        if gpu is None:
            data = np.ascontiguousarray(chunk.surface).tobytes()
            gpu = _ChunkGpu(ctx.buffer(data), chunk.terrain)
            self._chunks[chunk.id] = gpu
        vao = gpu.vaos.get((id(program), lod))
        if vao is None:
            grid = self._buffer(ctx, ("grid", chunk.cells), chunk_grid(*chunk.cells))
            indices = self._buffer(ctx, (lod, chunk.cells), chunk_indices(*chunk.cells, lod))
            content = [(grid, "3f", "in_grid"), (gpu.buffer, "3f", "in_surface")]
            vao = ctx.vertex_array(program, content, indices, index_element_size=4)
            gpu.vaos[(id(program), lod)] = vao
        return vao

    def _buffer(self, ctx: moderngl.Context, key: tuple, data: np.ndarray) -> moderngl.Buffer:
        """A buffer shared by every chunk of one size: its grid, or its indices at one LOD."""
        buffer = self._shared.get(key)
        if buffer is None:
            buffer = self._shared[key] = ctx.buffer(data.tobytes())
        return buffer

    def _evict(self, live: set[int]) -> None:
        """Release chunks that left; textures go by themselves once idle (TextureCache)."""
        for key in [key for key in self._chunks if key not in live]:
            self._chunks.pop(key).release()
        if not self._chunks:
            self._release_shared()

    def _release_shared(self) -> None:
        for buffer in self._shared.values():
            buffer.release()
        self._shared.clear()
        self._means.clear()

    def release(self) -> None:
        for gpu in self._chunks.values():
            gpu.release()
        self._chunks.clear()
        self._release_shared()
