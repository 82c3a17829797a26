"""The GUI: panels, buttons, images and text over everything, one draw a layer.

Runs in the overlay stage, after every other pass and never inside a reflection. Layers are
drawn in order with alpha blending and no depth; each is instanced quads (a rectangle or a
glyph each) mapped from window pixels. Font pages are distance or coverage data, so they
are sampled as linear textures; images are sRGB like every other colour texture.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.frame.gui import QuadLayer, TextLayer
from engine.frame.queue import RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform
from engine.render.quads import InstancedQuads

TEXTURE_UNIT = 0
_CORNERS = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], dtype=np.float32)


def instance_rows(rects: np.ndarray, uvs: np.ndarray, colors: np.ndarray) -> np.ndarray:
    """Per-instance rows (N, 12): rect, uv rect, colour."""
    n = len(rects)
    rows = np.empty((n, 12), dtype=np.float32)
    rows[:, 0:4] = rects
    rows[:, 4:8] = uvs
    rows[:, 8:12] = colors
    return rows


def atlas_pixels_per_screen_pixel(layer: TextLayer) -> float:
    """How many font-atlas pixels one window pixel of this label spans (its scale, inverted)."""
    page = layer.font.pages[layer.page]
    widths = layer.rects[:, 2] - layer.rects[:, 0]
    cut = (layer.uvs[:, 2] - layer.uvs[:, 0]) * page.width
    shown = widths > 0
    return float(np.median(cut[shown] / widths[shown])) if shown.any() else 1.0


class GuiPass(RenderPass):
    name = "gui"

    def __init__(self) -> None:
        self._quads = InstancedQuads(_CORNERS, "4f 4f 4f", ("in_rect", "in_uv", "in_color"))

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        if not queue.gui.layers:
            return
        ctx = renderer.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        size = target.size
        try:
            for layer in queue.gui.layers:
                if len(layer.rects):
                    self._draw_layer(renderer, target, layer, size)
        finally:
            target.scissor = None
            ctx.disable(moderngl.BLEND)
            ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)

    def _draw_layer(self, renderer, target, layer: QuadLayer | TextLayer, size) -> None:
        if isinstance(layer, TextLayer):
            program, rows = self._text(renderer, layer)
        else:
            preview = renderer.outputs.previews.get(id(layer))
            program = renderer.shaders.get("gui", **({"ENCODED": 1} if preview else {}))
            rows = instance_rows(layer.rects, layer.uvs, layer.colors)
            set_uniform(program, "u_texture", TEXTURE_UNIT)
            (preview or renderer.textures.get(layer.texture)).use(TEXTURE_UNIT)
        set_uniform(program, "u_viewport", (float(size[0]), float(size[1])))
        target.scissor = _scissor(layer.clip, size)
        self._quads.draw(renderer.ctx, program, rows)
        renderer.count_draw(2 * len(rows), 4 * len(rows))

    def _text(self, renderer, layer: TextLayer) -> tuple[moderngl.Program, np.ndarray]:
        style, font = layer.style, layer.font
        program = renderer.shaders.get("gui", **({"SDF": 1} if font.sdf else {"TEXT": 1}))
        colors = np.tile(np.asarray(style.color, dtype=np.float32), (len(layer.rects), 1))
        set_uniform(program, "u_texture", TEXTURE_UNIT)
        renderer.textures.get(font.pages[layer.page], srgb=False).use(TEXTURE_UNIT)
        if font.sdf:
            page = font.pages[layer.page]
            scale = atlas_pixels_per_screen_pixel(layer)
            dx, dy = style.shadow_offset
            shadow = (dx * scale / page.width, -dy * scale / page.height)
            for name, value in (
                ("u_width", style.width),
                ("u_edge", style.edge),
                ("u_outline_width", style.outline_width),
                ("u_outline_color", tuple(style.outline_color)),
                ("u_shadow_offset", shadow),
                ("u_shadow_color", tuple(style.shadow_color)),
                ("u_glow_width", style.glow_width),
                ("u_glow_color", tuple(style.glow_color)),
            ):
                set_uniform(program, name, value)
        return program, instance_rows(layer.rects, layer.uvs, colors)

    def release(self) -> None:
        self._quads.release()


def _scissor(clip, size) -> tuple[int, int, int, int] | None:
    """A clip rectangle (window pixels, top-left origin) as GL's scissor box."""
    if clip is None:
        return None
    left, top, right, bottom = clip
    return (int(left), int(size[1] - bottom), int(right - left), int(bottom - top))
