"""GUI components: data run by ``engine.systems.gui`` (no GL; a button only picks its look).

Every GUI entity has a :class:`GuiNode`: where it sits (a ``Place`` in its parent's
rectangle, the window for a root), its ``parent`` entity, its ``order`` among its siblings
and whether it is ``visible`` (a hidden node hides everything below it). Beside the node, one
widget says what it is:

- :class:`GuiGroup`: a container, drawn as nothing (children place themselves in it);
- :class:`GuiPanel` / :class:`GuiImage`: a coloured or textured rectangle;
- :class:`TextLabel`: text;
- :class:`GuiButton`: a rectangle with a label that looks released, hovered or pressed and
  is clicked by a press and a release both inside it;
- :class:`TextBox`: one line of editable text, focused by a click;
- :class:`PreviewWindow`: a model seen from a camera of its own, drawn by the render side.

Parents draw before children, siblings by ``order`` (then by entity). Fonts left None are
the system's default font (``GuiSystem(font_provider=...)``).

    world.create_entity(GuiNode(Place(10, 10, 160, 40, anchor="top_right")),
                        GuiButton("Quit", on_click=lambda entity: app.stop()))
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from engine.assets.font import Font
from engine.assets.mesh import ImageData
from engine.gui.layout import Place
from engine.gui.style import TextStyle

Color = tuple[float, float, float, float]
UVRect = tuple[float, float, float, float]
FULL_UVS: UVRect = (0.0, 0.0, 1.0, 1.0)


@dataclass(eq=False, slots=True)
class GuiNode:
    """A GUI element's place in the tree. ``blocks_mouse`` says whether the mouse over it
    belongs to the GUI (its buttons and scroll taken from the Input, so the camera does not
    move): None for the widget's own default (yes for panels, images, buttons, text boxes and
    previews; no for groups and labels)."""

    place: Place = field(default_factory=Place)
    parent: int | None = None
    order: float = 0
    visible: bool = True
    blocks_mouse: bool | None = None


@dataclass(eq=False, slots=True)
class GuiGroup:
    """A container; ``clip`` cuts its descendants to its rectangle."""

    clip: bool = False


@dataclass(eq=False, slots=True)
class Look:
    """How a rectangle is drawn: ``color`` (sRGB + alpha) multiplying ``texture``'s cut
    ``uvs`` (u0, v0, u1, v1, v down; a plain colour when None); ``text_color``, when given,
    recolours the label drawn on it."""

    color: Color = (1.0, 1.0, 1.0, 1.0)
    texture: ImageData | None = None
    uvs: UVRect = FULL_UVS
    text_color: Color | None = None


@dataclass(eq=False, slots=True)
class GuiPanel:
    """A rectangle of ``color``, textured by ``texture`` (cut to ``uvs``) when given."""

    color: Color = (0.1, 0.1, 0.12, 0.8)
    texture: ImageData | None = None
    uvs: UVRect = FULL_UVS


@dataclass(eq=False, slots=True)
class GuiImage:
    """``texture`` (cut to ``uvs``) tinted by ``color``."""

    texture: ImageData | None = None
    color: Color = (1.0, 1.0, 1.0, 1.0)
    uvs: UVRect = FULL_UVS


@dataclass(eq=False, slots=True)
class TextLabel:
    """``text`` in ``font`` (None: the default font) at ``size_px``, shaded by ``style``.
    ``max_width`` (pixels) wraps lines at spaces, None never; ``align`` ("left", "centre",
    "right") places each line and the block in the node's rectangle, ``valign`` ("top",
    "centre", "bottom") the block."""

    text: str = ""
    font: Font | None = None
    size_px: float = 16.0
    style: TextStyle = field(default_factory=TextStyle)
    max_width: float | None = None
    align: str = "left"
    valign: str = "top"
    line_spacing: float = 1.0


def _released() -> Look:
    return Look((0.22, 0.24, 0.28, 0.9))


def _hover() -> Look:
    return Look((0.30, 0.33, 0.40, 0.95))


def _pressed() -> Look:
    return Look((0.14, 0.15, 0.18, 1.0))


def _disabled() -> Look:
    return Look((0.2, 0.2, 0.2, 0.5), text_color=(0.6, 0.6, 0.6, 1.0))


@dataclass(eq=False, slots=True)
class GuiButton:
    """A clickable rectangle with a centred ``label``.

    It looks ``released``, ``hover`` (the mouse over it), ``pressed`` (pressed inside it and
    the mouse still over it) or ``disabled`` (not ``enabled``). A click is a left press and
    release both inside it: GuiSystem then calls ``on_click(entity)``, adds one to
    ``clicks`` and sets ``clicked`` for that frame (cleared the next frame), so a system can
    poll it instead. ``state`` is the look it has now (GuiSystem writes it).
    """

    label: str = ""
    on_click: Callable[[int], object] | None = None
    enabled: bool = True
    released: Look = field(default_factory=_released)
    hover: Look = field(default_factory=_hover)
    pressed: Look = field(default_factory=_pressed)
    disabled: Look = field(default_factory=_disabled)
    font: Font | None = None
    size_px: float = 16.0
    style: TextStyle = field(default_factory=TextStyle)
    clicked: bool = False
    clicks: int = 0
    state: str = "released"

    def look(self, state: str | None = None) -> Look:
        return getattr(self, state or self.state)


def _box_look() -> Look:
    return Look((0.08, 0.08, 0.1, 0.85))


def _box_focused() -> Look:
    return Look((0.12, 0.12, 0.16, 0.95))


@dataclass(eq=False, slots=True)
class TextBox:
    """One line of editable ``text``, at most ``max_length`` characters (None: any).

    A click on it gives it the keyboard focus (``focused``; a click anywhere else takes it
    away, and so does escape); setting ``focused`` from a script does the same. While
    focused it takes the typed text and keys from the Input: characters go in at ``caret``
    (a character index; None: the end), backspace and delete remove, left, right, home and
    end move the caret, enter calls ``on_enter(entity, text)`` and sets ``entered`` for the
    frame. ``placeholder`` shows, in ``placeholder_style``, while ``text`` is empty.
    """

    text: str = ""
    max_length: int | None = None
    focused: bool = False
    caret: int | None = None
    placeholder: str = ""
    on_enter: Callable[[int, str], object] | None = None
    enabled: bool = True
    font: Font | None = None
    size_px: float = 16.0
    style: TextStyle = field(default_factory=TextStyle)
    placeholder_style: TextStyle = field(
        default_factory=lambda: TextStyle(color=(1.0, 1.0, 1.0, 0.45))
    )
    look: Look = field(default_factory=_box_look)
    focused_look: Look = field(default_factory=_box_focused)
    caret_color: Color = (1.0, 1.0, 1.0, 1.0)
    caret_width: float = 2.0
    padding: float = 6.0
    entered: bool = False


@dataclass(eq=False, slots=True)
class PreviewWindow:
    """A live view of ``model`` (a ``Model``) or of ``entity``'s look, drawn into the
    node's rectangle from a camera ``distance`` metres away at ``yaw``/``pitch`` degrees,
    turning ``spin`` degrees a second, over ``background``. ``size`` is the image's pixels
    (None: the rectangle's). The render side draws it into a target of its own and shows it
    where the GUI frame's placeholder layer is (``GuiFrame.previews``)."""

    model: object | None = None
    entity: int | None = None
    distance: float = 3.0
    yaw: float = 30.0
    pitch: float = -15.0
    spin: float = 0.0
    size: tuple[int, int] | None = None
    background: Color = (0.0, 0.0, 0.0, 0.0)
