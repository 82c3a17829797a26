"""Small deterministic scenes rendered off-screen for GL tests."""

from __future__ import annotations

import numpy as np

from engine.app import App
from engine.assets.mesh import Material, Model, ModelPart
from engine.assets.shapes import box, plane, uv_sphere
from engine.components import (
    Camera,
    DirectionalLight,
    GuiNode,
    MeshRenderer,
    PointLight,
    Terrain,
    TextLabel,
    Transform,
)
from engine.components.water import WaterSurface
from engine.extraction import default_extraction
from engine.gui.layout import Place
from engine.math.matrices import quat_from_yaw_pitch
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.resources import ActiveCamera, Environment
from engine.systems.transform import TransformSystem
from engine.testing import extract, make_world, tick
from engine.world import World

SIZE = (128, 128)


def model(mesh, color, **material) -> Model:
    return Model([ModelPart(mesh, Material(base_color=(*color, 1.0), **material))])


def lit_world(sun=True):
    world = make_world(SIZE)
    ground = model(plane(20, 20), (0.35, 0.6, 0.3))
    world.create_entity(Transform(), MeshRenderer(ground))
    cam = world.create_entity(
        Transform(position=(0, 4, 8), rotation=quat_from_yaw_pitch(0, -25)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    world.resource(Environment).fog_color = (0.6, 0.7, 0.8)
    if sun:
        world.create_entity(DirectionalLight(direction=(-0.5, -1.0, -0.4)))
    return world


def add_boxes(world, count=3):
    crate = model(box(1, 1, 1), (0.8, 0.35, 0.2), reflectivity=0.6, shine_damper=8)
    for i in range(count):
        x = (i - (count - 1) / 2) * 2.0
        world.create_entity(Transform(position=(x, 0.5, 0)), MeshRenderer(crate))
    return crate


def add_ball(world):
    ball = model(uv_sphere(0.8, 16, 32), (0.9, 0.9, 0.9), reflectivity=1.0, shine_damper=20)
    world.create_entity(Transform(position=(0, 0.8, 2)), MeshRenderer(ball))


def add_lamp(world, position=(0, 0.6, 1), color=(1.0, 0.6, 0.2)):
    world.create_entity(
        Transform(position=position),
        PointLight(color=color, intensity=3.0, attenuation=(1, 0.3, 0.6)),
    )


def render(ctx, world) -> tuple[np.ndarray, object]:
    tick(world, TransformSystem())
    queue = extract(world)
    renderer = Renderer(ctx)
    target = RenderTarget(ctx, SIZE)
    try:
        renderer.render(queue, target.fbo)
        return read_pixels(target.fbo), renderer.stats
    finally:
        target.release()
        renderer.release()


class Frames:
    """One renderer and target kept across frames, as the App keeps them."""

    def __init__(self, ctx, world, size=SIZE):
        self.world, self.system = world, default_extraction()
        self.renderer, self.target = Renderer(ctx), RenderTarget(ctx, size)

    def render(self, dtype=np.uint8) -> np.ndarray:
        tick(self.world, TransformSystem())
        self.renderer.render(extract(self.world, self.system), self.target.fbo)
        return read_pixels(self.target.fbo).astype(dtype)

    def close(self) -> None:
        self.target.release()
        self.renderer.release()


def app_scene(app: App) -> App:
    """The lit boxes, ball and lamp on a ground, and a text label, in ``app`` at render
    scale 0.5: a frame with every stage in it."""
    world = app.world
    world.create_entity(Transform(), MeshRenderer(model(plane(20, 20), (0.35, 0.6, 0.3))))
    camera = world.create_entity(
        Transform(position=(0, 4, 8), rotation=quat_from_yaw_pitch(0, -25)), Camera()
    )
    app.set_camera(camera)
    world.create_entity(DirectionalLight(direction=(-0.5, -1.0, -0.4)))
    add_boxes(world)
    add_ball(world)
    add_lamp(world)
    world.create_entity(GuiNode(Place(4, 4, 120, 20)), TextLabel("whole", size_px=16))
    app.quality.render_scale = 0.5
    return app


def top_down_scene(sun=(1.0, -1.0, 0.0), settings=None) -> tuple[World, int]:
    """A grey ground seen straight down from 8 m, lit by ``sun``; returns (world, camera)."""
    world = make_world(SIZE)
    world.create_entity(Transform(), MeshRenderer(model(plane(10, 10), (0.8, 0.8, 0.8))))
    cam = world.create_entity(
        Transform(position=(0, 8, 0), rotation=quat_from_yaw_pitch(0, -90)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    world.resource(Environment).fog_density = 0.0
    world.resource(Environment).ambient = 0.2
    world.create_entity(DirectionalLight(direction=sun))
    if settings is not None:
        world.set_resource(settings)
    return world, cam


def terrain_world(terrain: Terrain, position, yaw=0.0, pitch=-20.0, fog=0.004, sun=True) -> World:
    """``terrain`` seen from ``position`` (yaw, pitch in degrees) through fog, sunlit."""
    world = make_world(SIZE)
    world.create_entity(terrain)
    cam = world.create_entity(
        Transform(position=position, rotation=quat_from_yaw_pitch(yaw, pitch)),
        Camera(far=1000.0),
    )
    world.resource(ActiveCamera).entity = cam
    env = world.resource(Environment)
    env.fog_color, env.fog_density = (0.62, 0.72, 0.82), fog
    if sun:
        world.create_entity(DirectionalLight(direction=(-0.5, -0.8, -0.3)))
    return world


FLOOR = (0.75, 0.45, 0.25)  # sandy orange: far from the sky's colour
SKY = (0.55, 0.7, 0.9)
PILLAR = (0.95, 0.85, 0.1)


def pool(camera_position, yaw, pitch, water=True, pillar=True, **tile):
    """A flat floor 0.6 m under a 12 m water tile, a yellow pillar beyond it, a sun (the
    water and weather GL tests)."""
    world = make_world(SIZE)
    env = world.resource(Environment)
    env.fog_color, env.fog_density, env.ambient = SKY, 0.0, 0.35
    world.create_entity(Transform(position=(0, -0.6, 0)), MeshRenderer(model(plane(40, 40), FLOOR)))
    if pillar:
        world.create_entity(
            Transform(position=(0, 1.2, -8.5)), MeshRenderer(model(box(1.5, 3.6, 1.5), PILLAR))
        )
    if water:
        world.create_entity(WaterSurface(size=12.0, height=0.0, **tile))
    cam = world.create_entity(
        Transform(position=camera_position, rotation=quat_from_yaw_pitch(yaw, pitch)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    world.create_entity(DirectionalLight(direction=(0.3, -1.0, 0.5)))
    return world, cam
