"""How text is shaded: a label's style, which the GUI components hold and the frame's text
layers carry to the pass. Its own module so that neither of those imports the other."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class TextStyle:
    """How a label's glyphs are shaded. SDF fonts use every field: ``width`` is where the
    edge lies in the distance field (0.5: the glyph's outline as drawn); ``edge`` is softness
    added to the pixel-wide anti-aliasing the shader does anyway; then an outline, a glow
    and a drop shadow, each with its colour (sRGB + alpha) and its width in the field's
    units (``outline_width`` 0.1: a tenth of the distance range) or offset in pixels
    (``shadow_offset``). Bitmap fonts take ``color`` only."""

    color: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    width: float = 0.5
    edge: float = 0.02
    outline_width: float = 0.0
    outline_color: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    shadow_offset: tuple[float, float] = (0.0, 0.0)
    shadow_color: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.6)
    glow_width: float = 0.0
    glow_color: tuple[float, float, float, float] = (1.0, 0.9, 0.5, 0.6)
