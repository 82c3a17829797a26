"""A small game: walk the hiker (W/S, A/D turn, shift runs) round a lake, bump into trees,
warm up by the campfire and click the mushrooms to pick them. The engine does the walking,
the chase camera, the collisions and the trigger; this script adds three systems of its
own. ``python examples/small_game.py [--headless] [--frames N] [--screenshot PATH]``;
``python -m engine.bench ticks --module examples/small_game.py --only-module`` times one."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import engine as ng
from engine.assets.shapes import cylinder, merge, transform_matrix, uv_sphere
from engine.bench.ticks import median_tick_ms, naive_repeats, register_tick_benchmark
from engine.bench.ticks import time_systems
from engine.cli import CliParser, non_negative_int, parse_size, run_cli
from engine.picking import pick
from engine.sky import sky_cubemaps
from engine.terrain import HeightGenerator, ScatterRule, carve_basin, height_at
from engine.terrain import scatter_entities, terrain_from_function
from engine.testing import make_world
from game.campfire import add_campfire
from game.character import build_character
from game.models import broadleaf_tree, pine_tree

LAKE, TREE, FIRE = (14.0, 22.0), (0.0, 6.0), (-5.0, 5.0)  # world (x, z); the hiker starts at 0, 0
TRUNK = ng.Collider("capsule", radius=0.3, height=4.0, center=(0.0, 2.0, 0.0))
SPIN = 40.0  # degrees a second


@dataclass(frozen=True, slots=True)
class Mushroom:
    """Marks a mushroom: something to pick (it holds no data, so one is shared by all)."""


@dataclass(slots=True)
class Basket:
    """Resource: how many mushrooms have been picked."""

    picked: int = 0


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
        world.transforms.rotation[rows] = np.stack(
            [0 * half, np.sin(half), 0 * half, np.cos(half)], 1
        )


def spin_naive(world: ng.World, dt: float = 1 / 60) -> None:
    """The same turn one mushroom at a time: what the benchmark holds the system against."""
    now = world.resource(ng.Clock).time + dt
    for entity, (transform, _) in world.get_components(ng.Transform, Mushroom):
        transform.rotation = ng.rotation(yaw=SPIN * now + 37.0 * entity)


class MushroomPicker(ng.System):
    """A left click on a mushroom (through ``pick``, the same ray as ``app.pick``) takes it
    out of the world and counts it in the Basket; the counter label shows the count."""

    def __init__(self, counter: int) -> None:
        self.counter = counter

    def update(self, world: ng.World, dt: float) -> None:
        basket = world.resource(Basket)
        for event in world.resource(ng.Input).mouse_events:
            if event.kind == "press" and event.button == "left":
                hit = pick(world, event.x, event.y)
                if hit and hit.entity is not None and world.has_component(hit.entity, Mushroom):
                    world.delete_entity(hit.entity)
                    basket.picked += 1
        world.component(self.counter, ng.TextLabel).text = f"Mushrooms: {basket.picked}"


class Warmth(ng.System):
    """While a character is inside the fire's trigger the flames burn higher and a line says
    so. Added after the CharacterSystem, it reads the TriggerEvents of the same step."""

    def __init__(self, trigger: int, flames: int, line: int) -> None:
        self.trigger, self.flames, self.line = trigger, flames, line

    def update(self, world: ng.World, dt: float) -> None:
        events = world.try_resource(ng.TriggerEvents)
        warm = events is not None and any(t == self.trigger for t, _ in events.inside)
        world.component(self.line, ng.GuiNode).visible = warm
        world.component(self.flames, ng.Emitter).rate = 160.0 if warm else 60.0


def mushroom_model() -> ng.Model:
    stalk = ng.Material(base_color=(0.92, 0.88, 0.78, 1.0))
    cap = ng.Material(base_color=(0.8, 0.12, 0.08, 1.0), reflectivity=0.3)
    top = merge([(uv_sphere(0.16, 8, 12), transform_matrix((0, 0.18, 0), scale=(1, 0.6, 1)))])
    return ng.Model([ng.ModelPart(cylinder(0.05, 0.04, 0.2, 8), stalk), ng.ModelPart(top, cap)])


def scatter_mushrooms(world: ng.World, land: ng.Terrain, model, centre, count: int, seed: int):
    """``count`` mushrooms on the ground 1.5-4 m from ``centre`` (x, z); their entities."""
    rng = np.random.default_rng(seed)
    angles, reach = rng.uniform(0, 2 * np.pi, count), rng.uniform(1.5, 4.0, count)
    xs, zs = centre[0] + reach * np.sin(angles), centre[1] + reach * np.cos(angles)
    places = np.column_stack([xs, height_at(land, xs, zs), zs])
    entities = ng.place_instances(world, model, places, scales=rng.uniform(0.6, 1.1, count))
    for entity in entities.tolist():
        world.add_component(entity, Mushroom())
    return entities


@dataclass(frozen=True, slots=True)
class SmallGame:
    """The entities a test (or a script building on this one) looks for."""

    hiker: int
    tree: int
    fire: int
    counter: int
    warm_line: int


def build(app: ng.App, seed: int = 0) -> SmallGame:
    """Terrain with a lake, sky, trees, the hiker, a campfire, mushrooms and the GUI."""
    world = app.world
    hills = HeightGenerator(seed=seed, amplitude=3.0, scale=1.5).centred((-80, -80), 160.0)
    lake = carve_basin(hills.grid, centre=LAKE, radius=9.0, depth=3.0)
    land = terrain_from_function(lake, 97, 160.0, origin=(-80.0, -80.0))
    world.create_entity(land)
    world.create_entity(lake.water_surface())
    world.create_entity(ng.Sky(sky_cubemaps(64, seed=seed)))
    world.set_resource(ng.TimeOfDay(hours=17.5))  # late afternoon: the fire shows
    world.set_resource(Basket())

    def dry(x, z):  # no trees in the lake or on the hiker's path
        return (np.hypot(x - LAKE[0], z - LAKE[1]) > 12.0) & (np.hypot(x, z - 3.0) > 9.0)

    trees = [pine_tree(seed), pine_tree(seed + 1), broadleaf_tree(seed)]
    for tree in scatter_entities(world, land, trees, 120, seed, ScatterRule(where=dry)):
        world.add_component(tree, TRUNK)
    ahead = (TREE[0], float(height_at(land, *TREE)), TREE[1])  # the tree the hiker walks into
    tree = ng.spawn(world, broadleaf_tree(seed + 1), TRUNK, position=ahead)

    hiker_model = build_character()
    hiker = world.create_entity(
        ng.Transform(position=(0.0, float(height_at(land, 0.0, 0.0)), 0.0)),
        ng.MeshRenderer(hiker_model),
        ng.Skeleton(hiker_model.skeleton),
        ng.Animator(hiker_model.animations, "idle"),
        ng.CharacterController(),  # yaw 0: facing +Z, towards the tree
    )
    chase = ng.ChaseCamera(target=hiker, distance=6.0, yaw=180.0, pitch=16.0, height=1.4)
    app.set_camera(world.create_entity(ng.Transform(), ng.Camera(far=300.0), chase))

    ground = float(height_at(land, *FIRE))
    fire = add_campfire(app, (FIRE[0], ground, FIRE[1]), seed)
    world.add_component(fire.model, ng.Collider("sphere", radius=0.7))
    hearth = world.create_entity(
        ng.Transform(position=(FIRE[0], ground, FIRE[1])),
        ng.Collider("sphere", radius=2.5, trigger=True),
    )
    mushroom = mushroom_model()
    scatter_mushrooms(world, land, mushroom, (0.0, 1.0), 10, seed)

    counter = world.create_entity(ng.GuiNode(ng.Place(12, 12, 220, 30)), ng.TextLabel(size_px=24))
    line = world.create_entity(
        ng.GuiNode(ng.Place(0, 60, 300, 30, anchor="top"), visible=False),
        ng.TextLabel("Warm by the fire", size_px=22, align="centre"),
    )

    def more(_button: int) -> None:  # a new ring of mushrooms round the hiker
        x, _, z = world.component(hiker, ng.Transform).position
        scatter_mushrooms(world, land, mushroom, (x, z), 10, seed + world.resource(Basket).picked)

    world.create_entity(
        ng.GuiNode(ng.Place(12, 12, 170, 32, anchor="top_right")),
        ng.GuiButton("More mushrooms", on_click=more),
    )
    for system in (ng.CharacterSystem(), ng.ChaseCameraSystem(), Warmth(hearth, fire.fire, line)):
        app.add_system(system)
    app.add_system(MushroomPicker(counter))
    app.add_system(MushroomSpinSystem())
    return SmallGame(hiker, tree, hearth, counter, line)


@register_tick_benchmark("mushroom_spin", counts=(100, 10_000))
def bench_spin(count: int, repeats: int) -> tuple[float, float]:
    """The spin system against :func:`spin_naive`, on ``count`` mushrooms in a fake world."""
    world = make_world()
    try:
        places = np.random.default_rng(1).uniform(-50.0, 50.0, (count, 3))
        world.create_entities(count, [Mushroom()] * count, positions=places)
        ms = time_systems(world, [MushroomSpinSystem()], repeats)
        return ms, median_tick_ms(lambda: spin_naive(world), naive_repeats(count, repeats))
    finally:
        world.close()


def main(argv: list[str] | None = None) -> int:
    parser = CliParser(prog="small_game.py", description=__doc__)
    parser.add_argument("--headless", action="store_true", help="no window")
    parser.add_argument("--frames", type=non_negative_int, help="stop after N frames")
    parser.add_argument("--size", type=parse_size, default=(1280, 720), help="WIDTHxHEIGHT")
    parser.add_argument("--screenshot", help="PNG of the last frame")
    args = parser.parse_args(argv)
    app = ng.App(size=args.size, title="Natura: a small game", headless=args.headless or None)
    try:
        build(app)
        app.run(frames=args.frames if args.frames is not None or app.window else 60)
        if args.screenshot:
            print(f"screenshot: {app.screenshot(args.screenshot)}")
    finally:
        app.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(run_cli(main, "small_game"))
