"""Widgets -> the frame's GUI layers: what GuiRenderSystem draws for each kind of widget.

Nodes are drawn in the layout's draw order (parents before children, siblings by order); an
entity's widgets in the order panel, image, button, text box, label, preview. Each piece
is a quad or a run of glyphs, and goes in a layer: the last layer with the same texture (or
font page and style) and clip, when nothing in a layer after that one overlaps it (so
drawing it earlier changes nothing), else a new one. A hundred buttons are then two layers, their
rectangles and their labels, not two hundred.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from engine.assets.font import Font
from engine.assets.mesh import ImageData
from engine.components.gui import (
    FULL_UVS,
    GuiButton,
    GuiImage,
    GuiPanel,
    PreviewWindow,
    TextBox,
    TextLabel,
)
from engine.frame.gui import GuiFrame, QuadLayer, TextLayer
from engine.gui.layout import Rect, clip_or_none
from engine.gui.state import GuiLayout, GuiState
from engine.gui.style import TextStyle
from engine.gui.text_layout import (
    TextBounds,
    caret_positions,
    font_scale,
    layout_text,
    normal_align,
)
from engine.world import World

VALIGNS = ("top", "centre", "bottom")
_WHITE = (1.0, 1.0, 1.0, 1.0)


@dataclass(eq=False, slots=True)
class PreviewDraw:
    """A PreviewWindow to draw this frame: ``entity`` (its GUI node) shows ``preview``
    (model or entity, camera distance and angles) in ``rect``, at ``size`` pixels. ``layer``
    is its placeholder in ``GuiFrame.layers``, a white quad with no texture: the render side
    draws the preview into a target of its own and binds that image when it reaches this
    layer."""

    entity: int
    preview: PreviewWindow
    rect: Rect
    size: tuple[int, int]
    layer: QuadLayer
    clip: tuple[float, float, float, float] | None = None


class LayerBuilder:
    """Collects quads and glyph runs into as few layers as keep the drawing the same.

    A piece joins the last layer of its kind (texture, or font page and style, and clip)
    when nothing drawn in a layer after that one overlaps it. Overlap is read off a grid of
    ``cell`` pixel squares over ``window``, each holding the last layer that drew in it: a
    conservative test (pieces sharing a square count as overlapping), so the order seen on
    screen never changes; a piece outside the window counts as on its nearest edge.
    """

    def __init__(
        self,
        merge: bool = True,
        window: tuple[float, float] = (1280, 720),
        cell: int = 2,
        grid: np.ndarray | None = None,
    ) -> None:
        self.merge = merge
        self.cell = cell
        self.grid = overlap_grid(window, cell, grid)
        self._last: dict[tuple, int] = {}
        self._parts: list[list] = []
        self._heads: list[dict] = []

    def _cells(self, box, clip) -> tuple[slice, slice]:
        left, top, right, bottom = box
        if clip is not None:
            left, top = max(left, clip[0]), max(top, clip[1])
            right, bottom = min(right, clip[2]), min(bottom, clip[3])
        rows, columns = self.grid.shape
        c = self.cell
        x0 = min(max(math.floor(left / c), 0), columns - 1)
        y0 = min(max(math.floor(top / c), 0), rows - 1)
        x1 = min(max(math.ceil(right / c), x0 + 1), columns)
        y1 = min(max(math.ceil(bottom / c), y0 + 1), rows)
        return slice(y0, y1), slice(x0, x1)

    def _slot(self, key: tuple, box, clip, head: dict) -> list:
        cells = self._cells(box, clip)
        found = self._last.get(key) if self.merge else None
        if found is None or int(self.grid[cells].max()) > found:
            found = len(self._parts)
            self._parts.append([])
            self._heads.append(head)
            if key is not None:
                self._last[key] = found
        self.grid[cells] = found  # never below what the cells held: found is past it
        return self._parts[found]

    def quad(
        self,
        rect: tuple[float, ...],
        color: tuple[float, ...],
        texture: ImageData | None = None,
        uvs: tuple[float, ...] = FULL_UVS,
        clip: tuple[float, float, float, float] | None = None,
    ) -> None:
        if rect[2] <= rect[0] or rect[3] <= rect[1] or color[3] <= 0.0:
            return
        key = ("quad", 0 if texture is None else id(texture), clip)
        head = {"kind": "quad", "texture": texture, "clip": clip}
        self._slot(key, rect, clip, head).append((tuple(rect), tuple(uvs), tuple(color)))

    def glyphs(
        self,
        font: Font,
        run: GlyphRun,
        offset: tuple[float, float],
        style: TextStyle,
        clip: tuple[float, float, float, float] | None = None,
    ) -> None:
        """A run of glyphs of one page, moved by ``offset`` pixels."""
        x, y = offset
        b = run.box
        box = (b[0] + x, b[1] + y, b[2] + x, b[3] + y)
        key = ("text", id(font), run.page, style, clip)
        head = {"kind": "text", "font": font, "page": run.page, "style": style, "clip": clip}
        self._slot(key, box, clip, head).append((run, x, y))

    def alone(self, layer: QuadLayer) -> None:
        """A layer of its own that nothing joins (a preview's placeholder)."""
        r = layer.rects
        box = (
            float(r[:, 0].min()),
            float(r[:, 1].min()),
            float(r[:, 2].max()),
            float(r[:, 3].max()),
        )
        self._slot(None, box, layer.clip, {"kind": "layer", "layer": layer})

    def layers(self) -> list[QuadLayer | TextLayer]:
        out: list[QuadLayer | TextLayer] = []
        for head, parts in zip(self._heads, self._parts, strict=True):
            if head["kind"] == "layer":
                out.append(head["layer"])
            elif head["kind"] == "quad":
                rects, uvs, colors = zip(*parts, strict=True)
                out.append(
                    QuadLayer(
                        rects=np.array(rects, dtype=np.float32),
                        uvs=np.array(uvs, dtype=np.float32),
                        colors=np.array(colors, dtype=np.float32),
                        texture=head["texture"],
                        clip=head["clip"],
                    )
                )
            else:
                runs = [p[0] for p in parts]
                offsets = np.array([(p[1], p[2], p[1], p[2]) for p in parts], dtype=np.float32)
                counts = [len(run.rects) for run in runs]
                rects = np.concatenate([run.rects for run in runs])
                rects += np.repeat(offsets, counts, axis=0)
                out.append(
                    TextLayer(
                        font=head["font"],
                        page=head["page"],
                        rects=rects,
                        uvs=np.concatenate([run.uvs for run in runs]),
                        style=head["style"],
                        clip=head["clip"],
                    )
                )
        return out


def overlap_grid(
    window: tuple[float, float], cell: int, reuse: np.ndarray | None = None
) -> np.ndarray:
    """LayerBuilder's grid of ``cell`` pixel squares over ``window``, all empty (-1):
    ``reuse`` when it has that shape. A frame's grid is 0.9 MiB at 1280x720, and making a
    new one every frame was the largest transient allocation of the demo's frame."""
    shape = (max(math.ceil(window[1] / cell), 1), max(math.ceil(window[0] / cell), 1))
    if reuse is None or reuse.shape != shape:
        return np.full(shape, -1, dtype=np.int32)
    reuse.fill(-1)
    return reuse


@dataclass(frozen=True, slots=True)
class GlyphRun:
    """A laid-out text's glyphs on one font page, block-relative, with their bounding box."""

    page: int
    rects: np.ndarray
    uvs: np.ndarray
    box: tuple[float, float, float, float]


def glyph_runs(rects: np.ndarray, uvs: np.ndarray, pages: np.ndarray) -> list[GlyphRun]:
    """layout_text's arrays split by page."""
    if not len(rects):
        return []
    split = [int(pages[0])] if pages[0] == pages[-1] and (pages == pages[0]).all() else None
    runs = []
    for page in split or np.unique(pages).tolist():
        on = slice(None) if split else pages == page
        r = np.ascontiguousarray(rects[on], dtype=np.float32)
        box = (
            float(r[:, 0].min()),
            float(r[:, 1].min()),
            float(r[:, 2].max()),
            float(r[:, 3].max()),
        )
        runs.append(GlyphRun(int(page), r, np.ascontiguousarray(uvs[on], dtype=np.float32), box))
    return runs


def _normal_valign(valign: str) -> str:
    name = {"center": "centre", "middle": "centre"}.get(valign, valign)
    if name not in VALIGNS:
        raise ValueError(f"unknown vertical align {valign!r}; expected one of {VALIGNS}")
    return name


def _intersect(clip, rect) -> tuple[float, float, float, float]:
    base = clip if clip is not None else (-math.inf, -math.inf, math.inf, math.inf)
    return tuple(Rect(*base).intersect(rect))  # type: ignore[return-value]


class GuiDrawer:
    """Builds a frame's GuiFrame from the world's widgets (GuiRenderSystem's body); keeps
    laid-out text across frames.

    The cache has two generations: what this frame laid out, and what the last one did.
    Each build starts a new one, so a text drawn in neither is dropped: a label that changes
    every frame (a clock, a frame counter) keeps two layouts, where a cache bounded by
    entries alone filled with thousands of stale ones before it was cleared.
    """

    def __init__(self, merge: bool = True, caret_blink: float = 0.5) -> None:
        self.merge = merge
        self.caret_blink = caret_blink
        self._layouts: dict[tuple, tuple] = {}  # laid out (or reused) this frame
        self._last_frame: dict[tuple, tuple] = {}
        self._grid: np.ndarray | None = None  # the layer builder's, kept across frames

    def layout(self, font, text, size_px, max_width=None, align="left", line_spacing=1.0):
        # The font's glyphs are in the key (and held by the entry, so their id stays theirs):
        # a hot reload gives a font new glyphs in place.
        glyphs = font.glyphs
        key = (font, id(glyphs), text, float(size_px), max_width, align, float(line_spacing))
        found = self._layouts.get(key)
        if found is None:
            found = self._last_frame.get(key)
            if found is None:
                rects, uvs, pages, bounds = layout_text(
                    font, text, size_px, max_width, align, line_spacing
                )
                found = ((bounds, glyph_runs(rects, uvs, pages)), glyphs)
            self._layouts[key] = found
        return found[0]

    def build(
        self,
        world: World,
        layout: GuiLayout,
        state: GuiState,
        default_font: Font | None,
        time: float = 0.0,
    ) -> GuiFrame:
        self._last_frame, self._layouts = self._layouts, {}
        kinds = {
            kind: dict(world.get_component(kind))
            for kind in (GuiPanel, GuiImage, GuiButton, TextBox, TextLabel, PreviewWindow)
        }
        builder = LayerBuilder(
            self.merge, (layout.window.width, layout.window.height), grid=self._grid
        )
        self._grid = builder.grid
        previews: list[PreviewDraw] = []
        entities = layout.entities.tolist()
        rects = layout.rects.tolist()
        clipped = np.isfinite(layout.clips).any(axis=1)
        for pos in np.flatnonzero(layout.shown).tolist():
            entity = entities[pos]
            rect = Rect(*rects[pos])
            clip = clip_or_none(layout.clips[pos]) if clipped[pos] else None
            if clip is not None and (clip[2] <= clip[0] or clip[3] <= clip[1]):
                continue  # clipped away entirely
            panel = kinds[GuiPanel].get(entity)
            if panel is not None:
                builder.quad(rect, panel.color, panel.texture, panel.uvs, clip)
            image = kinds[GuiImage].get(entity)
            if image is not None:
                builder.quad(rect, image.color, image.texture, image.uvs, clip)
            button = kinds[GuiButton].get(entity)
            if button is not None:
                self._button(builder, button, rect, clip, default_font)
            box = kinds[TextBox].get(entity)
            if box is not None:
                self._text_box(builder, entity, box, rect, clip, state, default_font, time)
            label = kinds[TextLabel].get(entity)
            if label is not None:
                font = label.font or default_font
                if font is not None and label.text:
                    self._text(
                        builder,
                        font,
                        label.text,
                        label.size_px,
                        label.style,
                        rect,
                        clip,
                        label.align,
                        label.valign,
                        label.max_width,
                        label.line_spacing,
                    )
            preview = kinds[PreviewWindow].get(entity)
            if preview is not None:
                previews.append(self._preview(builder, entity, preview, rect, clip))
        for gone in [e for e in state.scroll if e not in kinds[TextBox]]:
            del state.scroll[gone]  # text boxes deleted (or taken off their entity)
        return GuiFrame(layers=builder.layers(), previews=list(previews))

    def _text(
        self,
        builder,
        font,
        text,
        size_px,
        style,
        rect: Rect,
        clip,
        align="left",
        valign="top",
        max_width=None,
        line_spacing=1.0,
        origin=None,
    ) -> TextBounds:
        bounds, runs = self.layout(font, text, size_px, max_width, align, line_spacing)
        if origin is None:
            ax = {"left": 0.0, "centre": 0.5, "right": 1.0}[normal_align(align)]
            ay = {"top": 0.0, "centre": 0.5, "bottom": 1.0}[_normal_valign(valign)]
            x = math.floor(rect.left + ax * (rect.width - bounds.width) + 0.5)
            y = math.floor(rect.top + ay * (rect.height - bounds.height) + 0.5)
        else:
            x, y = origin
        for run in runs:
            builder.glyphs(font, run, (x, y), style, clip)
        return bounds

    def _button(self, builder, button: GuiButton, rect: Rect, clip, default_font) -> None:
        look = button.look("disabled" if not button.enabled else button.state)
        builder.quad(rect, look.color, look.texture, look.uvs, clip)
        font = button.font or default_font
        if font is not None and button.label:
            style = button.style
            if look.text_color is not None:
                style = replace(style, color=look.text_color)
            self._text(
                builder, font, button.label, button.size_px, style, rect, clip, "centre", "centre"
            )

    def _text_box(
        self,
        builder,
        entity,
        box: TextBox,
        rect: Rect,
        clip,
        state: GuiState,
        default_font,
        time: float,
    ) -> None:
        focused = box.focused and state.focused == entity
        look = box.focused_look if focused else box.look
        builder.quad(rect, look.color, look.texture, look.uvs, clip)
        font = box.font or default_font
        if font is None:
            return
        inner = rect.inset(box.padding)
        inner_clip = _intersect(clip, inner)
        line = font.line_height * font_scale(font, box.size_px)
        positions = caret_positions(font, box.text, box.size_px)
        caret = len(box.text) if box.caret is None else min(max(box.caret, 0), len(box.text))
        scroll = state.scroll.get(entity, 0.0)
        room = max(inner.width - box.caret_width, 0.0)
        caret_x = float(positions[caret])
        scroll = min(max(scroll, caret_x - room), caret_x)
        scroll = max(0.0, min(scroll, max(float(positions[-1]) - room, 0.0)))
        state.scroll[entity] = scroll
        x = math.floor(inner.left - scroll + 0.5)
        y = math.floor(inner.top + (inner.height - line) / 2 + 0.5)
        if box.text:
            self._text(
                builder, font, box.text, box.size_px, box.style, inner, inner_clip, origin=(x, y)
            )
        elif box.placeholder:
            self._text(
                builder,
                font,
                box.placeholder,
                box.size_px,
                box.placeholder_style,
                inner,
                inner_clip,
                origin=(x, y),
            )
        blink = self.caret_blink
        if focused and (blink <= 0 or ((time - state.caret_since) % (2 * blink)) < blink):
            left = x + caret_x
            caret_clip = _intersect(clip, rect)
            builder.quad(
                (left, y, left + box.caret_width, y + line), box.caret_color, clip=caret_clip
            )

    @staticmethod
    def _preview(builder, entity: int, preview: PreviewWindow, rect: Rect, clip) -> PreviewDraw:
        layer = QuadLayer(
            rects=np.array([rect], dtype=np.float32),
            uvs=np.array([FULL_UVS], dtype=np.float32),
            colors=np.array([_WHITE], dtype=np.float32),
            texture=None,
            clip=clip,
        )
        size = preview.size or (max(round(rect.width), 1), max(round(rect.height), 1))
        builder.alone(layer)
        return PreviewDraw(entity, preview, rect, (int(size[0]), int(size[1])), layer, clip)
