"""CharacterController and ChaseCamera: a walking character and the camera that follows it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from engine.components.camera import OrbitController


@dataclass(slots=True)
class CharacterController:
    """Walks its entity over the ground; the CharacterSystem moves it every step.

    Angles are degrees. ``yaw`` 0 faces +Z (a model's front); a positive yaw turns it left,
    towards +X (a right-handed turn about +Y), so it faces ``(sin yaw, 0, cos yaw)``; the
    system keeps it in [0, 360), so a turn right from 0 reads 357.7, not -2.3.

    Driven by the keys (``keys``: W/S walk forwards and back, A/D turn left and right at
    ``turn_speed``, shift runs) or by a script calling :meth:`move` each step, which wins
    over the keys for that step. ``walk_speed`` and ``run_speed`` are ground speeds (m/s);
    when the entity has an Animator they are the speeds its ``walk`` and ``run`` clips play
    at normal speed, and ``idle`` plays standing still (or blocked).

    The body is an upright cylinder of ``radius`` and ``height`` standing on its origin.
    Gravity (``gravity``, m/s^2) pulls it onto the terrain or the top of a collider below;
    a ledge up to ``step_height`` high is stepped onto, a higher collider blocks it and it
    slides along it. Where nothing at all is under it (no terrain, no collider) it keeps
    its height. It does not walk where the water (a WaterSurface) is deeper than
    ``max_water_depth``. ``grounded``, ``speed`` (the ground speed it reached in the last
    step) and ``fall_speed`` are its state, written by the system. It needs no OnTerrain
    (one would pull it off a ledge it stepped onto, back down to the terrain).
    """

    walk_speed: float = 1.4
    run_speed: float = 3.5
    turn_speed: float = 140.0
    yaw: float = 0.0
    radius: float = 0.3
    height: float = 1.8
    step_height: float = 0.35
    gravity: float = 9.81
    max_water_depth: float = 0.5
    keys: bool = True
    idle: str = "idle"
    walk: str = "walk"
    run: str = "run"
    grounded: bool = False
    speed: float = 0.0
    fall_speed: float = 0.0
    # What move() asked for this step: (x, z, running), cleared by the system.
    intent: tuple[float, float, bool] | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        positive = ("walk_speed", "run_speed", "turn_speed", "radius", "height")
        for name in (*positive, "step_height", "gravity", "max_water_depth"):
            value = getattr(self, name)
            if not (math.isfinite(value) and (value > 0 if name in positive else value >= 0)):
                sign = ">" if name in positive else ">="
                raise ValueError(
                    f"CharacterController {name} must be a finite number {sign} 0, got {value}"
                )
        if not math.isfinite(self.yaw):
            raise ValueError(f"CharacterController yaw must be finite, got {self.yaw}")

    def move(self, direction: tuple[float, ...] | np.ndarray, run: bool = False) -> None:
        """Walk (or ``run``) this step along world ``direction`` (x, z or x, y, z; y is
        ignored), facing it; a length under 1 walks slower, a zero vector stands. Call it
        every step the script wants the character to move."""
        d = np.asarray(direction, dtype=np.float64).ravel()
        if len(d) not in (2, 3) or not np.isfinite(d).all():
            raise ValueError(f"move() takes a finite (x, z) or (x, y, z) direction, got {d}")
        x, z = (d[0], d[1]) if len(d) == 2 else (d[0], d[2])
        length = math.hypot(x, z)
        if length > 1.0:
            x, z = x / length, z / length
        self.intent = (float(x), float(z), bool(run))


@dataclass(slots=True)
class ChaseCamera(OrbitController):
    """An OrbitController (drag to look round, scroll to zoom; same fields and yaw
    convention: yaw 0 looks down -Z, a positive yaw turns the view left) that follows a
    character: while its ``target``'s CharacterController walks, the yaw swings in behind
    it at ``swing_rate`` (1/s: the share of the gap closed each second), and the camera
    never goes under a terrain: where the ground rises between the target and the camera
    it is pulled in, and it stays ``clearance`` metres above the ground under it. The
    ChaseCameraSystem moves it, in the camera stage. With ``start_behind`` (the default)
    its first step puts it straight behind the target, whatever ``yaw`` it was given
    (``placed`` records that it has been).
    """

    swing_rate: float = 2.5
    clearance: float = 0.4
    start_behind: bool = True
    placed: bool = False

    def __post_init__(self) -> None:
        for name in ("swing_rate", "clearance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"ChaseCamera {name} must be a finite number >= 0, got {value}")
