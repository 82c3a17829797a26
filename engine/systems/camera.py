"""Camera controllers: free-fly (WASD + mouse look) and orbit around an entity."""

from __future__ import annotations

import math

import numpy as np

from engine.components.camera import FreeFlyController, OrbitController
from engine.components.transform import Transform
from engine.math.matrices import (
    forward_from_yaw_pitch,
    quat_from_yaw_pitch,
    yaw_pitch_from_quat,
)
from engine.resources import Input
from engine.systems.base import System
from engine.world import World

_PITCH_LIMIT = 89.0


def _looking(inp: Input, button: str | None) -> bool:
    return button is None or button in inp.mouse_buttons


def _follow_outside_turns(t: Transform, c: FreeFlyController) -> None:
    """Take yaw and pitch from a rotation the controller did not write: one set since its
    last step (``Transform.look_at``, a script), or, on its first step, one the Transform
    started with (an unturned Transform leaves the controller's own angles)."""
    rotation = t.rotation
    if c.written is None:
        outside = not np.allclose(rotation, (0.0, 0.0, 0.0, 1.0), atol=1e-6)
    else:
        outside = abs(float(np.dot(rotation, c.written))) < 1.0 - 1e-6
    if outside:
        c.yaw, c.pitch = yaw_pitch_from_quat(rotation)
        c.pitch = float(np.clip(c.pitch, -_PITCH_LIMIT, _PITCH_LIMIT))


class CameraSystem(System):
    """Moves every camera controller each fixed step, from the Input: FreeFlyController
    flies its Transform (WASD, mouse look while its button is held; it takes up a turn a
    script gave the Transform, e.g. ``look_at``), OrbitController circles its target entity
    (drag to look round, wheel to zoom)."""

    stage = "camera"

    def update(self, world: World, dt: float) -> None:
        inp = world.try_resource(Input) or Input()
        for _, (t, fly) in world.get_components(Transform, FreeFlyController):
            self._fly(t, fly, inp, dt)
        for _, (t, orbit) in world.get_components(Transform, OrbitController):
            self.orbit(world, t, orbit, inp)

    @staticmethod
    def _fly(t: Transform, c: FreeFlyController, inp: Input, dt: float) -> None:
        _follow_outside_turns(t, c)
        if _looking(inp, c.mouse_button):
            c.yaw -= inp.mouse_dx * c.sensitivity
            c.pitch = float(
                np.clip(c.pitch - inp.mouse_dy * c.sensitivity, -_PITCH_LIMIT, _PITCH_LIMIT)
            )
        keys = inp.keys_down
        forward = forward_from_yaw_pitch(c.yaw, c.pitch)
        right = np.array([math.cos(math.radians(c.yaw)), 0.0, -math.sin(math.radians(c.yaw))])
        move = np.zeros(3)
        move += forward * (("w" in keys) - ("s" in keys))
        move += right * (("d" in keys) - ("a" in keys))
        move[1] += ("space" in keys) - ("left_shift" in keys)
        length = np.linalg.norm(move)
        if length > 0:
            speed = c.speed * (c.run_multiplier if "left_ctrl" in keys else 1.0)
            t.position = t.position + move / length * speed * dt
        t.rotation = quat_from_yaw_pitch(c.yaw, c.pitch)
        c.written = tuple(float(v) for v in t.rotation)

    @staticmethod
    def orbit(world: World, t: Transform, c: OrbitController, inp: Input) -> None:
        """One step of an orbit camera: the mouse drags its yaw and pitch, the wheel zooms,
        then it is placed (``place_orbit``); the ChaseCameraSystem steps its cameras so."""
        if _looking(inp, c.mouse_button):
            c.yaw -= inp.mouse_dx * c.sensitivity
            c.pitch = float(
                np.clip(c.pitch + inp.mouse_dy * c.sensitivity, -_PITCH_LIMIT, _PITCH_LIMIT)
            )
        if inp.scroll:
            c.distance *= math.exp(-inp.scroll * c.zoom_speed * 0.2)
        CameraSystem.place_orbit(world, t, c)

    @staticmethod
    def place_orbit(world: World, t: Transform, c: OrbitController) -> None:
        """Put an orbit camera where its angles and distance say, looking at its target."""
        c.distance = float(np.clip(c.distance, c.min_distance, c.max_distance))
        target = np.zeros(3, dtype=np.float32)
        if c.target is not None:
            target_t = world.try_component(c.target, Transform)
            if target_t is not None:
                parented = target_t.parent is not None
                target = (target_t.world_position if parented else target_t.position).copy()
        target[1] += c.height
        direction = forward_from_yaw_pitch(c.yaw, -c.pitch)
        t.position = target - direction * c.distance
        t.rotation = quat_from_yaw_pitch(c.yaw, -c.pitch)
