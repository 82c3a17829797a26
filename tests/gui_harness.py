"""A fake world with the GUI's two systems and a small font of known metrics, for the GUI's
tests (test_gui, test_lifetime)."""

from __future__ import annotations

import numpy as np

from engine.assets.font import Font, Glyph
from engine.assets.mesh import ImageData
from engine.components.gui import GuiNode
from engine.extraction import ExtractionSchedule
from engine.gui import Rect
from engine.gui.state import GuiState
from engine.resources import Input
from engine.systems.gui import GuiRenderSystem, GuiSystem
from engine.testing import make_world, tick

PAGE0 = ImageData(np.zeros((64, 128, 4), dtype=np.uint8))
PAGE1 = ImageData(np.zeros((32, 64, 4), dtype=np.uint8))


def glyph(char, x, w, h, xo, yo, adv, page=0):
    return Glyph(ord(char), x, 0, w, h, xo, yo, adv, page)


def fake_font(fallback: bool = True, space: bool = True) -> Font:
    """size 10, lines 12 apart; A and B kern by -1; C sits on the second page."""
    glyphs = [
        glyph("A", 0, 6, 8, 1, 2, 7),
        glyph("B", 8, 5, 8, 0, 2, 6),
        glyph("C", 16, 6, 9, 0, 1, 7, page=1),
    ]
    if space:
        glyphs.append(glyph(" ", 0, 0, 0, 0, 0, 3))
    if fallback:
        glyphs.append(glyph("?", 24, 5, 8, 0, 2, 6))
    return Font(
        face="fake",
        size=10,
        line_height=12,
        base=9,
        pages=[PAGE0, PAGE1],
        glyphs={g.id: g for g in glyphs},
        kerning={(ord("A"), ord("B")): -1},
    )


FONT = fake_font()


class Gui:
    """A fake world with the GUI's two systems; the mouse in GUI pixels (top-left)."""

    def __init__(self, size=(400, 300), **render) -> None:
        self.world = make_world(size)
        self.gui = GuiSystem(font_provider=lambda: FONT)
        self.render = GuiRenderSystem(font_provider=lambda: FONT, caret_blink=0, **render)
        self.schedule = ExtractionSchedule([self.gui, self.render])
        self.input = self.world.resource(Input)

    def node(self, place, *widgets, parent=None, order=0, visible=True, blocks=None) -> int:
        node = GuiNode(place, parent=parent, order=order, visible=visible, blocks_mouse=blocks)
        return self.world.create_entity(node, *widgets)

    def mouse(self, x, y) -> None:
        self.input.mouse_x, self.input.mouse_y = x, y  # the GUI's and the Input's pixels

    @property
    def state(self) -> GuiState:
        return self.world.resource(GuiState)

    def rect(self, entity) -> Rect:
        return self.state.rect(entity)

    def frame(self, step=None):
        """One rendered frame: the input stage, one fixed step (``step`` systems, or only the
        Input's end of step), then the rest of the frame's queue."""
        self.schedule.run_input(self.world)
        if step is None:
            self.input.end_frame()
        else:
            tick(self.world, step)
        return self.schedule.run(self.world)

    def click(self, x, y):
        self.mouse(x, y)
        self.press()
        self.release()

    def press(self, button="left"):
        self.input.mouse_buttons.add(button)
        return self.frame()

    def release(self, button="left"):
        self.input.mouse_buttons.discard(button)
        return self.frame()
