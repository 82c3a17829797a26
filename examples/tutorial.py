"""The tutorial's scene (docs/tutorial.md): hills with a lake, a sky, a few hundred trees and
rocks, a glowing lamp, a model from another tool, a camera aimed at the lake, and a system
of our own. ``python examples/tutorial.py [--headless] [--frames N] [--out PNG]``."""

from __future__ import annotations

import argparse
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

import engine as ng
from engine.assets.shapes import box, cylinder, merge, transform_matrix, uv_sphere
from engine.assets.textures import wood_texture
from engine.sky import sky_cubemaps
from engine.terrain import (
    HeightGenerator,
    ScatterRule,
    carve_basin,
    height_at,
    scatter_entities,
    terrain_from_function,
)

LAKE = (10.0, -40.0)  # world x, z of the lake's centre


# 1. A component is plain data; a system does one thing to every entity that has it.
@dataclass(slots=True)
class Bobbing:
    """Floats up and down about ``rest`` (a buoy, a lantern on a string)."""

    rest: float
    height: float = 0.3
    period: float = 3.0


class BobbingSystem(ng.System):
    """Moves each Bobbing entity along a sine of the clock's time."""

    def update(self, world, dt):
        now = world.resource(ng.Clock).time + dt  # Clock.time is the start of this step
        for _, (transform, bob) in world.get_components(ng.Transform, Bobbing):
            x, _, z = transform.position
            y = bob.rest + bob.height * np.sin(2.0 * np.pi * now / bob.period)
            transform.position = (x, y, z)


# 2. Models: made from the engine's shapes here; any OBJ, glTF or COLLADA file works too.
def tree_model() -> ng.Model:
    bark = ng.Material(base_color=(0.45, 0.3, 0.2, 1.0))
    leaves = ng.Material(base_color=(0.25, 0.5, 0.2, 1.0))
    trunk = cylinder(0.25, 0.18, 3.0, 8)
    crown = merge([(uv_sphere(1.6, 12, 8), transform_matrix((0.0, 3.6, 0.0)))], "crown")
    return ng.Model([ng.ModelPart(trunk, bark), ng.ModelPart(crown, leaves)], source="tree")


def rock_model() -> ng.Model:
    stone = ng.Material(base_color=(0.5, 0.5, 0.48, 1.0))
    return ng.Model.single(uv_sphere(0.7, 10, 6), stone)


def lamp_model() -> ng.Model:
    wood = ng.Material(base_color=(0.4, 0.28, 0.18, 1.0))
    glass = ng.Material(base_color=(1.0, 0.9, 0.7, 1.0), emissive=(1.0, 0.7, 0.35))
    post = box(0.15, 2.4, 0.15)
    lantern = merge([(box(0.3, 0.35, 0.3), transform_matrix((0.0, 1.4, 0.0)))], "lantern")
    return ng.Model(
        [ng.ModelPart(merge([(post, np.eye(4))], "post"), wood), ng.ModelPart(lantern, glass)]
    )


def write_crate(folder: Path) -> tuple[Path, Path]:
    """A crate as another tool would export it, an OBJ (no MTL) and its texture: the files
    this scene loads. Your own files go the same way."""
    corners = [(x, y, z) for x in (-0.5, 0.5) for y in (0.0, 1.0) for z in (-0.5, 0.5)]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    lines = [f"v {x} {y} {z}" for x, y, z in corners] + ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    lines += [f"f {a}/1 {b}/2 {c}/3 {d}/4" for a, b, c, d in faces]
    model = folder / "crate.obj"
    model.write_text("\n".join(lines) + "\n")
    texture = folder / "crate.png"
    Image.fromarray(wood_texture(64).pixels).save(texture)
    return model, texture


# 3. The scene.
def build(app: ng.App, assets: Path) -> int:
    """Fill ``app.world``; returns the camera."""
    world = app.world
    hills = HeightGenerator(seed=3, amplitude=12.0, scale=3.0)
    lake = carve_basin(hills.grid, centre=LAKE, radius=14.0, depth=4.0)
    land = terrain_from_function(lake, 129, 240.0, origin=(-120.0, -120.0))
    world.create_entity(land)  # no layers given: the engine's own grass, dirt and rock
    world.create_entity(lake.water_surface())
    world.create_entity(ng.Sky(sky_cubemaps(128, seed=3)))
    world.create_entity(ng.DirectionalLight(direction=(-0.4, -0.8, -0.45)))

    def dry(x, z):  # keep out of the lake and off the camera's spot
        return (np.hypot(x - LAKE[0], z - LAKE[1]) > 20.0) & (np.hypot(x, z) > 6.0)

    trees = ScatterRule(max_slope=22.0, where=dry)
    scatter_entities(world, land, [tree_model()], 300, seed=1, rule=trees)
    rocks = ScatterRule(max_slope=35.0, where=dry)
    scatter_entities(world, land, [rock_model()], 80, seed=2, rule=rocks, scale=(0.5, 1.5))

    x, z = 4.0, -12.0
    ground = height_at(land, x, z)
    ng.spawn(world, lamp_model(), position=(x, ground, z))
    world.create_entity(
        ng.Transform(position=(x, ground + 1.4, z)),
        ng.PointLight(color=(1.0, 0.75, 0.45), attenuation=(1.0, 0.3, 0.2)),
    )
    crate, planks = write_crate(assets)  # loaded once, then shared: one instanced draw
    for i in range(3):
        cx, cz = x + 1.5 + i * 1.2, z + 0.5
        place = (cx, height_at(land, cx, cz), cz)
        ng.spawn(world, crate, texture=planks, position=place, rotation=ng.rotation(yaw=25.0 * i))
    buoy = ng.spawn(world, rock_model(), position=(LAKE[0], lake.water_level, LAKE[1]), scale=0.4)
    world.add_component(buoy, Bobbing(rest=lake.water_level))
    app.add_system(BobbingSystem())

    camera = world.create_entity(
        ng.Transform(position=(-6.0, height_at(land, -6.0, 4.0) + 6.0, 4.0)),
        ng.Camera(fov_y=60.0, far=400.0),
        ng.FreeFlyController(),
    )
    world.component(camera, ng.Transform).look_at((LAKE[0], lake.water_level, LAKE[1]))
    app.set_camera(camera)
    return camera


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--headless", action="store_true")
    parser.add_argument("--frames", type=int, default=None)
    parser.add_argument("--out", default="tutorial.png")
    args = parser.parse_args()
    app = ng.App(size=(960, 540), headless=args.headless or None)
    with tempfile.TemporaryDirectory() as folder:
        build(app, Path(folder))
        app.run(frames=args.frames if args.frames is not None or app.window else 30)
    app.screenshot(args.out)
    app.close()


if __name__ == "__main__":
    main()
