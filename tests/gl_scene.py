"""Small deterministic scenes rendered off-screen for GL tests."""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import Material, Model, ModelPart
from engine.assets.shapes import box, plane, uv_sphere
from engine.components import Camera, DirectionalLight, MeshRenderer, PointLight, Transform
from engine.extraction import default_extraction
from engine.math.matrices import quat_from_yaw_pitch
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.resources import ActiveCamera, Environment
from engine.systems.transform import TransformSystem
from engine.testing import extract, make_world, tick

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
