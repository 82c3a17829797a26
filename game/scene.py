"""The nature demo's scene: procedural hills with a lake basin, a forest, rocks, bushes and a
lamp by the path.

Everything is generated from ``seed``; model variants are few and shared, so hundreds of
entities draw as a handful of instanced batches. Things are scattered on the terrain by rules
(no trees on cliffs, on the path or in the basin) and stand at its height.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from engine.app import App
from engine.components import (
    Camera,
    Collider,
    DirectionalLight,
    FreeFlyController,
    MeshRenderer,
    OnTerrain,
    PointLight,
    Sky,
    Transform,
)
from engine.components.grass import Grass
from engine.resources import Environment
from engine.sky import sky_cubemaps
from engine.systems.daynight import set_time
from engine.terrain import ScatterRule, height_at, scatter_entities
from engine.weather import Weather
from engine.wind import Wind
from game import character, models
from game.campfire import add_campfire, add_falling_leaves
from game.hikers import add_hikers
from game.lake import add_lake
from game.player import add_cameras, add_player
from game.soundscape import add_soundscape
from game.terrain import DEFAULT_RESOLUTION, PATH_POINTS, Land, build_land
from game.warmth import WarmthSystem, add_hearth

PLAY_RADIUS = 95.0  # things are scattered within this distance of the start
CLEARING_RADIUS = 9.0
SKY_COLOR = (0.62, 0.74, 0.86)
FOG_DENSITY = 0.0065  # the far hills (150-250 m) keep a third to a tenth of their shading
PLAYER_START = (0.0, 2.0)  # facing -Z, into the clearing
CAMPFIRE = (-2.6, -4.5)  # in the clearing, left of the path ahead of the player
LEAVES_NEAR = (0.0, -16.0)  # the broadleaf nearest this drops its leaves
HIKER_STARTS = (48.0, 60.0, 71.0, 140.0)  # metres along the path from its far end
START_HOURS = 10.0  # the demo starts mid-morning; --time-of-day changes it
SKY_FACE_SIZE = 256
# What blocks the player (in model units; the entity's scale sizes them): trunks as upright
# capsules (a pine's wider, for its low boughs), rocks by their bounds, the fire ring as a
# capsule of its width too tall to step onto, the lamp post as a thin box.
TRUNK_COLLIDERS = (
    Collider("capsule", radius=0.55, height=6.0, center=(0.0, 3.0, 0.0)),  # pines
    Collider("capsule", radius=0.3, height=4.0, center=(0.0, 2.0, 0.0)),  # broadleaves
)
ROCK_COLLIDER = Collider("box")
FIRE_COLLIDER = Collider("capsule", height=1.2, center=(0.0, 0.6, 0.0))
LAMP_COLLIDER = Collider("box", size=(0.3, 2.6, 0.3), center=(0.0, 1.3, 0.0))


@dataclass(frozen=True, slots=True)
class Population:
    """How many of each kind to scatter, and how many shape variants they share."""

    pines: int = 140
    broadleaves: int = 70
    rocks: int = 45
    bushes: int = 90
    ferns: int = 160
    # The forest beyond the play area, out to the land's edge: pines and broadleaves far
    # enough that most draw as stand-ins and impostors (engine.batching.detail).
    far_trees: int = 4500
    variants: int = 3


def _rules(land: Land) -> dict[str, ScatterRule]:
    """Where each kind may stand: trees keep off steep ground, rock, the path and the basin."""
    lake_x, lake_z = land.lake_centre

    def within(clearing: float):
        def accept(x: np.ndarray, z: np.ndarray) -> np.ndarray:
            radius = np.hypot(x, z)
            dry = np.hypot(x - lake_x, z - lake_z) > land.lake_radius * 1.25
            return (radius > clearing) & (radius < PLAY_RADIUS) & dry

        return accept

    playable = within(CLEARING_RADIUS)

    def beyond(x: np.ndarray, z: np.ndarray) -> np.ndarray:
        dry = np.hypot(x - lake_x, z - lake_z) > land.lake_radius * 1.25
        return (np.hypot(x, z) >= PLAY_RADIUS) & dry

    trees = ScatterRule(max_slope=22.0, avoid=("green", "blue"), where=playable)
    return {
        "tree": trees,
        "far tree": ScatterRule(max_slope=22.0, avoid=("green", "blue"), margin=12.0, where=beyond),
        "bush": ScatterRule(max_slope=28.0, avoid=("blue",), where=playable),
        "rock": ScatterRule(max_slope=40.0, avoid=("blue",), max_avoid_weight=0.2, where=playable),
        # Ferns grow right up to the start, so the first view shows the undergrowth.
        "fern": ScatterRule(max_slope=30.0, avoid=("blue", "green"), where=within(2.5)),
    }


WIND_SPEED = 3.0  # m/s: a light breeze


def build_scene(
    app: App,
    seed: int = 0,
    population: Population | None = None,
    terrain_size: int = DEFAULT_RESOLUTION,
) -> int:
    """Fill ``app.world`` with the demo scene at START_HOURS; returns the camera entity.

    ``terrain_size`` is the terrain's vertices along a side (the land's extent stays the same).
    """
    camera = populate(app, seed, terrain_size, population)
    set_time(app.world, START_HOURS)
    if app.world.try_resource(Weather) is None:
        app.world.set_resource(Weather())
    return camera


def start_weather(world, state: str) -> Weather:
    """Put the world in ``state`` at once, the ground already wet or snowed over (a
    screenshot in rain shows the rain's whole look, not its first seconds)."""
    weather = world.try_resource(Weather)
    if weather is None:
        weather = Weather()
        world.set_resource(weather)
    weather.set(state, seconds=0.0)
    weather.settle()
    return weather


def build_scene_in_rain(app: App) -> int:
    """The demo scene in settled rain: a ``--scene`` for ``engine.bench`` to cost the weather."""
    camera = build_scene(app)
    start_weather(app.world, "rain")
    return camera


def build_scene_in_snow(app: App) -> int:
    """The demo scene in settled snow, as :func:`build_scene_in_rain`."""
    camera = build_scene(app)
    start_weather(app.world, "snow")
    return camera


class _SystemsOnce:
    """What the scene's builders use of an App (or a FakeApp), adding a system only when
    the app has none of its type: populating again leaves the systems as they are."""

    def __init__(self, app) -> None:
        self.app, self.world = app, app.world

    def set_camera(self, entity: int) -> None:
        self.app.set_camera(entity)

    def get_system(self, kind: type):
        get = getattr(self.app, "get_system", None)
        if get is not None:
            return get(kind)
        return next((s for s in self.app.systems if isinstance(s, kind)), None)

    def add_system(self, system):
        return self.get_system(type(system)) or self.app.add_system(system)


def populate(
    app: App,
    seed: int = 0,
    terrain_size: int = DEFAULT_RESOLUTION,
    population: Population | None = None,
) -> int:
    """The scene's entities (land, forest, lake, campfire, player, hikers, cameras, sky) from
    ``seed``; returns the follow camera, made active. The systems they need are added to
    ``app`` once: populating an app again (after deleting the scene's entities, as the
    demo's interface does to regenerate the world) adds none. The time of day is left as it
    is (``build_scene`` sets it)."""
    scene = _SystemsOnce(app)
    pop = population or Population()
    world = scene.world
    env = world.resource(Environment)
    env.fog_color, env.fog_density, env.ambient = SKY_COLOR, FOG_DENSITY, 0.12
    if world.try_resource(Wind) is None:  # a breeze from the west: trees, smoke, leaves
        world.set_resource(Wind(direction=(1.0, 0.3), strength=WIND_SPEED, gustiness=0.6))
    land = build_land(seed, terrain_size)
    world.create_entity(land.terrain, Grass(seed=seed))  # blades where the ground is grass
    rules = _rules(land)
    kinds = (
        (models.pine_tree, pop.pines, (0.8, 1.4), "tree"),
        (models.broadleaf_tree, pop.broadleaves, (0.8, 1.3), "tree"),
        (models.rock, pop.rocks, (0.5, 1.6), "rock"),
        (models.bush, pop.bushes, (0.7, 1.3), "bush"),
        (models.pine_tree, pop.far_trees * 2 // 3, (0.8, 1.4), "far tree"),
        (models.broadleaf_tree, pop.far_trees // 3, (0.8, 1.3), "far tree"),
    )
    shapes: dict = {}  # the far forest shares the play area's tree models (and their draws)
    placed: list[list[int]] = []
    for index, (make, count, scale, rule) in enumerate(kinds):
        if make not in shapes:
            shapes[make] = [make(seed * 31 + v) for v in range(pop.variants)]
        variants = shapes[make]
        terrain, kind_seed = land.terrain, seed * 101 + index
        rule_of = rules[rule]
        placed.append(
            scatter_entities(world, terrain, variants, count, kind_seed, rule_of, scale, 0.05)
        )
    _add_colliders(world, placed)
    _add_ferns(scene, land, rules["fern"], pop.ferns, seed)
    _add_lamp(scene, land)
    x, z = CAMPFIRE
    fire_at = (x, height_at(land.terrain, x, z), z)
    fire = add_campfire(scene, fire_at, seed)
    world.add_component(fire.model, FIRE_COLLIDER)
    add_hearth(scene, fire_at)
    _add_leaves(scene, seed, placed[1])  # the play area's broadleaves
    add_lake(scene, land.lake_centre, land.lake_radius, land.lake_level)
    world.create_entity(DirectionalLight(direction=(-0.45, -0.75, -0.5), color=(1.0, 0.95, 0.85)))
    start_y = height_at(land.terrain, 0.0, 6.0) + 2.2
    free_camera = world.create_entity(
        Transform(position=(0.0, start_y, 6.0)),
        Camera(fov_y=65.0, near=0.1, far=400.0),
        OnTerrain(offset=1.0, floor_only=True),  # fly freely, but never into the ground
    )
    x, z = PLAYER_START
    hiker = character.build_character()
    speeds = (character.WALK_SPEED, character.RUN_SPEED)
    player = add_player(scene, hiker, (x, height_at(land.terrain, x, z), z), 180.0, speeds)
    path, walk = np.array(PATH_POINTS), character.WALK_SPEED
    add_hikers(scene, hiker, path, list(HIKER_STARTS), walk, partial(height_at, land.terrain))
    free = FreeFlyController(speed=6.0, pitch=-8.0)
    scene.add_system(WarmthSystem())  # after the player's CharacterSystem: this step's triggers
    camera = add_cameras(scene, player, free_camera, free, Camera(fov_y=65.0, near=0.1, far=400.0))
    lake = (land.lake_centre, land.lake_radius, land.lake_level)
    add_soundscape(scene, fire_at, *lake, hiker.animations)
    _add_sky(scene, seed)
    return camera


def _add_colliders(world, placed: list[list[int]]) -> None:
    """Colliders on the trees (play area and far forest) and the rocks; see TRUNK_COLLIDERS."""
    pines, broadleaves, rocks, _bushes, far_pines, far_broadleaves = placed
    kinds = (
        (pines + far_pines, TRUNK_COLLIDERS[0]),
        (broadleaves + far_broadleaves, TRUNK_COLLIDERS[1]),
        (rocks, ROCK_COLLIDER),
    )
    for entities, collider in kinds:
        for entity in entities:
            world.add_component(entity, collider)


def _add_sky(app: App, seed: int) -> None:
    """The four time-of-day skies the clock blends."""
    app.world.create_entity(Sky(sky_cubemaps(SKY_FACE_SIZE, seed)))


def _add_ferns(app: App, land: Land, rule: ScatterRule, count: int, seed: int) -> None:
    """Ferns of four kinds from one atlas: one model, so one draw per cell for all of them."""
    fern = models.fern(seed)
    ferns = scatter_entities(
        app.world, land.terrain, [fern], count, seed * 101 + 7, rule, (0.9, 1.6), 0.02
    )
    kinds = np.random.default_rng([seed, 7]).integers(0, models.FERN_VARIANTS, len(ferns))
    for entity, kind in zip(ferns, kinds, strict=True):
        app.world.add_component(entity, MeshRenderer(fern, atlas_index=int(kind)))


def _add_leaves(app: App, seed: int, broadleaves: list[int]) -> None:
    """Leaves falling from the broadleaf (of ``broadleaves``) nearest the view ahead of the
    start."""
    world = app.world
    trees = [(world.component(e, Transform), world.component(e, MeshRenderer)) for e in broadleaves]
    if not trees:
        return
    ahead = np.array(LEAVES_NEAR)
    t, r = min(trees, key=lambda tr: float(np.hypot(*(tr[0].position[[0, 2]] - ahead))))
    scale = float(t.scale[0])
    add_falling_leaves(app, tuple(t.position), r.model, seed, scale)


def _add_lamp(app: App, land: Land) -> None:
    x, z = 2.5, -3.0
    y = height_at(land.terrain, x, z)
    lamp = MeshRenderer(models.lamp_post())
    app.world.create_entity(Transform(position=(x, y, z)), lamp, LAMP_COLLIDER)
    app.world.create_entity(
        Transform(position=(x + 0.5, y + 2.1, z)),
        PointLight(color=(1.0, 0.75, 0.4), intensity=2.0, attenuation=(1.0, 0.25, 0.15)),
    )
