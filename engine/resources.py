"""Resources: singletons beside the entities (input, clock, settings, active camera)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(slots=True)
class Input:
    """What the player did this frame. The App fills it from pyglet; tests fill it directly.

    Keys are lower-case names ("w", "space", "left_shift", "escape"); mouse deltas are pixels
    since the previous frame, positive right and up.
    """

    keys_down: set[str] = field(default_factory=set)
    keys_pressed: set[str] = field(default_factory=set)
    mouse_x: float = 0.0
    mouse_y: float = 0.0
    mouse_dx: float = 0.0
    mouse_dy: float = 0.0
    scroll: float = 0.0
    mouse_buttons: set[str] = field(default_factory=set)
    text: str = ""

    def end_frame(self) -> None:
        """Clear the per-frame parts (deltas, presses, typed text); held keys stay."""
        self.keys_pressed.clear()
        self.mouse_dx = self.mouse_dy = self.scroll = 0.0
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
