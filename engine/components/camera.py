"""Camera and the controllers that move it."""

from __future__ import annotations

from dataclasses import dataclass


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
    """

    speed: float = 8.0
    sensitivity: float = 0.15
    yaw: float = 0.0
    pitch: float = 0.0
    mouse_button: str | None = "left"
    run_multiplier: float = 3.0


@dataclass(slots=True)
class OrbitController:
    """Orbits ``target`` (an entity) at ``distance``; drag to turn, scroll to zoom."""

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
