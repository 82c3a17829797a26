"""Resources: singletons beside the entities (input, clock, settings, active camera)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class MouseEvent:
    """One press or release of a mouse button, where it happened (screen pixels, see
    :class:`Input`). ``kind`` is ``"press"`` or ``"release"``; ``double`` marks a press that
    is the second of a double click (within ``engine.input_events.DOUBLE_CLICK_SECONDS``
    and ``DOUBLE_CLICK_PIXELS`` of the press before it)."""

    kind: str
    button: str
    x: float
    y: float
    double: bool = False


@dataclass(slots=True)
class Input:
    """What the player did: held state, and what happened since the last fixed step.

    The window's events are queued between frames (``engine.input_events.InputQueue``) and
    applied here, in order, at the start of a frame that runs a fixed step, so nothing is
    sampled: a press and release inside one frame still shows as a press, a release and a
    click (the GUI's included). Tests and scripts feed the same queue through
    ``engine.testing`` (``hold_key``, ``tap_key``, ``click``, ``run_frames``), or set fields
    directly.

    Screen coordinates, everywhere in the engine (Input, ``app.pick``,
    ``app.world_to_screen``, the GUI's rects): framebuffer pixels, x from the left edge, y
    down from the top edge, as images, the GUI and most toolkits count; the window's
    bottom-up pyglet coordinates are flipped once, where they come in
    (``engine.screen.from_gl``). Keys are lower-case names ("w", "space", "left_shift",
    "escape"); buttons "left", "middle", "right".

    Held, kept until the event that changes them: ``keys_down``, ``mouse_buttons``,
    ``mouse_x``/``mouse_y``. Cleared after every fixed step (so the first step after an
    event sees it exactly once, and the GUI in the frame's "input" stage before it):
    ``keys_pressed``, ``keys_released``, ``mouse_events`` (and ``mouse_pressed``,
    ``mouse_released``, ``double_clicks`` read from it), ``mouse_dx``/``mouse_dy`` (pixels
    moved, positive right and down), ``scroll``/``scroll_x`` (wheel clicks, positive up and
    right) and ``text`` (characters typed). What the GUI uses (a press on a button, the wheel
    over a panel, keys while a text box has the focus) it takes out before the steps see it.
    """

    keys_down: set[str] = field(default_factory=set)
    keys_pressed: set[str] = field(default_factory=set)
    keys_released: set[str] = field(default_factory=set)
    mouse_x: float = 0.0
    mouse_y: float = 0.0
    mouse_dx: float = 0.0
    mouse_dy: float = 0.0
    scroll: float = 0.0
    scroll_x: float = 0.0
    mouse_buttons: set[str] = field(default_factory=set)
    mouse_events: list[MouseEvent] = field(default_factory=list)
    text: str = ""

    @property
    def mouse_pressed(self) -> set[str]:
        """Buttons pressed since the last step (even if released again since)."""
        return {e.button for e in self.mouse_events if e.kind == "press"}

    @property
    def mouse_released(self) -> set[str]:
        """Buttons released since the last step."""
        return {e.button for e in self.mouse_events if e.kind == "release"}

    @property
    def double_clicks(self) -> set[str]:
        """Buttons whose press since the last step was the second of a double click."""
        return {e.button for e in self.mouse_events if e.kind == "press" and e.double}

    def end_frame(self) -> None:
        """Clear what happened (edges, events, deltas, wheel, typed text); held state stays.
        The fixed-step loop calls it after every step."""
        self.keys_pressed.clear()
        self.keys_released.clear()
        self.mouse_events.clear()
        self.mouse_dx = self.mouse_dy = self.scroll = self.scroll_x = 0.0
        self.text = ""


@dataclass(slots=True)
class Clock:
    """Simulation time, advanced by the fixed-step loop (never by the wall clock).

    ``dt`` is the fixed step being simulated (seconds). ``time`` is the simulated time at
    the *start* of the step being run: every system in one step reads the same value, 0.0 in
    the first step, and the loop adds ``dt`` only after the step's last system. So after
    ``n`` steps a system has seen ``0, dt, ..., (n - 1) * dt`` and ``time`` reads
    ``n * dt``; a system that wants the end of its step uses ``time + dt``. ``frame``
    counts rendered frames (a frame runs zero or more steps: headless, exactly one).
    """

    time: float = 0.0
    dt: float = 1.0 / 60.0
    frame: int = 0


@dataclass(slots=True)
class ActiveCamera:
    """Which entity's Camera the frame is rendered from."""

    entity: int | None = None


@dataclass(slots=True)
class Viewport:
    """Size of the render target in pixels (aspect ratio for projections)."""

    width: int = 1280
    height: int = 720

    @property
    def aspect(self) -> float:
        return self.width / max(self.height, 1)


@dataclass(slots=True)
class Environment:
    """Scene-wide look: fog and clear colour, ambient light."""

    fog_color: tuple[float, float, float] = (0.62, 0.72, 0.80)
    fog_density: float = 0.007
    fog_gradient: float = 1.5
    ambient: float = 0.15


@dataclass(slots=True)
class TimeOfDay:
    """The clock of the day/night cycle, read by the DayNight system.

    ``hours`` runs 0-24 (set it to jump to a time; it wraps); a whole day lasts
    ``day_length`` real seconds at ``speed`` 1; ``paused`` stops the clock but not the sky's
    drift.
    """

    hours: float = 12.0
    day_length: float = 1200.0
    speed: float = 1.0
    paused: bool = False
