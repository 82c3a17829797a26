"""The player: the demo's character walking the land, and the cameras that watch it.

The engine does the walking and the following (:class:`engine.components.CharacterController`
with the CharacterSystem: W and S walk, A and D turn, shift runs, trees and rocks block, the
lake stops it where it gets deep; :class:`engine.components.ChaseCamera` swings in behind and
keeps out of the hills). What is the demo's own is here: C switches to the free-fly camera
and back, and only the camera in use listens to the keys.
"""

from __future__ import annotations

from dataclasses import dataclass

from engine.components import (
    Animator,
    CharacterController,
    ChaseCamera,
    FreeFlyController,
    MeshRenderer,
    Skeleton,
    Transform,
)
from engine.math.matrices import quat_from_axis_angle
from engine.resources import ActiveCamera, Input
from engine.systems.base import System
from engine.systems.camera import CameraSystem
from engine.systems.character import CharacterSystem
from engine.systems.chase import ChaseCameraSystem
from engine.world import World

SWITCH_KEY = "c"


@dataclass(slots=True)
class CameraRig:
    """Resource: the two camera entities the switch key toggles between."""

    follow: int
    free: int
    free_controller: FreeFlyController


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
        for _, player in world.get_component(CharacterController):
            player.keys = not to_free


def add_player(app, model, position, yaw: float, speeds: tuple[float, float]) -> int:
    """The character at ``position`` facing ``yaw`` (degrees), walked by the keys."""
    walk, run = speeds
    player = CharacterController(walk_speed=walk, run_speed=run, yaw=yaw, radius=0.3)
    entity = app.world.create_entity(
        Transform(position=position, rotation=quat_from_axis_angle((0.0, 1.0, 0.0), yaw)),
        MeshRenderer(model),
        Skeleton(model.skeleton),
        Animator(model.animations, player.idle),
        player,
    )
    app.add_system(CameraSwitch())  # first: a switch this step takes the keys this step
    app.add_system(CharacterSystem())
    return entity


def add_cameras(app, player: int, free_camera: int, free: FreeFlyController, camera) -> int:
    """A third-person camera chasing ``player`` (made active) beside ``free_camera``, whose
    ``free`` controller waits until C is pressed (CameraSwitch, added with the player);
    returns the follow camera."""
    chase = ChaseCamera(
        target=player,
        distance=4.5,
        yaw=0.0,
        pitch=14.0,
        height=1.5,
        min_distance=1.5,
        max_distance=30.0,
    )
    placed = Transform()
    CameraSystem.place_orbit(app.world, placed, chase)  # where it will be, from the start
    follow = app.world.create_entity(placed, camera, chase)
    app.world.set_resource(CameraRig(follow, free_camera, free))
    app.set_camera(follow)
    app.add_system(ChaseCameraSystem())
    return follow
