"""The CharacterSystem: walks CharacterControllers over the ground and through the colliders.

Every step, in the game stage: each controller's wish (its script's ``move()``, or the keys)
becomes a velocity and a yaw; then, for all characters at once in numpy, the move is pushed
out of the static colliders it meets (so it slides along them), refused where the water is
too deep, and put on the ground (terrain or a collider's top it may step onto) with
gravity. The characters' Animators are given idle, walk or run; the triggers they are in are
compared with the last step's and the changes written to the TriggerEvents resource.
"""

from __future__ import annotations

import math

import numpy as np

from engine.collision import StaticColliders, TriggerEvents
from engine.components.animation import Animator
from engine.components.character import CharacterController
from engine.components.terrain import Terrain
from engine.components.transform import Transform
from engine.components.water import WaterSurface
from engine.resources import Input
from engine.systems.base import System
from engine.terrain.queries import contains, height_at
from engine.world import World

FADE_SECONDS = 0.25
BLOCKED_SHARE = 0.25  # reaching under this share of the wished speed plays idle


def ground_heights(world: World, x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The height of the first terrain under each (x, z); NaN off every terrain."""
    ground = np.full(len(x), np.nan)
    for _, terrain in world.get_component(Terrain):
        todo = np.isnan(ground) & contains(terrain, x, z)
        if todo.any():
            ground[todo] = height_at(terrain, x[todo], z[todo])
    return ground


def water_depths(world: World, x: np.ndarray, z: np.ndarray, ground: np.ndarray) -> np.ndarray:
    """How deep the water (WaterSurface tiles) over ``ground`` is at each (x, z); 0 where dry."""
    depth = np.zeros(len(x))
    for _, water in world.get_component(WaterSurface):
        cx, cz = water.centre
        half = water.size * 0.5
        over = (np.abs(x - cx) <= half) & (np.abs(z - cz) <= half) & ~np.isnan(ground)
        depth[over] = np.maximum(depth[over], water.height - ground[over])
    return depth


def _wish(c: CharacterController, inp: Input, dt: float) -> tuple[float, float, int, bool]:
    """(velocity x, z, walking forwards 1 / back -1 / not 0, running) for this step; turns
    the controller's yaw as the keys or its move() say."""
    intent, c.intent = c.intent, None
    if intent is not None:
        x, z, running = intent
        length = math.hypot(x, z)
        if length < 1e-9:
            return 0.0, 0.0, 0, running
        c.yaw = math.degrees(math.atan2(x, z)) % 360.0
        speed = c.run_speed if running else c.walk_speed
        return x * speed, z * speed, 1, running
    keys = inp.keys_down if c.keys else ()
    forward = ("w" in keys) - ("s" in keys)
    turn = ("a" in keys) - ("d" in keys)
    running = "left_shift" in keys or "right_shift" in keys
    c.yaw = (c.yaw + turn * c.turn_speed * dt) % 360.0
    speed = (c.run_speed if running else c.walk_speed) * forward
    yaw = math.radians(c.yaw)
    return math.sin(yaw) * speed, math.cos(yaw) * speed, forward, running


class CharacterSystem(System):
    """Moves every entity with a Transform and a CharacterController (see the module's
    notes); the static colliders are those on every other entity."""

    stage = "game"

    def __init__(self) -> None:
        self.statics = StaticColliders(CharacterController)

    def update(self, world: World, dt: float) -> None:
        events = world.try_resource(TriggerEvents)
        if events is None:
            events = TriggerEvents()
            world.set_resource(events)
        found = world.get_components(Transform, CharacterController)
        if not found:
            events.update(set())
            return
        inp = world.try_resource(Input) or Input()
        entities = [e for e, _ in found]
        controllers = [c for _, (_, c) in found]
        wishes = np.array([_wish(c, inp, dt) for c in controllers], dtype=np.float64)
        store = world.transforms
        rows = store.rows_of(entities)
        pos = store.position[rows].astype(np.float64)
        params = np.array(
            [
                (
                    c.radius,
                    c.height,
                    c.step_height,
                    c.gravity,
                    c.max_water_depth,
                    c.fall_speed,
                    c.grounded,
                )
                for c in controllers
            ],
            dtype=np.float64,
        )
        radius, height, step, gravity, max_depth, fall, grounded = params.T
        self.statics.refresh(world)
        start = pos[:, [0, 2]]
        moved = self.statics.move(
            start, start + wishes[:, :2] * dt, pos[:, 1], radius, height, step
        )
        xz = self._keep_dry(world, start, moved.xz, max_depth)
        feet, fall, grounded = self._settle(
            world, xz, pos[:, 1], moved.support, step, gravity, fall, grounded, dt
        )
        store.position[rows] = np.column_stack([xz[:, 0], feet, xz[:, 1]])
        yaw = np.radians([c.yaw for c in controllers]) * 0.5
        store.rotation[rows] = np.column_stack(
            [np.zeros(len(yaw)), np.sin(yaw), np.zeros(len(yaw)), np.cos(yaw)]
        )
        speed = np.linalg.norm(xz - start, axis=1) / dt if dt > 0 else np.zeros(len(xz))
        for i, c in enumerate(controllers):
            c.speed, c.fall_speed, c.grounded = float(speed[i]), float(fall[i]), bool(grounded[i])
        self._animate(world, entities, controllers, wishes, speed)
        mover, trigger = self.statics.overlapping(xz, feet, radius, height)
        ids = np.asarray(entities, dtype=np.int64)
        events.update(set(zip(trigger.tolist(), ids[mover].tolist(), strict=True)))

    def _keep_dry(self, world: World, start, xz, max_depth) -> np.ndarray:
        """``xz`` where the water is shallow enough; else the move along x only, or z only
        (sliding along the shore), or none."""
        if not world.get_component(WaterSurface):
            return xz

        def deep(points: np.ndarray, limit: np.ndarray) -> np.ndarray:
            ground = ground_heights(world, points[:, 0], points[:, 1])
            return water_depths(world, points[:, 0], points[:, 1], ground) > limit

        wet = np.flatnonzero(deep(xz, max_depth))
        if not len(wet):
            return xz
        result = xz.copy()
        result[wet] = start[wet]
        limit, goal, was = max_depth[wet], xz[wet], start[wet]
        along_x = np.column_stack([goal[:, 0], was[:, 1]])
        along_z = np.column_stack([was[:, 0], goal[:, 1]])
        settled = np.zeros(len(wet), dtype=bool)
        for option in (along_x, along_z):
            dry = ~settled & ~deep(option, limit)
            result[wet[dry]] = option[dry]
            settled |= dry
        return result

    @staticmethod
    def _settle(world, xz, feet, support, step, gravity, fall, grounded, dt):
        """(feet, fall speed, grounded) after standing on, stepping up to, sticking to (a
        slope or step down while grounded) or falling towards the ground."""
        ground = ground_heights(world, xz[:, 0], xz[:, 1])
        ground = np.fmax(np.where(np.isnan(ground), -np.inf, ground), support)
        nothing = np.isinf(ground)
        below = feet - ground
        stick = ((grounded > 0) & (below <= step)) | (below <= 0.0)
        fall = np.where(stick | nothing, 0.0, fall + gravity * dt)
        dropped = feet - fall * dt
        landed = ~stick & ~nothing & (dropped <= ground)
        feet = np.where(stick | landed, ground, np.where(nothing, feet, dropped))
        fall = np.where(landed, 0.0, fall)
        return feet, fall, (stick | landed) & ~nothing

    @staticmethod
    def _animate(world, entities, controllers, wishes, speed) -> None:
        animated = set(world.entities_with(Animator))
        for i, (entity, c) in enumerate(zip(entities, controllers, strict=True)):
            if entity not in animated:
                continue
            animator = world.component(entity, Animator)
            wished = math.hypot(wishes[i, 0], wishes[i, 1])
            if wished < 1e-9 or speed[i] < BLOCKED_SHARE * wished:
                animator.play(c.idle, fade=FADE_SECONDS)
                continue
            animator.play(c.run if wishes[i, 3] else c.walk, fade=FADE_SECONDS)
            animator.speed = -1.0 if wishes[i, 2] < 0 else 1.0  # walking back plays it backwards
