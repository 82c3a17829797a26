"""Golden images of the main pass: lighting, point-light falloff, fog and instancing."""

import numpy as np
import pytest

from engine.resources import Environment
from engine.systems.shadow import ShadowSettings
from tests.gl_scene import add_ball, add_boxes, add_lamp, lit_world, render

pytestmark = pytest.mark.gl


def test_lit_boxes_on_ground(ctx, golden):
    world = lit_world()
    add_boxes(world)
    add_ball(world)
    pixels, stats = render(ctx, world)
    # ground, one instanced batch of 3 boxes, the ball; and each again in both shadow cascades
    assert stats.draw_calls == 3 + 2 * 3
    assert pixels.reshape(-1, 3).std(axis=0).mean() > 10  # a scene, not one colour
    golden("lit_boxes", pixels)


def test_boxes_share_one_instanced_draw(ctx):
    world = lit_world()
    world.set_resource(ShadowSettings(enabled=False))  # the main view's draws alone
    add_boxes(world, count=9)
    _, stats = render(ctx, world)
    assert stats.draw_calls == 2
    assert stats.triangles == 2 + 9 * 12


def test_point_light_falls_off_with_distance(ctx, golden):
    world = lit_world(sun=False)
    world.resource(Environment).ambient = 0.05
    add_lamp(world, position=(0, 0.3, 0))
    pixels, _ = render(ctx, world)
    golden("point_light", pixels)
    # Ground brightness decreases from under the lamp outwards along the image row.
    row = pixels[82].astype(float).sum(axis=1)
    centre = row[64]
    assert centre > row[100] > row[125]
    assert pixels[82, 64, 0] > pixels[82, 64, 2]  # warm lamp colour


def test_fog_hides_distance(ctx):
    world = lit_world()
    world.resource(Environment).fog_density = 0.08
    pixels, _ = render(ctx, world)
    fog = np.array([0.6, 0.7, 0.8]) * 255
    near = np.abs(pixels[120].astype(float) - fog).mean()
    far = np.abs(pixels[60].astype(float) - fog).mean()
    assert far < near


def test_gpu_objects_are_released_when_nothing_uses_them(ctx):
    from engine.assets.mesh import Material, Model, ModelPart
    from engine.assets.shapes import box
    from engine.assets.textures import checker_texture
    from engine.components import MeshRenderer, Transform
    from engine.extraction import default_extraction
    from engine.render.framebuffer import RenderTarget
    from engine.render.renderer import Renderer
    from engine.render.textures import IDLE_FRAMES
    from engine.systems.transform import TransformSystem
    from engine.testing import extract, tick

    world = lit_world()
    textured = Model(
        [
            ModelPart(
                box(1, 1, 1), Material(texture=checker_texture(8, 2, (255,) * 4, (0, 0, 0, 255)))
            )
        ]
    )
    crate = world.create_entity(Transform(position=(0, 0.5, 0)), MeshRenderer(textured))
    renderer, system, target = Renderer(ctx), default_extraction(), RenderTarget(ctx, (32, 32))

    def frame():
        tick(world, TransformSystem())
        renderer.render(extract(world, system), target.fbo)

    frame()
    assert renderer.textures.count == 1 and renderer.mesh_count == 2
    world.delete_entity(crate)
    frame()
    assert renderer.mesh_count == 1
    for _ in range(IDLE_FRAMES + 1):
        frame()
    assert renderer.textures.count == 0
    target.release()
    renderer.release()


def test_clip_plane_cuts_away_geometry_below_it(ctx):
    import dataclasses

    from engine.render.framebuffer import RenderTarget, read_pixels
    from engine.render.renderer import Renderer
    from engine.systems.transform import TransformSystem
    from engine.testing import extract, tick
    from tests.gl_scene import SIZE

    world = lit_world()
    tick(world, TransformSystem())
    queue = extract(world)
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    renderer.render(queue, target.fbo)
    with_ground = read_pixels(target.fbo)
    clipped = dataclasses.replace(queue, clip_plane=np.array([0, 1, 0, -0.5], np.float32))
    renderer.render(clipped, target.fbo)
    without_ground = read_pixels(target.fbo)
    fog = (np.array(queue.fog_color) * 255).round()
    assert np.abs(with_ground[110].astype(float) - fog).mean() > 20  # ground visible
    assert np.abs(without_ground[110].astype(float) - fog).mean() < 2  # ground clipped
    target.release()
    renderer.release()


def test_far_batches_draw_their_lod_stand_in(ctx):
    from engine.assets.mesh import Material, Model, ModelPart
    from engine.assets.shapes import uv_sphere
    from engine.components import MeshRenderer, Transform
    from engine.quality import QualitySettings

    fine, coarse = uv_sphere(1.0, 32, 16), uv_sphere(1.0, 8, 4)
    ball = Model([ModelPart(fine, Material(name="ball"), lod_mesh=coarse)])

    def drawn(distance: float) -> int:
        world = lit_world()
        world.set_resource(ShadowSettings(enabled=False))  # the main view's draws alone
        world.create_entity(Transform(position=(0.0, 1.0, -distance)), MeshRenderer(ball))
        return render(ctx, world)[1].triangles

    near, far = drawn(5.0), drawn(QualitySettings().lod_distance + 20.0)
    assert near - far == fine.triangle_count - coarse.triangle_count
