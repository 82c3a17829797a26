"""Terrain chunks: a scene pass after the entities, so trees in front hide the ground early.

GPU objects are made once and cached by the pass: per chunk size one grid buffer and one index
buffer shared by every chunk of that size, per chunk a buffer of heights and normals. Chunks
that leave the world (``TerrainDraws.live``) are released; textures come from the renderer's
TextureCache (with single-mip filtering), which frees them once idle.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import moderngl
import numpy as np

from engine.assets.mesh import ImageData
from engine.color import srgb_decode
from engine.components.terrain import LAYER_NAMES, Terrain
from engine.frame.queue import RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import PassUniforms, set_uniform, write_bytes
from engine.render.passes.shadow import SHADOW_UNIT, Receivers, receivers
from engine.render.textures import MIP_NEAREST
from engine.terrain.chunks import TerrainChunk
from engine.terrain.mesh import chunk_grid, chunk_indices, surface_bands

# Texture units: the blend map, then the four layers, all clear of the shadow map's unit.
BLEND_UNIT, *LAYER_UNITS = (unit for unit in range(6) if unit != SHADOW_UNIT)
_NO_LIGHTS = np.zeros(0, np.int64)
# One mip level per tap, on any GPU: the noisy ground textures hide the mip steps.
TERRAIN_FILTER = MIP_NEAREST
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


@dataclass(frozen=True, slots=True)
class ShadowRun:
    """Indices ``first`` to ``first + count`` of a chunk (its surface row by row, or column by
    column when ``by_column``), drawn with shadow ``defines``."""

    first: int
    count: int
    defines: dict[str, int]
    by_column: bool = False


def shadow_runs(
    chunk: TerrainChunk, lod: int, gap: float, eye: np.ndarray, shadows: Receivers
) -> list[ShadowRun]:
    """How to draw a chunk's shadows: whole, with the variant its nearest point gets; or, when
    that is per pixel and the chunk reaches past the vertex distance, in bands of rows or of
    columns (whichever leaves fewer per pixel), each by its own nearest point: then per
    vertex, or without shadows far off. A 50 m chunk round the camera otherwise pays per-pixel
    lookups out to its far corner, and on a CPU rasteriser each costs its whole screen area.
    Bands are contiguous in the index buffer and share their edge vertices, so they meet
    exactly; the skirts go with the last band."""
    total = len(chunk_indices(chunk.cells[0], chunk.cells[1], lod))
    whole = shadows.defines(gap)
    if not whole or whole != shadows.per_pixel:
        return [ShadowRun(0, total, whole)]
    options = [_Bands(chunk, lod, eye, by_column) for by_column in (False, True)]
    pixel_from = min(shadows.vertex_from, shadows.reach)
    runs = min(options, key=lambda bands: bands.indices_within(pixel_from)).runs(shadows)
    last = runs[-1]
    runs[-1] = ShadowRun(last.first, total - last.first, last.defines, last.by_column)
    return runs


class _Bands:
    """A chunk's surface cut into bands (rows, or columns), and how far they are from the eye.

    A band's distance from the eye is its distance along the axis that cuts the bands,
    combined with the chunk's distance across the other two; so the bands within a distance
    are an interval found by bisection, not by measuring each band (this runs every frame).
    """

    def __init__(self, chunk: TerrainChunk, lod: int, eye: np.ndarray, by_column: bool) -> None:
        self.by_column = by_column
        self.bounds, self.per_band = surface_bands(chunk.cells[0], chunk.cells[1], lod, by_column)
        self.count = len(self.bounds) - 1
        axis, along = (0, 0) if by_column else (2, 1)  # world axis, its index in first/origin
        terrain = chunk.terrain
        self.spacing = terrain.spacing
        self.eye_at = (float(eye[axis]) - terrain.origin[along]) / self.spacing - chunk.first[along]
        self.across = sum(
            max(float(chunk.lo[a]) - float(eye[a]), 0.0, float(eye[a]) - float(chunk.hi[a])) ** 2
            for a in (0, 1, 2)
            if a != axis
        )

    def within(self, distance: float, strict: bool) -> tuple[int, int]:
        """First and last band nearer than ``distance`` (or at it, unless ``strict``)."""
        squared = distance * distance
        if squared < self.across or (strict and squared == self.across):
            return 0, -1
        reach = math.sqrt(squared - self.across) / self.spacing
        bounds, count = self.bounds, self.count
        if strict:
            last = bisect.bisect_left(bounds, self.eye_at + reach, 0, count) - 1
            first = bisect.bisect_right(bounds, self.eye_at - reach, 1, count + 1) - 1
        else:
            last = bisect.bisect_right(bounds, self.eye_at + reach, 0, count) - 1
            first = bisect.bisect_left(bounds, self.eye_at - reach, 1, count + 1) - 1
        return first, last

    def indices_within(self, distance: float) -> int:
        first, last = self.within(distance, strict=False)
        return max(last - first + 1, 0) * self.per_band

    def runs(self, shadows: Receivers) -> list[ShadowRun]:
        """The bands in runs that get the same variant: shaded within the reach (strictly),
        per pixel within the vertex distance (an interval inside the shaded one), per vertex
        between them."""
        shaded = self.within(shadows.reach, strict=True)
        pixel = self.within(min(shadows.vertex_from, shadows.reach), strict=False)
        pixel = (max(pixel[0], shaded[0]), min(pixel[1], shaded[1]))
        if pixel[0] > pixel[1]:
            pixel = (shaded[0], shaded[0] - 1)  # none: an empty interval inside the shaded one
        pieces = [
            (0, shaded[0], {}),
            (shaded[0], pixel[0], shadows.per_vertex),
            (pixel[0], pixel[1] + 1, shadows.per_pixel),
            (pixel[1] + 1, shaded[1] + 1, shadows.per_vertex),
            (max(shaded[1] + 1, 0), self.count, {}),
        ]
        runs: list[ShadowRun] = []
        per_band = self.per_band
        for start, end, defines in pieces:
            if end <= start:
                continue
            if runs and runs[-1].defines == defines:
                first, count = runs[-1].first, runs[-1].count + (end - start) * per_band
                runs[-1] = ShadowRun(first, count, defines, self.by_column)
            else:
                count = (end - start) * per_band
                runs.append(ShadowRun(start * per_band, count, defines, self.by_column))
        return runs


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
        self.vaos: dict[tuple[int, int, bool], moderngl.VertexArray] = {}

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
        # Layer means by image, this draw's and the last one's: a layer image swapped out
        # is dropped two draws later, where a cache kept until the terrain left held on to
        # every image a living terrain ever had.
        self._means: dict[int, tuple[ImageData | None, tuple[float, float, float]]] = {}
        self._last_means: dict[int, tuple[ImageData | None, tuple[float, float, float]]] = {}

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        draws = queue.terrain
        self._last_means, self._means = self._means, {}
        if draws.chunks:
            ctx = renderer.ctx
            ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
            ctx.disable(moderngl.BLEND)
            uniforms = PassUniforms(queue)
            holds: dict[int, Terrain] = {}  # program -> the terrain whose uniforms it has
            textured: Terrain | None = None  # whose textures are on the units
            shadows = receivers(renderer, queue)
            skirts = draws.edge_skirts()
            eye = np.asarray(queue.camera.position, dtype=np.float64)
            for index, chunk in enumerate(draws.chunks):
                lights = draws.lights[index] if draws.lights else _NO_LIGHTS
                terrain = chunk.terrain
                distance, lod = draws.distance(index), draws.lod(index)
                base = variant(terrain, lights, distance)
                for run in shadow_runs(chunk, lod, distance, eye, shadows):
                    defines = base | run.defines
                    program = renderer.shaders.get(self.program_name, **defines)
                    if uniforms.first_use(program) and run.defines:
                        renderer.outputs.shadows.bind(program, queue.shadows)
                    if holds.get(id(program)) is not terrain:
                        self._terrain_uniforms(program, terrain)
                        set_uniform(program, "u_layer_bias", queue.detail.ground_sharpness)
                        set_uniform(program, "u_wetness", queue.weather.wetness)
                        set_uniform(program, "u_snow_cover", queue.weather.snow_cover)
                        holds[id(program)] = terrain
                    if textured is not terrain:
                        self._bind_textures(renderer, terrain)
                        textured = terrain
                    if len(lights):
                        uniforms.point_lights(program, lights)
                    self._draw_chunk(renderer, program, chunk, lod, skirts[index], run)
        self._evict(draws.live)

    def _draw_chunk(
        self,
        renderer,
        program: moderngl.Program,
        chunk: TerrainChunk,
        lod: int,
        skirts: tuple[float, float, float, float],
        run: ShadowRun,
    ) -> None:
        set_uniform(program, "u_chunk_first", (float(chunk.first[0]), float(chunk.first[1])))
        set_uniform(program, "u_chunk_cells", (float(chunk.cells[0]), float(chunk.cells[1])))
        set_uniform(program, "u_skirt_depth", skirts)
        vao = self._vertex_array(renderer.ctx, chunk, lod, program, run.by_column)
        vao.render(moderngl.TRIANGLES, vertices=run.count, first=run.first)
        renderer.count_draw(run.count // 3)

    def _terrain_uniforms(self, program: moderngl.Program, terrain: Terrain) -> None:
        last = terrain.resolution - 1
        ox, oz = terrain.origin
        set_uniform(program, "u_origin", (ox, oz))
        set_uniform(program, "u_far_edge", (ox + terrain.size, oz + terrain.size))
        set_uniform(program, "u_spacing", terrain.spacing)
        set_uniform(program, "u_last", float(last))
        set_uniform(program, "u_shine_damper", terrain.shine_damper)
        set_uniform(program, "u_reflectivity", terrain.reflectivity)
        set_uniform(program, "u_tile_inverse", tuple(1.0 / layer.tile for layer in terrain.layers))
        if "u_layer_mean" in program:
            means = [self._mean(layer.texture) for layer in terrain.layers[1:]]
            write_bytes(program, "u_layer_mean", np.array(means, dtype=np.float32).tobytes())
        set_uniform(program, "u_blend_map", BLEND_UNIT)
        for unit, name in zip(LAYER_UNITS, _LAYER_UNIFORMS, strict=True):
            set_uniform(program, name, unit)

    @staticmethod
    def _bind_textures(renderer, terrain: Terrain) -> None:
        """The terrain's blend map and layers on their units, for whichever variant draws: a
        chunk drawn in pieces switches programs, but not textures."""
        if terrain.blend_map is not None:
            renderer.textures.get(terrain.blend_map, False, TERRAIN_FILTER).use(BLEND_UNIT)
        for unit, layer in zip(LAYER_UNITS, terrain.layers, strict=True):
            renderer.textures.get(layer.texture, True, TERRAIN_FILTER).use(unit)

    def held_images(self) -> list[ImageData]:
        """The layer images whose mean colours the pass keeps between draws (the last two
        draws' only): what it holds on to of a terrain's assets, for a leak check."""
        entries = [*self._means.values(), *self._last_means.values()]
        return list({id(e[0]): e[0] for e in entries if e[0] is not None}.values())

    def _mean(self, image: ImageData | None) -> tuple[float, float, float]:
        entry = self._means.get(id(image)) or self._last_means.get(id(image))
        if entry is None or entry[0] is not image:
            entry = (image, mean_linear_colour(image))
        self._means[id(image)] = entry
        return entry[1]

    def _vertex_array(
        self,
        ctx: moderngl.Context,
        chunk: TerrainChunk,
        lod: int,
        program: moderngl.Program,
        by_column: bool = False,
    ) -> moderngl.VertexArray:
        gpu = self._chunks.get(chunk.id)
        if gpu is None:
            data = np.ascontiguousarray(chunk.surface).tobytes()
            gpu = _ChunkGpu(ctx.buffer(data), chunk.terrain)
            self._chunks[chunk.id] = gpu
        key = (id(program), lod, by_column)
        vao = gpu.vaos.get(key)
        if vao is None:
            grid = self._buffer(ctx, ("grid", chunk.cells), chunk_grid(*chunk.cells))
            order = chunk_indices(*chunk.cells, lod, by_column)
            indices = self._buffer(ctx, (lod, chunk.cells, by_column), order)
            content = [(grid, "3f", "in_grid"), (gpu.buffer, "3f", "in_surface")]
            vao = ctx.vertex_array(program, content, indices, index_element_size=4)
            gpu.vaos[key] = vao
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
        self._last_means.clear()

    def release(self) -> None:
        for gpu in self._chunks.values():
            gpu.release()
        self._chunks.clear()
        self._release_shared()
