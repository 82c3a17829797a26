"""``python -m engine.viewer --font FILE.fnt --text STRING``: a font checked by eye.

The string is set at a few sizes, each line plain; a distance-field font also shows it
outlined and with a drop shadow, and large, where it must stay crisp. Headless it renders
one frame and writes the screenshot, as the model viewer does.
"""

from __future__ import annotations

from engine.assets.font import Font
from engine.components import GuiNode, GuiPanel, TextLabel
from engine.gui.layout import Place
from engine.gui.style import TextStyle
from engine.gui.text_layout import font_scale
from engine.resources import Environment

BACKGROUND = (0.16, 0.18, 0.22)
SIZES = (14.0, 24.0, 40.0)
BIG = 96.0
MARGIN = 16.0


def font_lines(font: Font, text: str) -> list[tuple[float, TextStyle, str]]:
    """(size, style, caption) of each line the preview shows."""
    lines = [(size, TextStyle(), f"{size:g} px") for size in SIZES]
    if font.sdf:
        outlined = TextStyle(outline_width=0.15, outline_color=(0.05, 0.05, 0.1, 1.0))
        shadowed = TextStyle(color=(1.0, 0.85, 0.35, 1.0), shadow_offset=(3.0, 3.0))
        lines += [(SIZES[-1], outlined, "outline"), (SIZES[-1], shadowed, "shadow")]
        lines.append((BIG, TextStyle(outline_width=0.08), f"{BIG:g} px"))
    return lines


def build_font_scene(app, font: Font, text: str) -> None:
    """Labels of ``text`` in ``font`` down the window, each with a small caption."""
    world = app.world
    env = world.resource(Environment)
    env.fog_color, env.fog_density = BACKGROUND, 0.0
    world.create_entity(GuiNode(Place.fill()), GuiPanel(color=(*BACKGROUND, 1.0)))
    y = MARGIN
    caption = TextStyle(color=(0.6, 0.65, 0.7, 1.0))
    for size, style, note in font_lines(font, text):
        height = font_scale(font, size) * font.line_height  # a size=0 font is legal
        world.create_entity(
            GuiNode(Place(MARGIN, y, "100%-96", height)),
            TextLabel(text, font=font, size_px=size, style=style),
        )
        world.create_entity(
            GuiNode(Place(MARGIN, y, 72, 14, anchor="top_right")),
            TextLabel(note, size_px=12.0, style=caption, align="right"),
        )
        y += height + 6.0
