"""How the demo's interface looks: one set of margins, colours and text styles, and the
little builders that make its panels, labels and buttons with them.

Panels are dark and translucent, so the scene shows through; text is near white with a
thin dark outline and a soft drop shadow, readable over sky and snow alike.
"""

from __future__ import annotations

from engine.components.gui import GuiButton, GuiNode, GuiPanel, Look, TextBox, TextLabel
from engine.gui.layout import Place
from engine.gui.style import TextStyle
from engine.world import World

MARGIN = 12  # from the window's edges
PAD = 10  # inside a panel
GAP = 6  # between rows
ROW = 30  # a button's or a text box's height
TEXT_PX = 15.0
SMALL_PX = 13.0
LINE = 18  # a line of TEXT_PX text

PANEL = (0.05, 0.06, 0.08, 0.62)
TEXT = (0.95, 0.96, 0.98, 1.0)
DIM = (0.72, 0.76, 0.82, 1.0)
ACCENT = (1.0, 0.83, 0.45, 1.0)
WARN = (1.0, 0.55, 0.42, 1.0)


def style(color=TEXT) -> TextStyle:
    """Text in ``color`` with a thin outline and a soft shadow down and to the right."""
    return TextStyle(
        color=color,
        outline_width=0.06,
        outline_color=(0.0, 0.0, 0.0, 0.55),
        shadow_offset=(1.0, 1.5),
        shadow_color=(0.0, 0.0, 0.0, 0.55),
    )


def button_looks() -> dict[str, Look]:
    """A button's four looks (fresh objects: a script may recolour one button's)."""
    return {
        "released": Look((0.20, 0.23, 0.28, 0.85)),
        "hover": Look((0.28, 0.33, 0.41, 0.92)),
        "pressed": Look((0.12, 0.14, 0.17, 0.95)),
        "disabled": Look((0.18, 0.18, 0.18, 0.55), text_color=(0.55, 0.55, 0.55, 1.0)),
    }


def panel(world: World, place: Place, parent: int | None = None, **node) -> int:
    """A translucent panel."""
    return world.create_entity(GuiNode(place, parent=parent, **node), GuiPanel(PANEL))


def label(
    world: World,
    place: Place,
    text: str,
    parent: int | None = None,
    color=TEXT,
    size_px: float = TEXT_PX,
    **text_options,
) -> int:
    """A label in the interface's text style (labels let the mouse through)."""
    return world.create_entity(
        GuiNode(place, parent=parent),
        TextLabel(text, size_px=size_px, style=style(color), **text_options),
    )


def button(world: World, place: Place, text: str, on_click, parent: int | None = None) -> int:
    """A button in the interface's looks."""
    return world.create_entity(
        GuiNode(place, parent=parent),
        GuiButton(text, on_click=on_click, size_px=TEXT_PX, style=style(), **button_looks()),
    )


def text_box(world: World, place: Place, text: str, on_enter, parent: int | None = None) -> int:
    """A one-line text box in the interface's looks."""
    return world.create_entity(
        GuiNode(place, parent=parent),
        TextBox(
            text,
            max_length=9,
            placeholder="a whole number",
            on_enter=on_enter,
            size_px=TEXT_PX,
            style=style(),
            placeholder_style=style((1.0, 1.0, 1.0, 0.45)),
            look=Look((0.02, 0.02, 0.03, 0.75)),
            focused_look=Look((0.06, 0.07, 0.10, 0.92)),
            caret_color=ACCENT,
            padding=6.0,  # the line (18 px) fits the 30 px box inside it
        ),
    )
