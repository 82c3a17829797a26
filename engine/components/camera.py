"""Camera and the controllers that move it."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(slots=True)
class Camera:
    """A perspective camera; the entity's Transform places it (looking down its -Z)."""

    fov_y: float = 60.0
    near: float = 0.1
    far: float = 500.0


@dataclass(slots=True)
class FreeFlyController:
    """WASD to move, mouse to look (while ``mouse_button`` is held, or always if None).

    Space/left_shift go up/down; left_ctrl runs. Angles are degrees; yaw 0 looks down -Z.
    The controller writes its entity's rotation from ``yaw`` and ``pitch`` every step, and
    follows a rotation written by anything else (``Transform.look_at``, a script, a
    Transform made turned): it takes its yaw and pitch from it, so it flies on from there.
    """

    speed: float = 8.0
    sensitivity: float = 0.15
    yaw: float = 0.0
    pitch: float = 0.0
    mouse_button: str | None = "left"
    run_multiplier: float = 3.0
    # The rotation it last wrote, to see one written by something else (None before).
    written: tuple[float, float, float, float] | None = field(
        default=None, init=False, repr=False, compare=False
    )


@dataclass(slots=True)
class OrbitController:
    """Orbits ``target`` (an entity) at ``distance``; drag to turn, scroll to zoom.

    The camera looks at the point ``height`` metres above the target's origin, from
    ``distance`` metres away (kept within ``min_distance``..``max_distance``). Angles are
    degrees. ``yaw`` is the way the camera looks, about world +Y: 0 looks down -Z (so the
    camera sits on the target's +Z side), and a positive yaw turns the view left (90 looks
    down -X, from the target's +X side); a character facing ``yaw_c`` (0 facing +Z) is seen
    from behind at ``yaw = yaw_c + 180``. ``pitch`` is how far the camera looks down on the
    target (positive: from above), within +-89. Dragging with ``mouse_button`` held (always,
    if None) turns yaw by ``sensitivity`` degrees a pixel (dragging right turns the view
    right) and pitch (dragging up lowers it); a scroll notch scales the distance by ``exp(-0.2 *
    zoom_speed)``. The CameraSystem places it every step, in the camera stage;
    :class:`engine.components.ChaseCamera` is one that also follows a walking character.
    """

    target: int | None = None
    distance: float = 6.0
    yaw: float = 0.0
    pitch: float = 20.0
    height: float = 1.0
    sensitivity: float = 0.3
    zoom_speed: float = 0.5
    min_distance: float = 0.5
    max_distance: float = 200.0
    mouse_button: str | None = "left"
