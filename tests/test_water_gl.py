"""Water on a headless context: refraction from above, reflection at grazing angles, soft
shores, occlusion skipping, and the two refraction modes."""

import numpy as np
import pytest

from engine.assets.shapes import box, plane
from engine.components import Camera, DirectionalLight, MeshRenderer, Transform
from engine.components.water import WaterSurface
from engine.math.matrices import quat_from_axis_angle, quat_from_yaw_pitch
from engine.render.renderer import Renderer
from engine.resources import ActiveCamera, Environment
from engine.systems.transform import TransformSystem
from engine.systems.water import WaterSettings
from engine.testing import extract, make_world, tick
from tests.gl_scene import FLOOR, SIZE, SKY, model, pool

pytestmark = pytest.mark.gl


def _pair(frames, *args, **kw):
    """The view with water, and the same view without it."""
    wet = frames(pool(*args, **kw)[0]).render(np.int16)
    dry = frames(pool(*args, water=False, **kw)[0]).render(np.int16)
    return wet, dry


def test_from_above_the_floor_shows_through(frames, golden):
    wet, dry = _pair(frames, (0, 6, 0), 0, -90)
    golden("water_above", wet.astype(np.uint8))
    centre, floor = wet[40:88, 40:88].mean(axis=(0, 1)), dry[40:88, 40:88].mean(axis=(0, 1))
    # Refraction dominates: still the floor's warm colour, a little darkened and tinted.
    assert centre[0] > centre[2] + 20
    assert np.abs(centre - floor).max() < 60
    assert np.abs(centre - SKY_RGB).max() > 60  # not the sky's reflection
    # The waves bend the floor's texture-free colour only a little, but visibly move.
    assert wet[40:88, 40:88].std(axis=(0, 1)).max() > 0.5


SKY_RGB = np.array(SKY) * 255


def test_from_a_low_angle_the_water_mirrors_the_pillar_and_sky(frames, golden):
    wet, dry = _pair(frames, (0, 0.6, 7.5), 0, -4)
    golden("water_low_angle", wet.astype(np.uint8))
    no_pillar = frames(pool((0, 0.6, 7.5), 0, -4, pillar=False)[0]).render(np.int16)
    # Below the pillar's base the water shows it upside down: yellow where the dry floor is
    # orange and the pillar-free water is sky-coloured.
    rows, column = slice(64, 80), slice(58, 70)
    mirrored = wet[rows, column].mean(axis=(0, 1))
    assert mirrored[0] > 130 and mirrored[2] < mirrored[1] - 35
    assert np.abs(mirrored - no_pillar[rows, column].mean(axis=(0, 1))).max() > 40
    # Away from the pillar, grazing water reflects the sky: bluish where the floor is orange.
    side, floor = wet[rows, 5:30].mean(axis=(0, 1)), dry[rows, 5:30].mean(axis=(0, 1))
    assert side[2] > floor[2] + 50 and floor[2] < floor[0] - 50


def _shore(edge_softness: float, reflectivity: float = 0.8):
    """A ramp rising out of the water towards the top of the image."""
    world = make_world(SIZE)
    env = world.resource(Environment)
    env.fog_color, env.fog_density, env.ambient = SKY, 0.0, 0.4
    ramp = quat_from_axis_angle((1.0, 0.0, 0.0), 12.0)  # rises towards -z
    world.create_entity(
        Transform(position=(0, 0.0, -2.0), rotation=ramp),
        MeshRenderer(model(plane(30, 30), FLOOR)),
    )
    world.create_entity(
        WaterSurface(
            size=30.0,
            tint=(0.05, 0.15, 0.35),
            murk_depth=0.4,
            edge_softness=edge_softness,
            reflectivity=reflectivity,
        )
    )
    cam = world.create_entity(
        Transform(position=(0, 5.0, 1.0), rotation=quat_from_yaw_pitch(0, -75)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    world.create_entity(DirectionalLight(direction=(0.3, -1.0, 0.5)))
    return world


def _steepest_step(pixels) -> float:
    """The biggest colour change from one row to the next, averaged across the image."""
    rows = pixels[:, 8:120].mean(axis=1)
    return float(np.abs(np.diff(rows, axis=0)).max())


def test_shoreline_fades_softly_into_the_ground(frames, golden):
    soft = frames(_shore(0.4)).render(np.int16)
    golden("water_shoreline", soft.astype(np.uint8))
    # Dry ground at the top, deep tinted water at the bottom.
    top, bottom = soft[5:15].mean(axis=(0, 1)), soft[-15:-5].mean(axis=(0, 1))
    assert top[0] > top[2] + 80
    assert bottom[2] - bottom[0] > top[2] - top[0] + 80
    # Without the sun's glints (which the shallows calm anyway), compare with a hard edge.
    hard = _steepest_step(frames(_shore(0.001, reflectivity=0.0)).render(np.int16))
    assert hard > 6, "a hard shore should show a line (test sanity)"
    assert _steepest_step(frames(_shore(0.4, reflectivity=0.0)).render(np.int16)) < 0.4 * hard


def test_hidden_water_skips_its_reflection(frames):
    world, _ = pool((0, 0.6, 7.5), 0, -4)
    wall = world.create_entity(
        Transform(position=(0, 1, 6.5)), MeshRenderer(model(box(20, 6, 0.2), (0.3, 0.3, 0.3)))
    )
    frame = frames(world)
    outputs = lambda: frame.renderer.outputs  # noqa: E731  (a fresh one every frame)
    frame.render(np.int16)
    assert 0 in outputs().reflections  # no history yet: drawn
    frame.render(np.int16)
    assert outputs().reflections == {}  # the depth test hid every water pixel
    world.delete_entity(wall)
    first = frame.render(np.int16)  # visible again: shown without a reflection for one frame
    assert outputs().reflections == {}
    second = frame.render(np.int16)
    assert 0 in outputs().reflections
    assert np.abs(first - second).mean() > 1.0


def test_refraction_drawn_as_a_pass_looks_like_the_copy(frames):
    world, _ = pool((0, 2.5, 7.0), 0, -20)
    copy = frames(world).render(np.int16)
    world.set_resource(WaterSettings(refraction="pass", refraction_scale=1.0))
    drawn = frames(world).render(np.int16)
    assert np.abs(copy - drawn).mean() < 3.0
    dry = frames(pool((0, 2.5, 7.0), 0, -20, water=False)[0]).render(np.int16)
    assert np.abs(copy - dry).mean() > 3.0  # the water is there in both


def test_a_target_without_a_readable_depth_draws_the_refraction_instead(ctx):
    # A window's default framebuffer: its depth format is the driver's, so no blit copy.
    world, _ = pool((0, 2.5, 7.0), 0, -20)
    tick(world, TransformSystem())
    renderer = Renderer(ctx)
    color = ctx.texture(SIZE, 4)
    depth = ctx.depth_renderbuffer(SIZE)
    with_depth = ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
    without = ctx.framebuffer(color_attachments=[color])
    try:
        copied = renderer.render(extract(world), with_depth).draw_calls
        assert renderer.outputs.refractions[0][0] not in (None, color)
        drawn = renderer.render(extract(world), without).draw_calls
        assert renderer.outputs.refractions[0][0] not in (None, color)
        # What lies under the water was drawn again, from the same eye, not copied.
        assert drawn > copied
        again = renderer.render(extract(world), with_depth).draw_calls
        assert again == copied
    finally:
        ctx.detect_framebuffer(0).use()
        without.release()
        with_depth.release()
        depth.release()
        color.release()
        renderer.release()


def test_a_switched_off_reflection_leaves_the_surface_nothing_stale(frames):
    # Passes once handed results on through their own attributes, kept from the last frame
    # they ran: with the reflection off, the surface read old ones, and a second water
    # height coming into view raised IndexError.
    world, _ = pool((0, 2.5, 7.0), 0, -20)
    frame = frames(world)
    frame.render()
    assert 0 in frame.renderer.outputs.reflections
    frame.renderer.pass_named("water_reflection").enabled = False
    world.create_entity(WaterSurface(size=3.0, height=0.3, centre=(2.0, 3.0)))
    frame.render()
    assert frame.renderer.outputs.reflections == {}
    assert len(frame.renderer.outputs.refractions) == 2  # both heights drawn, unreflected
