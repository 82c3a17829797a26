"""pyglet's events into the InputQueue and on to the Input, with a stand-in window (no
display needed): framebuffer pixels, y down from the top, applied in order."""

from __future__ import annotations

import pytest

from engine.input_events import InputQueue
from engine.resources import Input
from engine.window_input import connect


class _Window:
    """What connect() uses of a pyglet window: its size in points, its framebuffer's in
    pixels, and handler registration."""

    def __init__(self, size, framebuffer) -> None:
        self.width, self.height = size
        self._framebuffer = framebuffer
        self.handlers = {}

    def get_framebuffer_size(self):
        return self._framebuffer

    def push_handlers(self, *handlers) -> None:
        self.handlers.update({h.__name__: h for h in handlers})


def _connected(size, framebuffer):
    window, queue, inp = _Window(size, framebuffer), InputQueue(), Input()
    connect(window, queue)
    return window.handlers, queue, inp


def test_on_a_hidpi_screen_the_mouse_is_placed_in_framebuffer_pixels_from_the_top():
    on, queue, inp = _connected((640, 360), (1280, 720))
    on["on_mouse_motion"](100, 50, 3, -2)
    queue.apply(inp)
    assert (inp.mouse_x, inp.mouse_y) == (200.0, 720.0 - 100.0)
    assert (inp.mouse_dx, inp.mouse_dy) == (3, 2)  # in points (same look speed), y down


def test_a_click_without_motion_before_it_lands_where_it_is():
    on, queue, inp = _connected((640, 360), (640, 360))
    on["on_mouse_press"](320, 10, 1, 0)
    queue.apply(inp)
    assert (inp.mouse_x, inp.mouse_y) == (320.0, 350.0) and "left" in inp.mouse_buttons
    on["on_mouse_release"](321, 11, 1, 0)
    queue.apply(inp)
    assert inp.mouse_x == pytest.approx(321.0) and "left" not in inp.mouse_buttons


def test_events_between_two_frames_all_land_in_order():
    on, queue, inp = _connected((640, 360), (640, 360))
    queue.key_press("w")  # as on_key_press does, once pyglet names the key
    queue.key_release("w")
    on["on_mouse_press"](100, 300, 1, 0)
    on["on_mouse_release"](100, 300, 1, 0)
    on["on_mouse_scroll"](100, 300, 0.0, 2.0)
    on["on_text"]("hi")
    assert not inp.keys_pressed and len(queue) == 7  # a move, then all six: none landed yet
    queue.apply(inp)
    assert inp.keys_pressed == inp.keys_released == {"w"} and not inp.keys_down
    assert [(e.kind, e.button, e.x, e.y) for e in inp.mouse_events] == [
        ("press", "left", 100.0, 60.0),
        ("release", "left", 100.0, 60.0),
    ]
    assert inp.mouse_pressed == inp.mouse_released == {"left"} and not inp.mouse_buttons
    assert inp.scroll == 2.0 and inp.text == "hi" and len(queue) == 0
    inp.end_frame()  # after a step: the edges go, the held state stays
    assert not (inp.keys_pressed or inp.keys_released or inp.mouse_events or inp.text)
    assert inp.scroll == 0.0 and (inp.mouse_x, inp.mouse_y) == (100.0, 60.0)


def test_a_second_press_soon_and_near_is_a_double_click_and_a_third_is_not():
    now = [0.0]
    queue, inp = InputQueue(clock=lambda: now[0]), Input()
    for t, x in [(0.0, 50), (0.2, 52), (0.3, 52), (2.0, 52), (2.1, 80)]:
        now[0] = t
        queue.mouse_press("left", x, 40)
        queue.mouse_release("left", x, 40)
    queue.apply(inp)
    presses = [e.double for e in inp.mouse_events if e.kind == "press"]
    assert presses == [False, True, False, False, False]  # too late, then too far
    assert inp.double_clicks == {"left"}
