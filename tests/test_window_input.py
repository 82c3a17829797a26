"""pyglet's events into the Input resource, with a stand-in window (no display needed)."""

from __future__ import annotations

import pytest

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


def test_on_a_hidpi_screen_the_mouse_is_placed_in_framebuffer_pixels():
    window, inp = _Window((640, 360), (1280, 720)), Input()
    connect(window, inp)
    window.handlers["on_mouse_motion"](100, 50, 3, -2)
    assert (inp.mouse_x, inp.mouse_y) == (200.0, 100.0)
    assert (inp.mouse_dx, inp.mouse_dy) == (3, -2)  # motion stays in points: same look speed


def test_a_click_without_motion_before_it_lands_where_it_is():
    window, inp = _Window((640, 360), (640, 360)), Input()
    connect(window, inp)
    window.handlers["on_mouse_press"](320, 10, 1, 0)
    assert (inp.mouse_x, inp.mouse_y) == (320.0, 10.0) and "left" in inp.mouse_buttons
    window.handlers["on_mouse_release"](321, 11, 1, 0)
    assert inp.mouse_x == pytest.approx(321.0) and "left" not in inp.mouse_buttons
