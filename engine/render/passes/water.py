"""Water passes: the reflection before the main pass, the refraction and the surface after it.

``water_reflection`` (pre) draws each water height's reflection queue (the mirrored camera,
clipped at the surface) through ``Renderer.draw_scene`` into a framebuffer a fraction of
the target's size, scissored to the part the water covers. It is skipped for a height
whose surface the depth test hid completely in the previous frame (an occlusion query
around the surface's draw), so a lake behind a hill costs nothing but that query.
``water_refraction`` (post) copies the main target's colour and depth once the opaque scene
is drawn ("copy", the default: no second scene render), or draws the scene under the
surface itself ("pass"). ``water`` (post) draws the tiles with depth test and depth writes,
so hidden water is rejected before shading and later passes are hidden behind it.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.mesh import ImageData
from engine.assets.water_maps import water_maps
from engine.components.water import WaterSurface
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_matrix, set_uniform
from engine.render.queue import RenderQueue
from engine.render.textures import upload_image
from engine.render.water_queue import WaterFrame, WaterLevel
from engine.systems.water import HEIGHT_QUANTUM

GRID_CELLS = 16  # per tile side: enough vertices for per-vertex fog over a large tile
# A scissored blit leaves llvmpipe's memcpy path for a drawn one: measured at 1280x720,
# ~1.2 ms for the whole frame unscissored, ~11 ms a frame's worth scissored. So only water
# covering at most this share of the screen copies its rectangle alone.
COPY_SCISSOR_MAX = 0.08
MAX_QUERIES = 16  # occlusion queries kept, one per water height
WAVES_UNIT, REFRACTION_UNIT, DEPTH_UNIT, REFLECTION_UNIT = 0, 1, 2, 3


def target_size(target: moderngl.Framebuffer) -> tuple[int, int]:
    """Pixels the frame covers: the viewport (a window's default framebuffer keeps its
    creation size in ``size``, while the viewport follows resizes)."""
    _, _, width, height = target.viewport
    return max(int(width), 1), max(int(height), 1)


def scaled(size: tuple[int, int], scale: float) -> tuple[int, int]:
    return max(round(size[0] * scale), 1), max(round(size[1] * scale), 1)


def scissor_box(rect: tuple[float, float, float, float], size: tuple[int, int]):
    """Whole pixels (x, y, width, height) covering an NDC rectangle on a ``size`` target."""
    x0, y0, x1, y1 = rect
    left, bottom = int(np.floor((x0 + 1) * 0.5 * size[0])), int(np.floor((y0 + 1) * 0.5 * size[1]))
    right, top = int(np.ceil((x1 + 1) * 0.5 * size[0])), int(np.ceil((y1 + 1) * 0.5 * size[1]))
    left, bottom = max(left, 0), max(bottom, 0)
    right, top = min(right, size[0]), min(top, size[1])
    return left, bottom, max(right - left, 1), max(top - bottom, 1)


def linear_to_working(color) -> np.ndarray:
    """A linear colour in the water shader's working space, whose sqrt() is the encoded
    output colour (encode_output's pow(c, 1/2.2)): c^(2/2.2)."""
    return np.power(np.maximum(np.asarray(color, np.float64), 0.0), 2.0 / 2.2)


def srgb_to_working(color) -> np.ndarray:
    """An sRGB colour (as the scene gives fog and tints) in the working space: c*c."""
    return np.asarray(color, np.float64) ** 2


def can_copy_depth(target: moderngl.Framebuffer) -> bool:
    """Whether a blit can copy ``target``'s depth into a depth texture of our own.

    A blit needs matching depth formats. Framebuffers made here have 24-bit depth like
    ours; a window's default framebuffer has whatever the driver chose (32 bits under
    Xvfb), and core profile offers no way to ask, so a window draws the refraction instead.
    """
    return target.depth_attachment is not None


def _height_key(height: float) -> int:
    return round(height / HEIGHT_QUANTUM)


class _Target:
    """A colour texture (linear filtered, clamped) and a depth attachment."""

    def __init__(
        self, ctx: moderngl.Context, size: tuple[int, int], depth_texture: bool, nearest=False
    ):
        self.size = size
        self.color = ctx.texture(size, 4)
        self.color.filter = (moderngl.NEAREST,) * 2 if nearest else (moderngl.LINEAR,) * 2
        self.color.repeat_x = self.color.repeat_y = False
        if depth_texture:
            self.depth = ctx.depth_texture(size)
            self.depth.compare_func = ""
            self.depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self.depth.repeat_x = self.depth.repeat_y = False
        else:
            self.depth = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)

    def release(self) -> None:
        self.fbo.release()
        self.color.release()
        self.depth.release()


def _resized(ctx, current: _Target | None, size, depth_texture: bool, nearest=False) -> _Target:
    if current is not None and current.size == size:
        return current
    if current is not None:
        current.release()
    return _Target(ctx, size, depth_texture, nearest)


class WaterReflectionPass(RenderPass):
    """Pre pass: each water height's reflection, into framebuffers shared by its tiles."""

    name = "water_reflection"

    def __init__(self) -> None:
        self._targets: list[_Target | None] = []
        # Per level index of this frame: (colour texture, uv rectangle drawn), or None.
        self.results: list[tuple[moderngl.Texture, tuple[float, ...]] | None] = []

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        self.results = []
        frame = queue.water
        if frame is None:
            return
        surface = renderer.pass_named("water")
        size = scaled(target_size(target), frame.reflection_scale)
        for index, level in enumerate(frame.levels):
            hidden = surface is not None and surface.hidden_last_frame(level.height)
            if level.reflection is None or hidden:
                self.results.append(None)
                continue
            self.results.append(self._reflect(renderer, index, level, size))
        target.use()

    def _reflect(self, renderer, index: int, level: WaterLevel, size: tuple[int, int]):
        while len(self._targets) <= index:
            self._targets.append(None)
        reflection = _resized(renderer.ctx, self._targets[index], size, depth_texture=False)
        self._targets[index] = reflection
        x0, y0, x1, y1 = level.screen_rect
        box = scissor_box((x0, -y1, x1, -y0), size)  # the mirrored view sees it upside down
        reflection.fbo.scissor = box
        label = self.name if renderer.profile else None
        try:
            renderer.draw_scene(level.reflection, reflection.fbo, label)
        finally:
            reflection.fbo.scissor = None
        half = 0.5 / np.array(size, dtype=np.float64)
        uv = (
            box[0] / size[0] + half[0],
            box[1] / size[1] + half[1],
            (box[0] + box[2]) / size[0] - half[0],
            (box[1] + box[3]) / size[1] - half[1],
        )
        return reflection.color, uv

    def release(self) -> None:
        for reflection in self._targets:
            if reflection is not None:
                reflection.release()
        self._targets.clear()
        self.results = []


class WaterRefractionPass(RenderPass):
    """Post pass, before the surface: what lies under the water, colour and depth."""

    name = "water_refraction"

    def __init__(self) -> None:
        self._copy: _Target | None = None
        self._drawn: list[_Target | None] = []
        self.results: list[tuple[moderngl.Texture, moderngl.Texture] | None] = []

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        self.results = []
        frame = queue.water
        if frame is None:
            return
        surface = renderer.pass_named("water")
        shown = [
            surface is None or not surface.hidden_last_frame(level.height) for level in frame.levels
        ]
        if not any(shown):
            self.results = [None] * len(frame.levels)
            return
        if frame.refraction == "copy" and can_copy_depth(target):
            rects = [level.screen_rect for level, s in zip(frame.levels, shown, strict=True) if s]
            self._copy_main(renderer.ctx, target, rects)
            pair = (self._copy.color, self._copy.depth)
            self.results = [pair if s else None for s in shown]
        else:
            self.results = [
                self._render(renderer, i, level, frame, target) if s else None
                for i, (level, s) in enumerate(zip(frame.levels, shown, strict=True))
            ]
        target.use()

    def _copy_main(self, ctx: moderngl.Context, target: moderngl.Framebuffer, rects) -> None:
        """Copy the target's colour and depth; a blit obeys the scissor, so a little water
        copies only its rectangle (padded for the waves)."""
        size = target_size(target)
        # Same size as the target, so nearest texels: a quarter of a bilinear tap's work.
        self._copy = _resized(ctx, self._copy, size, True, nearest=True)
        r = np.array(rects)
        union = (*r[:, :2].min(axis=0), *r[:, 2:].max(axis=0))
        box = scissor_box(union, size)
        if box[2] * box[3] <= COPY_SCISSOR_MAX * size[0] * size[1]:
            self._copy.fbo.scissor = box
        self._copy.fbo.use()
        try:
            ctx.copy_framebuffer(self._copy.fbo, target)
        finally:
            self._copy.fbo.scissor = None

    def _render(self, renderer, index: int, level: WaterLevel, frame: WaterFrame, target):
        while len(self._drawn) <= index:
            self._drawn.append(None)
        size = scaled(target_size(target), frame.refraction_scale)
        drawn = _resized(renderer.ctx, self._drawn[index], size, depth_texture=True)
        self._drawn[index] = drawn
        drawn.fbo.scissor = scissor_box(level.screen_rect, size)
        try:
            label = self.name if renderer.profile else None
            renderer.draw_scene(level.refraction, drawn.fbo, label)
        finally:
            drawn.fbo.scissor = None
        return drawn.color, drawn.depth

    def release(self) -> None:
        for drawn in [self._copy, *self._drawn]:
            if drawn is not None:
                drawn.release()
        self._copy = None
        self._drawn.clear()
        self.results = []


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

    def hidden_last_frame(self, height: float) -> bool:
        """True when the previous frame drew water at ``height`` and no pixel of it passed
        the depth test."""
        self._collect_queries()
        return self._visible.get(_height_key(height)) is False

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        frame = queue.water
        self._collect_queries()
        if frame is None:
            self._visible.clear()
            return
        ctx = renderer.ctx
        reflection = renderer.pass_named("water_reflection")
        refraction = renderer.pass_named("water_refraction")
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        size = target_size(target)
        for index, level in enumerate(frame.levels):
            reflected = reflection.results[index] if reflection and reflection.results else None
            refracted = refraction.results[index] if refraction and refraction.results else None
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
            renderer.stats.draw_calls += 1
            renderer.stats.triangles += triangles

    def _bind_tile(self, renderer, program, queue, tile: WaterSurface, offset: float) -> None:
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

    def _waves_texture(self, ctx: moderngl.Context, tile: WaterSurface) -> moderngl.Texture:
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
        key = _height_key(height)
        query = self._queries.get(key)
        if query is None:
            if len(self._queries) >= MAX_QUERIES:  # heights that come and go: forget old ones
                self._queries.pop(next(iter(self._queries)))
            query = self._queries[key] = ctx.query(samples=True)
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
        for _, _, texture in self._waves.values():
            texture.release()
        self._waves.clear()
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
