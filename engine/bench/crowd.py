"""``crowd``: what walking characters cost a frame, from frames alternately with a crowd
walking (posed, moved and skinned anew every step) and standing still (the same skinned
draws with nothing to re-pose or re-upload), in one App over the bench scene."""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable

import numpy as np

from engine.app import App
from engine.assets.loader import load_model
from engine.assets.mesh import Model
from engine.bench.core import SEED, ab_summary, alternating_frames
from engine.bench.scene import scene_app
from engine.components import Animator, MeshRenderer, Skeleton, Transform
from engine.math.matrices import quat_from_axis_angle
from engine.systems.base import System
from engine.world import World

CROWD_WARMUP = 5
DEFAULT_MODEL = "game.character:build_character"  # a MODULE:FUNC spec, or a model file
CIRCLE_SECONDS = 20.0  # one lap of a character's circle
CROWD_SPREAD = 24.0  # metres: the square the circles' centres are spread over


def crowd_model(spec: str) -> Model:
    """A model with clips: a file (.glb, .gltf, .dae) or ``MODULE:FUNC`` returning one."""
    if ":" in spec and not spec.lower().endswith((".glb", ".gltf", ".dae")):
        module, attr = spec.split(":", 1)
        model = getattr(importlib.import_module(module), attr)()
    else:
        model = load_model(spec)
    if model.skeleton is None or not model.animations:
        raise ValueError(f"{spec}: the crowd's model needs a skeleton and animations")
    return model


class Wander(System):
    """Walks each crowd member round its own circle while ``walking``."""

    stage = "game"

    def __init__(self, members: list[tuple[int, np.ndarray, float, float]]) -> None:
        self.members = members  # (entity, centre, radius, phase)
        self.walking = True
        self.time = 0.0

    def update(self, world: World, dt: float) -> None:
        if not self.walking:
            return
        self.time += dt
        for entity, centre, radius, phase in self.members:
            angle = phase + self.time * 2.0 * math.pi / CIRCLE_SECONDS
            t = world.component(entity, Transform)
            t.position = centre + radius * np.array([math.cos(angle), 0.0, -math.sin(angle)])
            t.rotation = quat_from_axis_angle((0.0, 1.0, 0.0), math.degrees(-angle))


def add_crowd(app: App, model: Model, count: int) -> Wander:
    """``count`` characters walking round circles in front of the bench camera."""
    rng = np.random.default_rng(SEED)
    centres = np.column_stack(
        [
            rng.uniform(-CROWD_SPREAD / 2, CROWD_SPREAD / 2, count),
            np.zeros(count),
            rng.uniform(-CROWD_SPREAD / 2, CROWD_SPREAD / 2, count) + 10.0,
        ]
    )
    clip = next((i for i, c in enumerate(model.animations) if "walk" in c.name.lower()), 0)
    members = []
    for centre in centres:
        entity = app.world.create_entity(
            Transform(position=centre),
            MeshRenderer(model),
            Skeleton(model.skeleton),
            Animator(model.animations, clip, time=float(rng.uniform(0.0, 1.0))),
        )
        members.append((entity, centre, float(rng.uniform(1.0, 3.0)), float(rng.uniform(0, 6.3))))
    wander = Wander(members)
    app.add_system(wander)
    return wander


def run_crowd_cost(
    size: tuple[int, int],
    count: int,
    pairs: int,
    model_spec: str = DEFAULT_MODEL,
    build: Callable[[App], object] | None = None,
) -> dict:
    """Frames alternately walking and still (ABBA order, one App); medians of each."""
    model = crowd_model(model_spec)
    app = scene_app(size, build, moving=False)
    try:
        wander = add_crowd(app, model, count)
        animators = [a for _, a in app.world.get_component(Animator)]
        app.run(CROWD_WARMUP)

        def switch(walking: bool) -> None:
            wander.walking = walking
            for animator in animators:
                animator.playing = walking

        times = alternating_frames(app, pairs, switch)
    finally:
        app.close()
    return {
        "characters": count,
        "model": model_spec,
        "size": list(size),
        "pairs": pairs,
        **ab_summary(times, "walking", "still"),
    }


def crowd_rows(result: dict) -> list[tuple[str, str]]:
    ms = result["frame_ms"]
    n = result["characters"]
    return [
        (f"frame_ms median, {n} walking", f"{ms['walking']:.2f}"),
        (f"frame_ms median, {n} still", f"{ms['still']:.2f}"),
        ("ratio walking / still", f"{result['ratio']:.3f}"),
        ("cost_ms (median of pair differences)", f"{result['paired_cost_ms']:+.2f}"),
    ]
