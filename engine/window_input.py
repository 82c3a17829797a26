"""pyglet window events -> the InputQueue (key names shared with tests and scripts)."""

from __future__ import annotations

from typing import Any

from engine.input_events import InputQueue
from engine.screen import from_gl

_ALIASES = {
    "lshift": "left_shift",
    "rshift": "right_shift",
    "lctrl": "left_ctrl",
    "rctrl": "right_ctrl",
    "lalt": "left_alt",
    "ralt": "right_alt",
    "return": "enter",
}
_BUTTONS = {1: "left", 2: "middle", 4: "right"}


def key_name(symbol: int) -> str:
    from pyglet.window import key

    name = key.symbol_string(symbol).lower().lstrip("_")
    return _ALIASES.get(name, name)


def connect(window: Any, queue: InputQueue) -> None:
    """Register handlers on a pyglet window that queue its events on ``queue`` (the App
    applies them to its Input at the start of a frame). Positions are turned into the
    engine's screen pixels once, here: framebuffer pixels (on a HiDPI screen pyglet gives
    window points, half as many), y down from the top (pyglet counts up from the bottom).
    Motion stays in points, y flipped too, so looking round turns as far on any screen."""

    def place(x: float, y: float) -> tuple[float, float]:
        fb_width, fb_height = window.get_framebuffer_size()
        return from_gl(
            x * fb_width / max(window.width, 1), y * fb_height / max(window.height, 1), fb_height
        )

    def on_key_press(symbol: int, modifiers: int) -> None:
        queue.key_press(key_name(symbol))

    def on_key_release(symbol: int, modifiers: int) -> None:
        queue.key_release(key_name(symbol))

    def on_text(text: str) -> None:
        queue.type_text(text)

    def on_mouse_motion(x: int, y: int, dx: int, dy: int) -> None:
        queue.mouse_move(*place(x, y), dx, -dy)

    def on_mouse_drag(x: int, y: int, dx: int, dy: int, buttons: int, modifiers: int) -> None:
        on_mouse_motion(x, y, dx, dy)

    def on_mouse_press(x: int, y: int, button: int, modifiers: int) -> None:
        queue.mouse_press(_BUTTONS.get(button, str(button)), *place(x, y))

    def on_mouse_release(x: int, y: int, button: int, modifiers: int) -> None:
        queue.mouse_release(_BUTTONS.get(button, str(button)), *place(x, y))

    def on_mouse_scroll(x: int, y: int, scroll_x: float, scroll_y: float) -> None:
        queue.scroll(scroll_y, scroll_x)

    window.push_handlers(
        on_key_press,
        on_key_release,
        on_text,
        on_mouse_motion,
        on_mouse_drag,
        on_mouse_press,
        on_mouse_release,
        on_mouse_scroll,
    )
