"""The GUI's part of the render queue: rectangles and text in window pixels, plain arrays.

Coordinates are pixels from the window's top-left corner, y down, as the GUI lays things
out; the pass maps them with an orthographic projection. Layers draw in list order (each
later one over the ones before), every layer in one draw: quads of one texture, or the
glyphs of one label (one font page). Colours are sRGB with alpha, as materials take them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.assets.font import Font
from engine.assets.mesh import ImageData
from engine.gui.style import TextStyle


@dataclass(eq=False, slots=True)
class QuadLayer:
    """Rectangles ``rects`` (N, 4: left, top, right, bottom) with texture coordinates
    ``uvs`` (N, 4: u0, v0 at the top left, u1, v1; v down the image) and ``colors`` (N, 4)
    multiplying ``texture`` (white when None); ``clip`` (left, top, right, bottom) limits
    them, None for the whole window."""

    rects: np.ndarray
    uvs: np.ndarray
    colors: np.ndarray
    texture: ImageData | None = None
    clip: tuple[float, float, float, float] | None = None


@dataclass(eq=False, slots=True)
class TextLayer:
    """One label's glyphs from one page of ``font``: ``rects`` (N, 4) in window pixels and
    ``uvs`` (N, 4: u0, v0, u1, v1, v down the page), drawn in ``style``."""

    font: Font
    page: int
    rects: np.ndarray
    uvs: np.ndarray
    style: TextStyle = field(default_factory=TextStyle)
    clip: tuple[float, float, float, float] | None = None


@dataclass(eq=False, slots=True)
class GuiFrame:
    """Everything the GUI draws this frame, bottom layer first; ``previews`` are the entity
    previews whose images some QuadLayer shows (drawn by a pre pass into their own
    targets)."""

    layers: list[QuadLayer | TextLayer] = field(default_factory=list)
    previews: list[object] = field(default_factory=list)


@dataclass(eq=False, slots=True)
class PreviewView:
    """A preview window's own little scene: ``queue`` (its camera, the sun, its model's
    batches) drawn into a ``size`` image by the preview pass, which the GUI pass shows
    where it reaches ``layer``. ``key`` (the window's GUI node) keeps its target between
    frames."""

    key: int
    layer: QuadLayer
    size: tuple[int, int]
    queue: object  # a RenderQueue (engine.frame.queue imports this module)
