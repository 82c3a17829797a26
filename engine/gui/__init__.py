"""The GUI's plain parts (no GL, no world): placing rectangles against their parent
(:mod:`engine.gui.layout`), laying out text in a font (:mod:`engine.gui.text_layout`) and
how it is shaded (:mod:`engine.gui.style`, which the components and the frame both use).

The widgets are components (``engine.components.gui``); ``engine.systems.gui`` runs them:
``GuiSystem`` (hit tests, focus, typing, in the "input" stage) and ``GuiRenderSystem``
(the frame's ``gui`` section, built by :mod:`engine.gui.draw`).
"""

from engine.gui.layout import Place, Rect
from engine.gui.text_layout import caret_positions, layout_text

__all__ = ["Place", "Rect", "caret_positions", "layout_text"]
