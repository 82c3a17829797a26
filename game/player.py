"""The player: the demo's character walking the land, and the cameras that watch it.

W and S walk forwards and back, A and D turn, shift runs; the Animator cross-fades between
idle, walk and run, its clip speed matched to the ground speed so the feet do not slide. The
third-person camera orbits the player (drag to look round, scroll to zoom) and swings in
behind it as it walks; C switches to the free-fly camera and back, and only the camera in
use listens to the keys.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.components import (
    Animator,
    FreeFlyController,
    MeshRenderer,
    OnTerrain,
    OrbitController,
    Skeleton,
    Transform,
)
from engine.math.matrices import quat_from_axis_angle
from engine.resources import ActiveCamera, Input
from engine.systems.base import System
from engine.systems.camera import CameraSystem
from engine.world import World

SWITCH_KEY = "c"
FADE_SECONDS = 0.25
CHASE_RATE = 2.5  # how fast (1/s) the camera swings in behind a walking player


@dataclass(slots=True)
class PlayerController:
    """Moves its entity by the keys; ``yaw`` in degrees (0 faces +Z, the model's front).
    ``walk_speed`` and ``run_speed`` are the ground speeds (m/s) at which the walk and run
    clips play at normal speed."""

    walk_speed: float = 1.4
    run_speed: float = 3.5
    turn_speed: float = 140.0
    yaw: float = 0.0
    idle: str = "idle"
    walk: str = "walk"
    run: str = "run"
    enabled: bool = True


@dataclass(slots=True)
class CameraRig:
    """Resource: the two camera entities the switch key toggles between."""

    follow: int
    free: int
    free_controller: FreeFlyController


def movement(keys: set[str]) -> tuple[int, int, bool]:
    """(forward -1/0/1, turn left -1/0/1 as +1, running) from the held keys."""
    forward = ("w" in keys) - ("s" in keys)
    turn = ("a" in keys) - ("d" in keys)
    return forward, turn, "left_shift" in keys or "right_shift" in keys


class PlayerSystem(System):
    """Walks each PlayerController's entity by the keys and picks its clip."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        inp = world.try_resource(Input) or Input()
        for _, (t, player, animator) in world.get_components(Transform, PlayerController, Animator):
            keys = inp.keys_down if player.enabled else set()
            forward, turn, running = movement(keys)
            player.yaw = (player.yaw + turn * player.turn_speed * dt) % 360.0
            t.rotation = quat_from_axis_angle((0.0, 1.0, 0.0), player.yaw)
            speed = player.run_speed if running else player.walk_speed
            if forward:
                yaw = math.radians(player.yaw)
                step = np.array([math.sin(yaw), 0.0, math.cos(yaw)]) * forward * speed * dt
                t.position = t.position + step
            clip = player.idle if not forward else player.run if running else player.walk
            animator.play(clip, fade=FADE_SECONDS)
            animator.speed = -1.0 if forward < 0 else 1.0  # walking back plays it backwards


class ChaseCamera(System):
    """Swings the following camera's orbit in behind its player while the player walks."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        for _, orbit in world.get_component(OrbitController):
            player = world.try_component(orbit.target, PlayerController) if orbit.target else None
            animator = world.try_component(orbit.target, Animator) if player else None
            if player is None or animator is None or animator.current.name == player.idle:
                continue
            behind = player.yaw + 180.0
            gap = (behind - orbit.yaw + 180.0) % 360.0 - 180.0
            orbit.yaw += gap * min(1.0, CHASE_RATE * dt)


class CameraSwitch(System):
    """C toggles between following the player and flying free; the camera not in use gives
    up its controller, so the keys move only what is being watched."""

    stage = "game"

    def update(self, world: World, dt: float) -> None:
        inp, rig = world.try_resource(Input), world.try_resource(CameraRig)
        if inp is None or rig is None or SWITCH_KEY not in inp.keys_pressed:
            return
        active = world.resource(ActiveCamera)
        to_free = active.entity != rig.free
        if to_free:  # start flying from where the follow camera is
            follow = world.component(rig.follow, Transform)
            world.component(rig.free, Transform).position = follow.position.copy()
            world.add_component(rig.free, rig.free_controller)
        else:
            world.remove_component(rig.free, FreeFlyController)
        active.entity = rig.free if to_free else rig.follow
        for _, player in world.get_component(PlayerController):
            player.enabled = not to_free


def add_player(app, model, position, yaw: float, speeds: tuple[float, float]) -> int:
    """The character at ``position`` facing ``yaw`` (degrees), standing on the terrain."""
    walk, run = speeds
    player = PlayerController(walk_speed=walk, run_speed=run, yaw=yaw)
    entity = app.world.create_entity(
        Transform(position=position, rotation=quat_from_axis_angle((0.0, 1.0, 0.0), yaw)),
        MeshRenderer(model),
        Skeleton(model.skeleton),
        Animator(model.animations, player.idle),
        player,
        OnTerrain(),
    )
    app.add_system(CameraSwitch())  # first: a switch this step takes the keys this step
    app.add_system(PlayerSystem())
    return entity


def add_cameras(app, player: int, free_camera: int, free: FreeFlyController, camera) -> int:
    """A third-person camera on ``player`` (made active) beside ``free_camera``, whose
    ``free`` controller waits until C is pressed (CameraSwitch, added with the player);
    returns the follow camera."""
    orbit = OrbitController(
        target=player,
        distance=4.5,
        yaw=0.0,
        pitch=14.0,
        height=1.5,
        min_distance=1.5,
        max_distance=30.0,
    )
    placed = Transform()
    CameraSystem.place_orbit(app.world, placed, orbit)  # where it will be, from the start
    follow = app.world.create_entity(placed, camera, orbit, OnTerrain(0.4, floor_only=True))
    app.world.set_resource(CameraRig(follow, free_camera, free))
    app.set_camera(follow)
    app.add_system(ChaseCamera())
    return follow
