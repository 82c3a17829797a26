"""The water surface (a post pass): the tiles, shaded from the reflection and refraction
that ``water_reflection`` and ``water_refraction`` left in ``renderer.outputs`` this frame,
drawn with depth test and depth writes, so hidden water is rejected before shading and later
passes are hidden behind it. Each height's draw sits in an occlusion query; the next frame
starts by telling the reflection and refraction which heights were wholly hidden.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.mesh import ImageData
from engine.assets.water_maps import water_maps
from engine.color import gamma_encode
from engine.frame.queue import RenderQueue
from engine.frame.water import WaterFrame, WaterLevel, WaterTile, height_key
from engine.render.framebuffer import target_size
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_matrix, set_uniform
from engine.render.textures import upload_image

GRID_CELLS = 16  # per tile side: enough vertices for per-vertex fog over a large tile
MAX_QUERIES = 16  # occlusion queries kept, one per water height
WAVES_UNIT, REFRACTION_UNIT, DEPTH_UNIT, REFLECTION_UNIT = 0, 1, 2, 3


def linear_to_working(color) -> np.ndarray:
    """A linear colour in the water shader's working space, whose sqrt() is the encoded
    output colour (encode_output's pow(c, 1/2.2)): c^(2/2.2)."""
    return gamma_encode(color) ** 2


def srgb_to_working(color) -> np.ndarray:
    """An sRGB colour (as the scene gives fog and tints) in the working space: c*c."""
    return np.asarray(color, np.float64) ** 2


class WaterPass(RenderPass):
    """Post pass: the water tiles, shaded from the reflection and refraction textures."""

    name = "water"
    program_name = "water"

    def __init__(self) -> None:
        self._grid: tuple[moderngl.Buffer, moderngl.Buffer, int] | None = None
        self._vaos: dict[int, moderngl.VertexArray] = {}
        self._waves: dict[tuple[int, int], tuple[ImageData, ImageData, moderngl.Texture]] = {}
        self._queries: dict[int, moderngl.Query] = {}
        self._visible: dict[int, bool] = {}
        self._pending: set[int] = set()

    def begin_frame(self, renderer) -> None:
        """The heights the previous frame drew whose every pixel failed the depth test."""
        self._collect_queries()
        renderer.outputs.water_hidden = {k for k, seen in self._visible.items() if not seen}

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        frame = queue.water  # last frame's queries were read in begin_frame
        if frame is None:
            self._visible.clear()
            self._release_waves()  # no water in the world: its maps go
            return
        ctx = renderer.ctx
        outputs = renderer.outputs
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        size = target_size(target)
        for index, level in enumerate(frame.levels):
            reflected = outputs.reflections.get(index)
            refracted = outputs.refractions.get(index)
            query = self._query(ctx, level.height)
            if refracted is None:  # hidden last frame: only ask whether it still is
                self._draw_hidden(renderer, queue, level, target, query)
                continue
            program = renderer.shaders.get(self.program_name, REFLECTION=int(reflected is not None))
            self._bind(renderer, program, queue, level, size, reflected, refracted)
            with query:
                self._draw_tiles(renderer, program, level, queue)
        ctx.enable(moderngl.CULL_FACE)
        self._used_waves(frame)

    def _draw_hidden(self, renderer, queue, level: WaterLevel, target, query) -> None:
        program = renderer.shaders.get(self.program_name, PROBE=1)
        set_matrix(program, "u_view_projection", queue.camera.view_projection)
        set_matrix(program, "u_view", queue.camera.view)
        target.color_mask = (False, False, False, False)
        target.depth_mask = False
        try:
            with query:
                self._draw_tiles(renderer, program, level)
        finally:
            target.color_mask = (True, True, True, True)
            target.depth_mask = True

    def _bind(self, renderer, program, queue: RenderQueue, level, size, reflected, refracted):
        cam = queue.camera
        near, far = float(cam.near), float(cam.far)
        set_matrix(program, "u_view_projection", cam.view_projection)
        set_matrix(program, "u_view", cam.view)
        set_uniform(program, "u_camera_position", tuple(float(v) for v in cam.position))
        set_uniform(program, "u_sun_direction", tuple(queue.lights.sun_direction))
        set_uniform(program, "u_fog", tuple(srgb_to_working(queue.fog_color)))
        set_uniform(program, "u_fog_density", queue.fog_density)
        set_uniform(program, "u_fog_gradient", queue.fog_gradient)
        set_uniform(program, "u_rain", queue.weather.rain)
        set_uniform(program, "u_time", queue.weather.time % 3600.0)
        set_uniform(program, "u_screen_inverse", (1.0 / size[0], 1.0 / size[1]))
        set_uniform(program, "u_depth_params", (near * far / (far - near), far / (far - near)))
        set_uniform(program, "u_height_above", float(cam.position[1] - level.height))
        for name, unit in (
            ("u_waves", WAVES_UNIT),
            ("u_refraction", REFRACTION_UNIT),
            ("u_depth", DEPTH_UNIT),
            ("u_reflection", REFLECTION_UNIT),
        ):
            set_uniform(program, name, unit)
        color, depth = refracted
        color.use(REFRACTION_UNIT)
        depth.use(DEPTH_UNIT)
        if reflected is not None:
            texture, rect = reflected
            texture.use(REFLECTION_UNIT)
            set_uniform(program, "u_reflection_rect", rect)

    def _draw_tiles(self, renderer, program, level: WaterLevel, queue=None) -> None:
        vao, triangles = self._vertex_array(renderer.ctx, program)
        set_uniform(program, "u_height", float(level.height))
        for tile, offset in zip(level.tiles, level.wave_offset, strict=True):
            set_uniform(program, "u_tile", (*map(float, tile.centre), float(tile.size)))
            if queue is not None:
                self._bind_tile(renderer, program, queue, tile, float(offset))
            vao.render(moderngl.TRIANGLES)
            renderer.count_draw(triangles)

    def _bind_tile(self, renderer, program, queue, tile: WaterTile, offset: float) -> None:
        lights = queue.lights
        sun = np.asarray(lights.sun_color, np.float64)
        to_sun = -np.asarray(lights.sun_direction, np.float64)
        to_sun /= max(float(np.linalg.norm(to_sun)), 1e-9)
        light = sun * max(float(to_sun[1]), 0.0) + lights.ambient
        deep = np.asarray(tile.tint, np.float64) ** 2.2 * light
        set_uniform(program, "u_tiling", 1.0 / tile.texture_tile)
        set_uniform(program, "u_wave_offset", offset)
        set_uniform(program, "u_wave_strength", tile.wave_strength)
        set_uniform(program, "u_deep_color", tuple(linear_to_working(deep)))
        set_uniform(program, "u_highlight_color", tuple(linear_to_working(sun * tile.reflectivity)))
        set_uniform(program, "u_murk_depth", tile.murk_depth)
        set_uniform(program, "u_edge_softness", tile.edge_softness)
        set_uniform(program, "u_shine", tile.shine_damper * 4.0)
        self._waves_texture(renderer.ctx, tile).use(WAVES_UNIT)

    def _waves_texture(self, ctx: moderngl.Context, tile: WaterTile) -> moderngl.Texture:
        """The tile's DuDv (.rg) and normal x, z (.ba) packed in one texture: one tap for both."""
        dudv, normal = tile.dudv_map, tile.normal_map
        if dudv is None or normal is None:
            maps = water_maps()
            dudv, normal = maps.dudv, maps.normal
        key = (id(dudv), id(normal))
        entry = self._waves.get(key)
        if entry is None or entry[0] is not dudv or entry[1] is not normal:
            if entry is not None:
                entry[2].release()
            pixels = np.concatenate([dudv.pixels[..., :2], normal.pixels[..., :2]], axis=-1)
            packed = ImageData(np.ascontiguousarray(pixels), f"{dudv.source} + {normal.source}")
            texture = upload_image(ctx, packed, srgb=False)
            # One bilinear lookup in the nearest mip level: half the cost of trilinear.
            texture.filter = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
            entry = (dudv, normal, texture)
            self._waves[key] = entry
        return entry[2]

    def _used_waves(self, frame: WaterFrame) -> None:
        """Release packed maps no tile in view uses any more."""
        used = set()
        for level in frame.levels:
            for tile in level.tiles:
                if tile.dudv_map is None or tile.normal_map is None:
                    maps = water_maps()
                    used.add((id(maps.dudv), id(maps.normal)))
                else:
                    used.add((id(tile.dudv_map), id(tile.normal_map)))
        for key in [k for k in self._waves if k not in used]:
            self._waves.pop(key)[2].release()

    def _release_waves(self) -> None:
        for _, _, texture in self._waves.values():
            texture.release()
        self._waves.clear()

    def _vertex_array(self, ctx: moderngl.Context, program: moderngl.Program):
        if self._grid is None:
            positions, indices = grid_mesh(GRID_CELLS)
            self._grid = (
                ctx.buffer(positions.tobytes()),
                ctx.buffer(indices.tobytes()),
                len(indices) // 3,
            )
        vao = self._vaos.get(program.glo)
        if vao is None:
            vbo, ibo, _ = self._grid
            vao = ctx.vertex_array(program, [(vbo, "2f", "in_grid")], ibo, 4)
            self._vaos[program.glo] = vao
        return vao, self._grid[2]

    def _query(self, ctx: moderngl.Context, height: float) -> moderngl.Query:
        """The occlusion query of a water height. moderngl cannot release a query, so a height
        past MAX_QUERIES takes over the oldest one's query object instead of leaving it
        alive and unreachable in the driver."""
        key = height_key(height)
        query = self._queries.get(key)
        if query is None:
            if len(self._queries) >= MAX_QUERIES:  # heights that come and go: reuse old ones
                oldest = next(iter(self._queries))
                query = self._queries.pop(oldest)
                self._pending.discard(oldest)
                self._visible.pop(oldest, None)
            else:
                query = ctx.query(samples=True)
            self._queries[key] = query
        self._pending.add(key)
        return query

    def _collect_queries(self) -> None:
        """Read the occlusion results of the last frame's draws (finished by now), once."""
        if self._pending:
            self._visible = {key: self._queries[key].samples > 0 for key in self._pending}
            self._pending = set()

    def release(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        if self._grid is not None:
            self._grid[0].release()
            self._grid[1].release()
            self._grid = None
        self._release_waves()
        self._queries.clear()  # moderngl queries have no release; the context frees them
        self._visible.clear()
        self._pending.clear()


def grid_mesh(cells: int) -> tuple[np.ndarray, np.ndarray]:
    """((cells+1)^2, 2) float32 positions over -0.5..0.5 and uint32 triangle indices, wound
    counter-clockwise seen from above (+Y)."""
    t = np.linspace(-0.5, 0.5, cells + 1, dtype=np.float32)
    gx, gz = np.meshgrid(t, t)
    positions = np.stack([gx.ravel(), gz.ravel()], axis=1)
    index = np.arange((cells + 1) ** 2, dtype=np.uint32).reshape(cells + 1, cells + 1)
    a, b = index[:-1, :-1], index[:-1, 1:]
    c, d = index[1:, :-1], index[1:, 1:]
    triangles = np.stack([a, c, b, b, c, d], axis=-1).reshape(-1)
    return positions, triangles.astype(np.uint32)
