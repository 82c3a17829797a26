"""The shadow pass: the sun's depth for each cascade into one depth-texture atlas.

A cascade is redrawn only when its light box moved (by at least a texel: boxes are snapped)
or one of its casters changed; a still camera under a still sun costs nothing here. Moving
casters (skinned characters) are drawn over a copy of the still casters' depth, kept in a
second atlas, so a walking character redraws itself, not the forest round it. The atlas is
sampled with hardware depth comparison and linear filtering (2x2 PCF per tap).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import moderngl
import numpy as np

from engine.assets.mesh import MeshData
from engine.frame.queue import Batch, RenderQueue, ShadowCascade, ShadowFrame
from engine.render.context import is_software_renderer
from engine.render.passes.base import RenderPass
from engine.render.passes.common import (
    bind_palette,
    set_matrix,
    set_uniform,
    skinning_defines,
    wind_uniforms,
    write_array,
    write_bytes,
    write_sway,
)

SHADOW_UNIT = 3
# Taps when the settings leave it to the renderer: one hardware-filtered tap (a bilinear
# 2x2 depth comparison, still a soft edge) on a CPU rasteriser, where four measured about
# 10 ms more at 1280x720; four on a GPU.
SOFTWARE_TAPS = 1
# Depth bias in the depth pass: slope-scaled (factor) plus a constant (units).
POLYGON_OFFSET = (1.5, 2.0)
# Clip space [-1, 1] -> texture space [0, 1].
_TO_TEXTURE = np.array(
    [[0.5, 0, 0, 0.5], [0, 0.5, 0, 0.5], [0, 0, 0.5, 0.5], [0, 0, 0, 1]], dtype=np.float32
)


def atlas_layout(cascades: int) -> tuple[int, int]:
    """Tiles across and down for ``cascades`` maps: 1x1, 2x1, 2x2."""
    columns = 1 if cascades == 1 else 2
    return columns, math.ceil(cascades / columns)


def tile_matrix(index: int, cascades: int) -> np.ndarray:
    """Light clip space -> the atlas texture coordinates of tile ``index``."""
    columns, rows = atlas_layout(cascades)
    m = np.eye(4, dtype=np.float32)
    m[0, 0], m[1, 1] = 1.0 / columns, 1.0 / rows
    m[0, 3], m[1, 3] = (index % columns) / columns, (index // columns) / rows
    return m @ _TO_TEXTURE


class ShadowPass(RenderPass):
    name = "shadow"

    def __init__(self) -> None:
        self._map: moderngl.Texture | None = None
        self._fbo: moderngl.Framebuffer | None = None
        # The still casters' depth alone, for tiles that also draw movers (made when needed).
        self._still_map: moderngl.Texture | None = None
        self._still_fbo: moderngl.Framebuffer | None = None
        self._still_held: list[tuple | None] = []  # per cascade: the signature it holds
        self._movers_drawn = False  # whether the map holds movers over the still casters
        self._layout: tuple[int, int, int] | None = None
        self._signatures: list[tuple] = []
        self._receiver_frame: tuple[ShadowFrame, tuple[tuple, dict]] | None = None
        self._receivers: tuple[tuple, dict] | None = None  # (key, uniforms) last worked out
        self._written: dict[int, tuple[moderngl.Program, tuple]] = {}  # what each program has
        self.redrawn = 0  # cascades whose still casters were drawn in the last frame
        self.moved = 0  # cascades whose movers alone were drawn again
        self.triangles = 0  # and the triangles they drew
        self._wind: tuple[tuple[str, bytes], ...] = ()  # the field, when casters sway

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        self.redrawn = self.moved = self.triangles = 0
        frame = queue.shadows
        if frame is None:  # shadows off (or no sun): the maps go, made again if they return
            self.release()
            return
        ctx = renderer.ctx
        self._ensure_atlas(ctx, frame)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.polygon_offset = POLYGON_OFFSET
        stand_ins = queue.detail.stand_ins
        self._wind = wind_uniforms(queue) if _sway_shadows(renderer, queue) else ()
        signatures = [
            (
                (_signature(cascade, cascade.casters, self._wind), stand_ins),
                _versions(cascade.movers),
            )
            for cascade in frame.cascades
        ]
        if signatures != self._signatures:
            if self._movers_drawn or any(c.movers for c in frame.cascades):
                self._draw_with_movers(renderer, frame, [s[0] for s in signatures], stand_ins)
            else:
                self._draw_still(renderer, frame, signatures, stand_ins)
            self._signatures = signatures
        ctx.polygon_offset = (0.0, 0.0)
        ctx.enable(moderngl.CULL_FACE)
        renderer.outputs.shadows = self
        target.use()

    def invalidate(self) -> None:
        """Forget what the maps hold, so every cascade is drawn again next frame (a caster
        changed in a way its batch's version does not show; or a naive reference)."""
        self._signatures = [None] * len(self._signatures)
        self._still_held = [None] * len(self._still_held)

    def _draw_still(
        self, renderer, frame: ShadowFrame, signatures: list[tuple], stand_ins: bool
    ) -> None:
        """No movers: each changed cascade's casters straight into the map."""
        for index, cascade in enumerate(frame.cascades):
            if self._signatures[index] != signatures[index]:
                self._draw_tile(
                    renderer, self._fbo, index, cascade, cascade.casters, stand_ins=stand_ins
                )
                self._still_held[index] = None
                self.redrawn += 1

    def _draw_with_movers(
        self, renderer, frame: ShadowFrame, still: list[tuple], stand_ins: bool
    ) -> None:
        """The still casters into the second atlas (the cascades where they changed), that
        atlas copied whole into the map, and every cascade's movers drawn over it. A whole
        copy, not a tile's: llvmpipe blits a scissored region ten times slower than all of
        it, and drawing the few movers again costs less than that."""
        ctx = renderer.ctx
        if self._still_fbo is None:
            self._still_map = _depth_atlas(ctx, self._map.size)
            self._still_fbo = _depth_framebuffer(ctx, self._still_map)
        for index, cascade in enumerate(frame.cascades):
            if self._still_held[index] != still[index]:
                self._draw_tile(
                    renderer, self._still_fbo, index, cascade, cascade.casters, stand_ins=stand_ins
                )
                self._still_held[index] = still[index]
                self.redrawn += 1
        self._fbo.scissor = None
        self._fbo.use()
        ctx.copy_framebuffer(self._fbo, self._still_fbo)
        for index, cascade in enumerate(frame.cascades):
            if cascade.movers:
                self._draw_tile(
                    renderer, self._fbo, index, cascade, cascade.movers, False, stand_ins
                )
                self.moved += 1
        self._movers_drawn = any(c.movers for c in frame.cascades)

    def _ensure_atlas(self, ctx: moderngl.Context, frame: ShadowFrame) -> None:
        layout = (frame.map_size, *atlas_layout(len(frame.cascades)))
        if self._layout == layout:
            return
        self.release()
        size, columns, rows = layout
        self._map = _depth_atlas(ctx, (size * columns, size * rows))
        self._fbo = _depth_framebuffer(ctx, self._map)
        self._fbo.clear(depth=1.0)
        self._layout = layout
        self._signatures = [None] * len(frame.cascades)
        self._still_held = [None] * len(frame.cascades)
        self._movers_drawn = False

    def _viewport(self, index: int) -> tuple[int, int, int, int]:
        size, columns, _ = self._layout
        return ((index % columns) * size, (index // columns) * size, size, size)

    def _draw_tile(
        self,
        renderer,
        fbo,
        index: int,
        cascade,
        batches: list[Batch],
        clear: bool = True,
        stand_ins: bool = True,
    ) -> None:
        """Draw ``batches`` into cascade ``index``'s tile of ``fbo`` (cleared first), with
        stand-ins past the first cascade where ``stand_ins``."""
        viewport = self._viewport(index)
        fbo.viewport = viewport
        fbo.scissor = viewport
        fbo.use()
        if clear:
            fbo.clear(depth=1.0)
        for batch in batches:
            cutout = batch.material.alpha_cutoff > 0.0
            defines = {"ALPHA_TEST": 1} if cutout else {}
            swaying = bool(self._wind) and batch.material.sway > 0.0
            if swaying:
                defines["SWAY"] = 1
            program = renderer.shaders.get("shadow_depth", **defines, **skinning_defines(batch))
            if swaying:
                for name, data in self._wind:
                    write_bytes(program, name, data)
                write_sway(renderer, program, batch)
            set_matrix(program, "u_light_view_projection", cascade.view_projection)
            bind_palette(renderer, program, batch)
            set_uniform(program, "u_atlas_rows", batch.material.atlas_rows)
            if cutout:
                set_uniform(program, "u_alpha_cutoff", batch.material.alpha_cutoff)
                set_uniform(program, "u_texture", 0)
                renderer.textures.get(batch.material.texture).use(0)
            mesh = caster_mesh(batch, index, stand_ins)
            vao = renderer.batch_vertex_array(batch, program, mesh)
            vao.render(moderngl.TRIANGLES, instances=batch.instance_count)
            self.triangles += mesh.triangle_count * batch.instance_count
            renderer.count_draw(
                mesh.triangle_count * batch.instance_count, mesh.vertex_count * batch.instance_count
            )
        fbo.scissor = None

    def bind(self, program: moderngl.Program, frame: ShadowFrame) -> None:
        """Give a receiving shader the atlas and each cascade's matrix and depth range. The
        values are written only when they differ from what this program last got: most
        frames the boxes are held, so the program already has them."""
        if self._map is None or "u_shadow_map" not in program:
            return
        key, uniforms = self._receiver_uniforms(frame)
        written = self._written.get(id(program))
        if written is None or written[0] is not program or written[1] != key:
            for name, rows in uniforms["arrays"].items():
                write_array(program, name, rows)
            for name, value in uniforms["values"].items():
                set_uniform(program, name, value)
            self._written[id(program)] = (program, key)
        self._map.use(SHADOW_UNIT)

    def _receiver_uniforms(self, frame: ShadowFrame) -> tuple[tuple, dict]:
        """What :meth:`bind` writes, and a key that changes whenever it does; worked out once
        a frame however many programs receive, and kept while the boxes are held."""
        if self._receiver_frame is not None and self._receiver_frame[0] is frame:
            return self._receiver_frame[1]
        key = (
            tuple((c.view_projection.tobytes(), c.far, c.texel) for c in frame.cascades),
            frame.distance,
            frame.fade,
            self._map.size,
        )
        if self._receivers is None or self._receivers[0] != key:
            self._receivers = (key, self._compute_receiver_uniforms(frame))
        self._receiver_frame = (frame, self._receivers)
        return self._receivers

    def _compute_receiver_uniforms(self, frame: ShadowFrame) -> dict:
        count = len(frame.cascades)
        ramp = fade_ramp(frame.distance, frame.fade)
        matrices = np.array(
            [(tile_matrix(i, count) @ c.view_projection).T for i, c in enumerate(frame.cascades)],
            dtype=np.float32,
        )
        return {
            "arrays": {
                "u_shadow_matrix": matrices.reshape(count, 16),
                "u_cascade_ramp_end": np.array(
                    [[c.far * ramp[0] + ramp[1]] for c in frame.cascades]
                ),
                "u_shadow_texel": np.array([[c.texel] for c in frame.cascades]),
            },
            "values": {
                "u_shadow_fade_ramp": ramp,
                "u_shadow_atlas_texel": tuple(1.0 / np.array(self._map.size)),
                "u_shadow_map": SHADOW_UNIT,
            },
        }

    def release(self) -> None:
        for fbo in (self._fbo, self._still_fbo):
            if fbo is not None:
                fbo.extra.release()
                fbo.release()
        for held in (self._map, self._still_map):
            if held is not None:
                held.release()
        self._fbo = self._map = self._still_fbo = self._still_map = None
        self._layout = None
        self._receiver_frame = self._receivers = None
        self._written.clear()


def caster_mesh(batch: Batch, cascade: int, stand_ins: bool = True) -> MeshData:
    """What a caster draws into cascade ``cascade``: past the first, whose texels are a few
    centimetres, its LOD stand-in where it has one and ``stand_ins`` (the detail section's:
    off where the LOD distance is infinite); cut-outs keep their exact outline. A skinned
    caster takes its stand-in in the first cascade too: it is drawn again every frame it
    walks, each vertex skinned on the CPU rasteriser's main thread, and its shadow on the
    ground keeps the outline of the coarser mesh."""
    if (
        stand_ins
        and (cascade > 0 or batch.palettes is not None)
        and batch.lod_mesh is not None
        and batch.material.alpha_cutoff <= 0.0
    ):
        return batch.lod_mesh
    return batch.mesh


def fade_ramp(distance: float, fade: float) -> tuple[float, float]:
    """(a, b) such that distance * a + b rises from 0 to 1 over the last ``fade`` of the
    shadow distance (and past 1 beyond it): one multiply-add a pixel instead of a division."""
    span = max(distance * fade, 1e-3)
    return 1.0 / span, 1.0 - distance / span


def _sway_shadows(renderer, queue: RenderQueue) -> bool:
    """Whether swaying casters bend in the maps this frame (see QualitySettings.sway_shadows)."""
    wind = queue.wind
    if wind is None or wind.shadows is False:
        return False
    return wind.shadows is True or not is_software_renderer(renderer.ctx)


def _signature(cascade: ShadowCascade, batches: list[Batch], wind: tuple = ()) -> tuple:
    """What a cascade's still casters look like: its box, their versions and, where one
    of them sways in moving air, the wind field now (so it is redrawn as they bend)."""
    swaying = wind and any(b.material.sway > 0.0 for b in batches)
    return (cascade.view_projection.tobytes(), _versions(batches), wind if swaying else ())


def _versions(batches: list[Batch]) -> tuple:
    return tuple(sorted((b.id, b.version) for b in batches))  # draw order is irrelevant


def _depth_framebuffer(ctx: moderngl.Context, depth: moderngl.Texture) -> moderngl.Framebuffer:
    """A framebuffer drawing into ``depth``. It has a one-byte colour buffer it never writes
    (colour mask off) only because moderngl's copy_framebuffer blits depth just between
    framebuffers that have colour attachments."""
    colour = ctx.renderbuffer(depth.size, 1)
    fbo = ctx.framebuffer([colour], depth_attachment=depth)
    fbo.color_mask = (False, False, False, False)
    fbo.extra = colour  # released with it
    return fbo


def _depth_atlas(ctx: moderngl.Context, size: tuple[int, int]) -> moderngl.Texture:
    """A depth texture receivers sample with hardware comparison and 2x2 filtering."""
    atlas = ctx.depth_texture(size)
    atlas.compare_func = "<="
    atlas.filter = (moderngl.LINEAR, moderngl.LINEAR)
    atlas.repeat_x = atlas.repeat_y = False
    return atlas


@dataclass(frozen=True, slots=True)
class Receivers:
    """Which shadow variant a draw gets, from how far its nearest point is from the eye:
    none past the shadow distance, where the fade has made every tap 1; per vertex past
    ``vertex_distance`` (or when its material asks), per pixel nearer."""

    per_pixel: dict[str, int]
    per_vertex: dict[str, int]
    reach: float = -math.inf
    vertex_from: float = math.inf

    def defines(self, gap: float, vertex_shadows: bool = False) -> dict[str, int]:
        if not gap < self.reach:
            return {}
        return self.per_vertex if vertex_shadows or gap > self.vertex_from else self.per_pixel


def receivers(renderer, queue: RenderQueue) -> Receivers:
    """The frame's receiving variants: how many cascades to sample and how many taps; none
    when there are no maps to sample (no shadows this frame, or the pass did not run)."""
    frame = queue.shadows
    if frame is None or renderer.outputs.shadows is None:
        return Receivers({}, {})
    taps = frame.filter_taps or (SOFTWARE_TAPS if is_software_renderer(renderer.ctx) else 4)
    pixel = {"SHADOW_CASCADES": len(frame.cascades), "SHADOW_TAPS": taps}
    return Receivers(pixel, pixel | {"SHADOW_VERTEX": 1}, frame.distance, frame.vertex_distance)
