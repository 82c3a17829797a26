"""pyglet window events -> the Input resource (key names shared with tests and scripts)."""

from __future__ import annotations

from typing import Any

from engine.resources import Input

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


def connect(window: Any, inp: Input) -> None:
    """Register handlers on a pyglet window that keep ``inp`` up to date. The mouse's
    position is kept in framebuffer pixels, as the Viewport and the GUI count them (on a
    HiDPI screen pyglet gives window points, half as many); its motion stays in points, so
    looking round turns as far on any screen."""

    def place(x: float, y: float) -> None:
        fb_width, fb_height = window.get_framebuffer_size()
        inp.mouse_x = x * fb_width / max(window.width, 1)
        inp.mouse_y = y * fb_height / max(window.height, 1)

    def on_key_press(symbol: int, modifiers: int) -> None:
        name = key_name(symbol)
        inp.keys_down.add(name)
        inp.keys_pressed.add(name)

    def on_key_release(symbol: int, modifiers: int) -> None:
        inp.keys_down.discard(key_name(symbol))

    def on_text(text: str) -> None:
        inp.text += text

    def on_mouse_motion(x: int, y: int, dx: int, dy: int) -> None:
        place(x, y)
        inp.mouse_dx += dx
        inp.mouse_dy += dy

    def on_mouse_drag(x: int, y: int, dx: int, dy: int, buttons: int, modifiers: int) -> None:
        on_mouse_motion(x, y, dx, dy)

    def on_mouse_press(x: int, y: int, button: int, modifiers: int) -> None:
        place(x, y)  # a click lands where it is, even with no motion before it
        inp.mouse_buttons.add(_BUTTONS.get(button, str(button)))

    def on_mouse_release(x: int, y: int, button: int, modifiers: int) -> None:
        place(x, y)
        inp.mouse_buttons.discard(_BUTTONS.get(button, str(button)))

    def on_mouse_scroll(x: int, y: int, scroll_x: float, scroll_y: float) -> None:
        inp.scroll += scroll_y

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
