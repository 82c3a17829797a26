"""A small game: walk the hiker round a lake (W/S, A/D turn, shift runs), bump into a tree,
warm up by the campfire and click the mushrooms to pick them. The engine walks him, chases
him with the camera, stops him at trunks and senses the fire's trigger; the script adds
three systems of its own. ``python examples/small_game.py [--headless] [--frames N]
[--screenshot PATH]``; ``python -m engine.bench ticks --module examples/small_game.py
--only-module`` times its spin system."""

from __future__ import annotations

import argparse
import itertools
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

import engine as ng
from engine import terrain
from engine.assets.shapes import cylinder, merge, transform_matrix, uv_sphere
from engine.bench import ticks
from engine.picking import pick
from engine.sky import sky_cubemaps
from engine.testing import make_world
from game.campfire import add_campfire
from game.character import build_character
from game.models import broadleaf_tree, pine_tree

LAKE, TREE, FIRE = (14.0, 22.0), (0.0, 6.0), (-5.0, 5.0)  # (x, z); the hiker starts at 0, 0
TRUNK = ng.Collider("capsule", radius=0.3, height=4.0, center=(0.0, 2.0, 0.0))
SPIN = 40.0  # degrees a second


# 1. Components are plain data; systems do one thing to every entity that has them.
@dataclass(frozen=True, slots=True)
class Mushroom:
    """Marks a mushroom: something to pick (no data, so one is shared by all)."""


class MushroomSpinSystem(ng.System):
    """Turns every mushroom about its stalk, so they catch the eye: one numpy expression over
    their transform rows (looked up again only when mushrooms come or go), no Python loop."""

    def __init__(self) -> None:
        self.cache: tuple[int, np.ndarray, np.ndarray] = (-1, np.zeros(0), np.zeros(0))

    def update(self, world: ng.World, dt: float) -> None:
        if self.cache[0] != world.generation(Mushroom):
            ids = np.array(world.entities_with(Mushroom, ng.Transform), dtype=np.int64)
            self.cache = (world.generation(Mushroom), ids, world.transforms.rows_of(ids))
        _, ids, rows = self.cache
        half = np.radians(SPIN * (world.resource(ng.Clock).time + dt) + 37.0 * ids) / 2
        rotation = world.transforms.rotation  # (x, y, z, w): a turn about +Y is (0, s, 0, c)
        rotation[rows, 1], rotation[rows, 3] = np.sin(half), np.cos(half)


def spin_naive(world: ng.World, dt: float = 1 / 60) -> None:
    """The same turn one mushroom at a time: what the benchmark holds the system against."""
    now = world.resource(ng.Clock).time + dt
    for entity, (transform, _) in world.get_components(ng.Transform, Mushroom):
        half = math.radians(SPIN * now + 37.0 * entity) / 2
        transform.rotation = (0.0, math.sin(half), 0.0, math.cos(half))


class MushroomPicker(ng.System):
    """A left click on a mushroom (``pick``: the ray ``app.pick`` casts) takes it out of the
    world and counts it; the ``counter`` label shows how many."""

    def __init__(self, counter: int) -> None:
        self.counter, self.picked = counter, 0

    def update(self, world: ng.World, dt: float) -> None:
        for event in world.resource(ng.Input).mouse_events:
            if event.kind == "press" and event.button == "left":
                hit = pick(world, event.x, event.y)
                if hit and hit.entity is not None and world.has_component(hit.entity, Mushroom):
                    world.delete_entity(hit.entity)
                    self.picked += 1
        world.component(self.counter, ng.TextLabel).text = f"Mushrooms: {self.picked}"


class Warmth(ng.System):
    """While a character is inside the fire's ``trigger`` its flames burn higher and a
    ``line`` says so. Added after the CharacterSystem: it reads that step's TriggerEvents."""

    def __init__(self, trigger: int, flames: ng.Emitter, line: int) -> None:
        self.trigger, self.flames, self.line, self.rate = trigger, flames, line, flames.rate

    def update(self, world: ng.World, dt: float) -> None:
        events = world.try_resource(ng.TriggerEvents)
        warm = events is not None and any(t == self.trigger for t, _ in events.inside)
        world.component(self.line, ng.GuiNode).visible = warm
        self.flames.rate = self.rate * (2.5 if warm else 1.0)


# 2. A model made in code, and a ring of it on the ground.
def mushroom_model() -> ng.Model:
    stalk = ng.Material(base_color=(0.92, 0.88, 0.78, 1.0))
    cap = ng.Material(base_color=(0.8, 0.12, 0.08, 1.0), reflectivity=0.3)
    top = merge([(uv_sphere(0.16, 8, 12), transform_matrix((0, 0.18, 0), scale=(1, 0.6, 1)))])
    return ng.Model([ng.ModelPart(cylinder(0.05, 0.04, 0.2, 8), stalk), ng.ModelPart(top, cap)])


def scatter_mushrooms(world: ng.World, land, model: ng.Model, centre, seed: int) -> None:
    """Ten mushrooms on the ground 1.5-4 m from ``centre`` (x, z)."""
    rng = np.random.default_rng(seed)
    angles, reach = rng.uniform(0, 2 * np.pi, 10), rng.uniform(1.5, 4.0, 10)
    xs, zs = centre[0] + reach * np.sin(angles), centre[1] + reach * np.cos(angles)
    places = np.column_stack([xs, terrain.height_at(land, xs, zs), zs])
    for entity in ng.place_instances(world, model, places, scales=rng.uniform(0.6, 1.1, 10)):
        world.add_component(int(entity), Mushroom())


# 3. The scene.
SmallGame = NamedTuple(
    "SmallGame", [(n, int) for n in ("hiker", "tree", "fire", "counter", "line")]
)


def build(app: ng.App, seed: int = 0) -> SmallGame:
    """Terrain with a lake, sky, trees, the hiker, a campfire, mushrooms and the GUI."""
    world = app.world
    hills = terrain.HeightGenerator(seed=seed, amplitude=3.0, scale=1.5).centred((-80, -80), 160)
    lake = terrain.carve_basin(hills.grid, centre=LAKE, radius=9.0, depth=3.0)
    land = terrain.terrain_from_function(lake, 97, 160.0, origin=(-80.0, -80.0))
    world.create_entity(land)
    world.create_entity(lake.water_surface())
    world.create_entity(ng.Sky(sky_cubemaps(64, seed=seed)))
    world.set_resource(ng.TimeOfDay(hours=17.5))  # late afternoon: the fire shows

    def ground(x: float, z: float) -> tuple[float, float, float]:
        return (x, float(terrain.height_at(land, x, z)), z)

    def dry(x, z):  # no trees in the lake, round the start or on the hiker's path
        return (np.hypot(x - LAKE[0], z - LAKE[1]) > 12.0) & (np.hypot(x, z - 3.0) > 9.0)

    trees = [pine_tree(seed), pine_tree(seed + 1), broadleaf_tree(seed)]
    rule = terrain.ScatterRule(where=dry)
    for tree in terrain.scatter_entities(world, land, trees, 120, seed, rule):
        world.add_component(tree, TRUNK)  # solid trunks: the hiker stops at them
    tree = ng.spawn(world, broadleaf_tree(seed + 1), TRUNK, position=ground(*TREE))

    hiker_model = build_character()  # the demo's hiker: skinned, with idle, walk and run
    hiker = world.create_entity(
        ng.Transform(position=ground(0.0, 0.0)),
        ng.MeshRenderer(hiker_model),
        ng.Skeleton(hiker_model.skeleton),
        ng.Animator(hiker_model.animations, "idle"),
        ng.CharacterController(),  # yaw 0: facing +Z, towards the tree
    )
    chase = ng.ChaseCamera(target=hiker, distance=6.0, pitch=16.0, height=1.4)  # starts behind
    app.set_camera(world.create_entity(ng.Transform(), ng.Camera(far=300.0), chase))

    fire = add_campfire(app, ground(*FIRE), seed)
    world.add_component(fire.model, ng.Collider("sphere", radius=0.7))
    trigger = ng.Collider("sphere", radius=2.5, trigger=True)  # blocks nothing, only senses
    hearth = world.create_entity(ng.Transform(position=ground(*FIRE)), trigger)
    mushroom = mushroom_model()
    scatter_mushrooms(world, land, mushroom, (0.0, 1.0), seed)

    counter = world.create_entity(ng.GuiNode(ng.Place(12, 12, 220, 30)), ng.TextLabel(size_px=24))
    line = world.create_entity(
        ng.GuiNode(ng.Place(0, 60, 300, 30, anchor="top"), visible=False),
        ng.TextLabel("Warm by the fire", size_px=22, align="centre"),
    )
    seeds = itertools.count(seed + 1)

    def more(_button: int) -> None:  # a new ring of mushrooms round the hiker
        x, _, z = world.component(hiker, ng.Transform).position
        scatter_mushrooms(world, land, mushroom, (x, z), next(seeds))

    place = ng.Place(12, 12, 170, 32, anchor="top_right")
    world.create_entity(ng.GuiNode(place), ng.GuiButton("More mushrooms", on_click=more))
    flames = world.component(fire.fire, ng.Emitter)
    app.add_system(ng.CharacterSystem())  # walks the hiker, then senses the triggers
    app.add_system(ng.ChaseCameraSystem())
    for system in (Warmth(hearth, flames, line), MushroomPicker(counter), MushroomSpinSystem()):
        app.add_system(system)
    return SmallGame(hiker, tree, hearth, counter, line)


# 4. The spin system as a row of ``python -m engine.bench ticks``, beside a naive loop.
@ticks.register_tick_benchmark("mushroom_spin", counts=(100, 10_000))
def bench_spin(count: int, repeats: int) -> tuple[float, float]:
    world = make_world()
    try:
        places = np.random.default_rng(1).uniform(-50.0, 50.0, (count, 3))
        world.create_entities(count, [Mushroom()] * count, positions=places)
        ms = ticks.time_systems(world, [MushroomSpinSystem()], repeats)
        naive = ticks.median_tick_ms(lambda: spin_naive(world), ticks.naive_repeats(count, repeats))
        return ms, naive
    finally:
        world.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--headless", action="store_true")
    parser.add_argument("--frames", type=int, help="stop after N frames (headless: 60)")
    parser.add_argument("--screenshot", help="a PNG of the last frame")
    args = parser.parse_args()
    app = ng.App(size=(1280, 720), title="A small game", headless=args.headless or None)
    build(app)
    app.run(frames=args.frames if args.frames is not None or app.window else 60)
    if args.screenshot:
        app.screenshot(args.screenshot)
    app.close()


if __name__ == "__main__":
    main()
