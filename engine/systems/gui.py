"""The GUI's systems: input (hit tests, press and click, focus, typing) and the frame's
``gui`` section.

``GuiSystem`` runs in the "input" stage, once a rendered frame before the fixed steps: it
resolves the tree (``GuiState.layout``), finds what the mouse is over, presses, clicks and
focuses, edits the focused TextBox, and takes from the Input what the GUI used, so the
controllers of the steps after it never see it: the mouse buttons pressed over an element
that blocks the mouse (held until released, wherever the mouse goes then) and the scroll
over one; while a text box has the focus, the typed text and every key but ``pass_keys``.

``GuiRenderSystem`` runs in the "gui" stage, after the steps, and writes
``frame.write(gui=GuiFrame(...))`` (engine.gui.draw).

    app.add_system(GuiSystem(font_provider=lambda: font))
    app.add_system(GuiRenderSystem(font_provider=lambda: font))

The mouse's presses and releases are taken from ``Input.mouse_events`` in order, each hit-tested
where it happened, so a click whose press and release came between two frames still clicks;
a button set held or let go by a script (``inp.mouse_buttons = {"left"}``) counts as a press
or release where the mouse is. Coordinates are the engine's screen pixels (x from the left,
y down from the top: :mod:`engine.screen`), as the GUI's rects are.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from engine.assets.bmfont import default_font
from engine.assets.font import Font
from engine.components.gui import GuiButton, TextBox
from engine.frame.builder import FrameBuilder
from engine.gui.draw import GuiDrawer
from engine.gui.state import INTERACTIVE, GuiLayout, GuiState, gui_state
from engine.gui.text_layout import caret_at, caret_positions
from engine.resources import Clock, Input, MouseEvent
from engine.systems.base import ExtractionSystem
from engine.world import World

FontProvider = Callable[[], Font | None]
# Keys a focused text box leaves to the game (a screenshot, a debug toggle).
PASS_KEYS = frozenset(f"f{i}" for i in range(1, 13))
ENTER_KEYS = frozenset({"enter", "num_enter"})


class _Fonts:
    """The font for widgets that name none: the provider's, else the engine's default."""

    def __init__(self, provider: FontProvider | None) -> None:
        self.provider = provider
        self._default: Font | None = None
        self._tried = False

    def __call__(self) -> Font | None:
        if self.provider is not None:
            return self.provider()
        if not self._tried:
            self._default, self._tried = default_font(), True
        return self._default


class CapturedButtons(set):
    """``Input.mouse_buttons`` while the GUI holds some of them: the set shows only the
    buttons the GUI left to the game; ``captured`` keeps the ones it took for as long as they
    stay held, so the window's add and discard (press and release) still track them."""

    __slots__ = ("captured",)

    def __init__(self, visible: Iterable[str] = (), captured: Iterable[str] = ()) -> None:
        super().__init__(visible)
        self.captured = set(captured)

    def add(self, button: str) -> None:
        if button not in self.captured:
            super().add(button)

    def discard(self, button: str) -> None:
        self.captured.discard(button)
        super().discard(button)

    def remove(self, button: str) -> None:
        if button in self.captured:
            self.captured.remove(button)
            super().discard(button)
        else:
            super().remove(button)

    def clear(self) -> None:
        self.captured.clear()
        super().clear()

    def held(self) -> set[str]:
        """Every button held, the GUI's and the game's."""
        return set(self) | self.captured


def held_buttons(inp: Input) -> set[str]:
    """The mouse buttons physically held: what the Input shows plus what the GUI took (a
    plain set assigned by a test or script is taken as the whole truth)."""
    buttons = inp.mouse_buttons
    return buttons.held() if isinstance(buttons, CapturedButtons) else set(buttons)


def _mouse_sequence(inp: Input, before: set[str], held: set[str]):
    """This frame's presses and releases in order, each with whether it is the Input's own
    (True) or made up here (False): a script that sets ``mouse_buttons`` instead of queueing
    events gets the difference from what the events leave held, at the mouse's place."""
    buttons = set(before)
    for event in inp.mouse_events:
        (buttons.add if event.kind == "press" else buttons.discard)(event.button)
        yield event, True
    x, y = float(inp.mouse_x), float(inp.mouse_y)
    for button in sorted(buttons - held):
        yield MouseEvent("release", button, x, y), False
    for button in sorted(held - buttons):
        yield MouseEvent("press", button, x, y), False


class GuiSystem(ExtractionSystem):
    """GUI input, before the fixed steps (see the module's notes). ``button`` is the mouse
    button that presses and clicks; ``font_provider`` gives the font for widgets with none
    (placing a text box's caret where it is clicked)."""

    stage = "input"

    def __init__(
        self,
        font_provider: FontProvider | None = None,
        pass_keys: Iterable[str] = PASS_KEYS,
        button: str = "left",
    ) -> None:
        self.fonts = _Fonts(font_provider)
        self.pass_keys = frozenset(pass_keys)
        self.button = button

    def extract(self, world: World, frame: FrameBuilder) -> None:
        state = gui_state(world)
        layout = state.resolve(world)
        for flagged in state.flagged:
            if isinstance(flagged, GuiButton):
                flagged.clicked = False
            elif isinstance(flagged, TextBox):
                flagged.entered = False
        state.flagged = []
        inp = world.try_resource(Input)
        if inp is None:
            return
        clock = world.try_resource(Clock)
        now = clock.time if clock is not None else 0.0
        x, y = float(inp.mouse_x), float(inp.mouse_y)
        state.mouse = (x, y)
        hit = layout.hit(x, y)
        state.over_gui = hit is not None
        target = self._target(world, layout, hit)
        callbacks: list[Callable[[], object]] = []

        held = held_buttons(inp)
        self._sync_focus(world, state, layout, now)
        previous_hover, previous_press = state.hovered, state.pressed
        if state.pressed is not None and not self._live_button(world, layout, state.pressed):
            state.pressed = None
        captured, kept = set(state.captured), []
        for event, real in _mouse_sequence(inp, state.held, held):
            over = layout.hit(event.x, event.y)
            if event.kind == "press":
                taken = over is not None
                if taken:
                    captured.add(event.button)
                if event.button == self.button:
                    aimed = self._target(world, layout, over)
                    self._press(world, state, layout, aimed, event.x, now)
            else:
                taken = event.button in captured
                captured.discard(event.button)
                if event.button == self.button:
                    self._release(world, state, self._target(world, layout, over), callbacks)
            if real and not taken:
                kept.append(event)
        inp.mouse_events = kept
        captured &= held
        state.hovered = target
        dragging = self.button in held and state.pressed is None  # a press from elsewhere
        self._button_states(world, state, {previous_hover, previous_press, target}, dragging)

        if state.focused is not None:
            self._type(world, state, inp, callbacks, now)

        if state.over_gui:
            inp.scroll = inp.scroll_x = 0.0
        inp.mouse_buttons = CapturedButtons(held - captured, captured)
        state.held, state.captured = held, captured
        for callback in callbacks:
            callback()

    # the mouse

    @staticmethod
    def _target(world: World, layout: GuiLayout, hit: int | None) -> int | None:
        """The enabled button or text box at or above the node under the mouse."""
        if hit is None:
            return None
        for pos in layout.ancestry(hit):
            entity = int(layout.entities[pos])
            for kind in INTERACTIVE:
                widget = world.try_component(entity, kind)
                if widget is not None:
                    return entity if widget.enabled else None
        return None

    @staticmethod
    def _release(world: World, state: GuiState, target: int | None, callbacks: list) -> None:
        """The press button went up over ``target``: a click if it went down there too."""
        if state.pressed is not None and state.pressed == target:
            button = world.component(target, GuiButton)
            button.clicked = True
            button.clicks += 1
            state.flagged.append(button)
            if button.on_click is not None:
                callbacks.append(lambda b=button, e=target: b.on_click(e))
        state.pressed = None

    @staticmethod
    def _live_button(world: World, layout: GuiLayout, entity: int) -> bool:
        if not world.entity_exists(entity) or not layout.is_shown(entity):
            return False
        button = world.try_component(entity, GuiButton)
        return button is not None and button.enabled

    def _press(self, world, state: GuiState, layout, target, x: float, now: float) -> None:
        if target is not None and world.has_component(target, GuiButton):
            state.pressed = target
        box = world.try_component(target, TextBox) if target is not None else None
        if box is None:
            self._focus(world, state, None, now)
            return
        self._focus(world, state, target, now)
        font = box.font or self.fonts()
        rect = layout.rect(target)
        if font is not None and rect is not None:
            local = x - (rect.left + box.padding) + state.scroll.get(target, 0.0)
            box.caret = caret_at(caret_positions(font, box.text, box.size_px), local)

    @staticmethod
    def _button_states(
        world: World, state: GuiState, entities: set[int | None], dragging: bool
    ) -> None:
        for entity in entities:
            if entity is None or not world.entity_exists(entity):
                continue
            button = world.try_component(entity, GuiButton)
            if button is None:
                continue
            if state.pressed == entity:
                button.state = "pressed" if state.hovered == entity else "released"
            elif state.pressed is None and state.hovered == entity and not dragging:
                button.state = "hover"
            else:
                button.state = "released"

    # focus and typing

    @staticmethod
    def _focus(world: World, state: GuiState, entity: int | None, now: float) -> None:
        if state.focused == entity:
            return
        if state.focused is not None and world.entity_exists(state.focused):
            old = world.try_component(state.focused, TextBox)
            if old is not None:
                old.focused = False
        state.focused = entity
        state.caret_since = now
        if entity is not None:
            world.component(entity, TextBox).focused = True

    def _sync_focus(self, world: World, state: GuiState, layout: GuiLayout, now: float) -> None:
        """Take focus changes made by scripts, and drop the focus of a box gone, hidden or
        disabled."""
        wanted = [e for e, box in world.get_component(TextBox) if box.focused]
        if state.focused not in wanted:
            state.focused = None
        newcomers = [e for e in wanted if e != state.focused]
        if newcomers:
            self._focus(world, state, newcomers[-1], now)
        for e in wanted:
            if e != state.focused:
                world.component(e, TextBox).focused = False
        if state.focused is not None:
            box = world.component(state.focused, TextBox)
            if not box.enabled or not layout.is_shown(state.focused):
                self._focus(world, state, None, now)

    def _type(self, world, state: GuiState, inp: Input, callbacks: list, now: float) -> None:
        entity = state.focused
        box = world.component(entity, TextBox)
        text = box.text
        caret = len(text) if box.caret is None else min(max(box.caret, 0), len(text))
        before = (text, caret)
        for char in inp.text:
            if ord(char) < 32 or ord(char) == 127:
                continue  # control characters (enter arrives as a key)
            if box.max_length is not None and len(text) >= box.max_length:
                break
            text = text[:caret] + char + text[caret:]
            caret += 1
        keys = inp.keys_pressed
        if "backspace" in keys and caret > 0:
            text, caret = text[: caret - 1] + text[caret:], caret - 1
        if "delete" in keys and caret < len(text):
            text = text[:caret] + text[caret + 1 :]
        if "left" in keys:
            caret = max(caret - 1, 0)
        if "right" in keys:
            caret = min(caret + 1, len(text))
        if "home" in keys:
            caret = 0
        if "end" in keys:
            caret = len(text)
        if box.max_length is not None and len(text) > box.max_length:
            text = text[: box.max_length]  # a script's text longer than the box allows
            caret = min(caret, len(text))
        box.text, box.caret = text, caret
        if (text, caret) != before:
            state.caret_since = now
        if keys & ENTER_KEYS:
            box.entered = True
            state.flagged.append(box)
            if box.on_enter is not None:
                callbacks.append(lambda b=box, e=entity, t=text: b.on_enter(e, t))
        escape = "escape" in keys
        inp.text = ""
        inp.keys_pressed.intersection_update(self.pass_keys)
        inp.keys_released.intersection_update(self.pass_keys)
        inp.keys_down.intersection_update(self.pass_keys)
        if escape:
            self._focus(world, state, None, now)


class GuiRenderSystem(ExtractionSystem):
    """The frame's ``gui`` section: every shown widget as quads and glyph runs, bottom
    first, merged into as few layers as draw the same (``merge``); a focused text box's
    caret blinks every ``caret_blink`` seconds of the Clock (0: steady)."""

    stage = "gui"

    def __init__(
        self,
        font_provider: FontProvider | None = None,
        merge: bool = True,
        caret_blink: float = 0.5,
    ) -> None:
        self.fonts = _Fonts(font_provider)
        self.drawer = GuiDrawer(merge=merge, caret_blink=caret_blink)

    def extract(self, world: World, frame: FrameBuilder) -> None:
        state = gui_state(world)
        layout = state.resolve(world)  # again: the steps may have changed the tree
        clock = world.try_resource(Clock)
        now = clock.time if clock is not None else 0.0
        frame.write(gui=self.drawer.build(world, layout, state, self.fonts(), now))
