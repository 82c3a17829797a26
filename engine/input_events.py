"""Input events queued between frames, then applied to the Input resource in order.

The window's handlers (``engine.window_input``) and ``engine.testing``'s helpers push here;
the App applies the queue at the start of each frame that runs a fixed step, before the
"input" stage. Applying events one by one, rather than looking at what is held when the
frame starts, is what keeps a quick click: its press and its release both land, in order,
even when both came between two frames (a 5 fps frame, ``xdotool click``).

Positions are the engine's screen pixels (x from the left, y down from the top; see
:class:`engine.resources.Input`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from engine.resources import Input, MouseEvent

DOUBLE_CLICK_SECONDS = 0.4  # at most this long after the press before it...
DOUBLE_CLICK_PIXELS = 6.0  # ...and this near it (each axis), a press is a double click


@dataclass(frozen=True, slots=True)
class _Event:
    kind: str
    name: str = ""
    x: float = 0.0
    y: float = 0.0
    dx: float = 0.0
    dy: float = 0.0
    double: bool = False


class InputQueue:
    """Events in arrival order until :meth:`apply` moves them into an Input.

    ``clock`` stamps presses for double clicks (seconds; ``time.perf_counter`` by default,
    a test's own to control it). The queue remembers the last position pushed, so a move
    with no deltas given moves by the difference.
    """

    def __init__(self, clock: Callable[[], float] = time.perf_counter) -> None:
        self.clock = clock
        self.events: list[_Event] = []
        self.x = self.y = 0.0
        self._last_press: dict[str, tuple[float, float, float]] = {}

    def __len__(self) -> int:
        return len(self.events)

    def key_press(self, name: str) -> None:
        self.events.append(_Event("key_press", name))

    def key_release(self, name: str) -> None:
        self.events.append(_Event("key_release", name))

    def type_text(self, text: str) -> None:
        self.events.append(_Event("text", text))

    def mouse_move(
        self, x: float, y: float, dx: float | None = None, dy: float | None = None
    ) -> None:
        """The mouse is at (``x``, ``y``); ``dx``/``dy`` (right and down) default to the
        move from the last position pushed (a window gives its own, in points)."""
        dx = x - self.x if dx is None else dx
        dy = y - self.y if dy is None else dy
        self.x, self.y = float(x), float(y)
        self.events.append(_Event("move", x=self.x, y=self.y, dx=float(dx), dy=float(dy)))

    def mouse_press(self, button: str, x: float, y: float) -> None:
        """``button`` went down at (``x``, ``y``): the mouse is placed there first."""
        self._place(x, y)
        now = self.clock()
        last = self._last_press.get(button)
        double = (
            last is not None
            and now - last[0] <= DOUBLE_CLICK_SECONDS
            and abs(x - last[1]) <= DOUBLE_CLICK_PIXELS
            and abs(y - last[2]) <= DOUBLE_CLICK_PIXELS
        )
        # A double click's press starts no new pair: a third quick press is single again.
        if double:
            self._last_press.pop(button)
        else:
            self._last_press[button] = (now, float(x), float(y))
        self.events.append(_Event("press", button, float(x), float(y), double=double))

    def mouse_release(self, button: str, x: float, y: float) -> None:
        self._place(x, y)
        self.events.append(_Event("release", button, float(x), float(y)))

    def scroll(self, clicks_y: float, clicks_x: float = 0.0) -> None:
        """The wheel turned: positive ``clicks_y`` away from the player (up), ``clicks_x``
        right."""
        self.events.append(_Event("scroll", dx=float(clicks_x), dy=float(clicks_y)))

    def _place(self, x: float, y: float) -> None:
        if (x, y) != (self.x, self.y):
            self.mouse_move(x, y, 0.0, 0.0)  # a click lands where it is, with no motion

    def apply(self, inp: Input) -> None:
        """Apply every queued event to ``inp`` in order (held state and edges), then empty
        the queue. Edges add to what ``inp`` already holds: an Input not yet seen by a step
        keeps them."""
        events, self.events = self.events, []
        for event in events:
            _APPLY[event.kind](inp, event)


def _key_press(inp: Input, e: _Event) -> None:
    inp.keys_down.add(e.name)
    inp.keys_pressed.add(e.name)


def _key_release(inp: Input, e: _Event) -> None:
    inp.keys_down.discard(e.name)
    inp.keys_released.add(e.name)


def _text(inp: Input, e: _Event) -> None:
    inp.text += e.name


def _move(inp: Input, e: _Event) -> None:
    inp.mouse_x, inp.mouse_y = e.x, e.y
    inp.mouse_dx += e.dx
    inp.mouse_dy += e.dy


def _press(inp: Input, e: _Event) -> None:
    inp.mouse_x, inp.mouse_y = e.x, e.y
    inp.mouse_buttons.add(e.name)
    inp.mouse_events.append(MouseEvent("press", e.name, e.x, e.y, e.double))


def _release(inp: Input, e: _Event) -> None:
    inp.mouse_x, inp.mouse_y = e.x, e.y
    inp.mouse_buttons.discard(e.name)
    inp.mouse_events.append(MouseEvent("release", e.name, e.x, e.y))


def _scroll(inp: Input, e: _Event) -> None:
    inp.scroll += e.dy
    inp.scroll_x += e.dx


_APPLY: dict[str, Callable[[Input, _Event], None]] = {
    "key_press": _key_press,
    "key_release": _key_release,
    "text": _text,
    "move": _move,
    "press": _press,
    "release": _release,
    "scroll": _scroll,
}
