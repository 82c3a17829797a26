"""The sky pass on a headless GL context: golden skies, depth, blending, seams, the horizon."""

import moderngl
import numpy as np
import pytest

from engine.assets.cubemap import CubeMapData
from engine.assets.shapes import box
from engine.components import Camera, MeshRenderer, Sky, Transform
from engine.math.matrices import forward_from_yaw_pitch, quat_from_yaw_pitch
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.resources import ActiveCamera, Environment
from engine.sky.generate import encode_srgb8, face_directions, generate_sky_maps
from engine.systems.daynight import set_time
from engine.systems.transform import TransformSystem
from engine.testing import extract, make_world, tick
from tests.gl_scene import SIZE, model, render

pytestmark = pytest.mark.gl

FACE = 64


@pytest.fixture(scope="module")
def maps():
    return generate_sky_maps(FACE, seed=0)


def sky_world(sky: Sky, yaw: float, pitch: float, fov: float = 90.0):
    world = make_world(SIZE)
    world.create_entity(sky)
    cam = world.create_entity(
        Transform(position=(0.0, 1.0, 0.0), rotation=quat_from_yaw_pitch(yaw, pitch)),
        Camera(fov_y=fov),
    )
    world.resource(ActiveCamera).entity = cam
    return world


def _no_discs() -> dict:
    return {"sun_disc": (0.0, 0.0, 0.0), "moon_disc": (0.0, 0.0, 0.0), "glow": (0.0, 0.0, 0.0)}


def _solid(color_linear) -> CubeMapData:
    rgb = encode_srgb8(np.broadcast_to(np.asarray(color_linear, float), (6, 8, 8, 3)), 0.0)
    return CubeMapData.from_array(np.concatenate([rgb, np.full((6, 8, 8, 1), 255, np.uint8)], 3))


# (hours, yaw, pitch): each looks where that time's sun or moon is. Yaw 0 looks north (-Z),
# -90 east, 180 south, 90 west.
TIMES = {
    "sky_night": (0.0, 180.0, 25.0),
    "sky_dawn": (6.0, -90.0, 12.0),
    "sky_day": (12.0, 180.0, 40.0),
    "sky_dusk": (18.0, 90.0, 12.0),
}


@pytest.mark.parametrize("name", list(TIMES))
def test_sky_at_four_times_of_day(ctx, golden, maps, name):
    hours, yaw, pitch = TIMES[name]
    world = sky_world(Sky(maps, rotation_speed=0.0), yaw, pitch)
    set_time(world, hours)
    pixels, stats = render(ctx, world)
    golden(name, pixels)
    top = pixels[:40].reshape(-1, 3).mean(axis=0)
    if name == "sky_day":
        assert top[2] > top[0] + 40  # blue
    elif name == "sky_night":
        assert top.max() < 80  # dark
    else:
        assert pixels[50:64].reshape(-1, 3).mean(axis=0)[0] > top[2]  # a warm low sky
    assert stats.draw_calls >= 2  # the dome and its sun or moon


def test_the_sun_disc_is_where_the_light_comes_from(ctx, maps):
    world = sky_world(Sky(maps, rotation_speed=0.0), 180.0, 40.0)
    set_time(world, 12.0)
    pixels, _ = render(ctx, world)
    brightest = np.unravel_index(pixels.astype(int).sum(axis=2).argmax(), pixels.shape[:2])
    # The noon sun is due south at 60 degrees: 20 degrees above the middle of a 90 degree view.
    expected_row = 64 - 64 * np.tan(np.radians(20.0))
    assert abs(brightest[1] - 64) <= 2 and abs(brightest[0] - expected_row) <= 2


def test_rotation_turns_the_clouds_but_not_the_sun(ctx, maps):
    def shot(cubemaps, rotation):
        world = sky_world(Sky(cubemaps, rotation=rotation, rotation_speed=0.0), 180.0, 40.0)
        set_time(world, 12.0)
        return render(ctx, world)[0]

    still, turned = shot(maps, 0.0), shot(maps, 30.0)
    assert np.abs(still.astype(int) - turned).mean() > 3  # the clouds moved
    # Over a clear sky the sun is the one brightest spot; a cloud in its glow can match it.
    clear = tuple(_solid((0.2, 0.4, 0.9)) for _ in maps)
    sun = [
        np.unravel_index(p.astype(int).sum(axis=2).argmax(), p.shape[:2])
        for p in (shot(clear, 0.0), shot(clear, 30.0))
    ]
    assert np.abs(np.subtract(*sun)).max() <= 1  # the sun stayed where the light is


def test_sky_only_fills_pixels_nothing_else_drew(ctx, maps):
    def scene(with_sky: bool):
        world = sky_world(Sky(maps, rotation_speed=0.0), 0.0, 10.0)
        if not with_sky:
            world.delete_entity(world.get_component(Sky)[0][0])
        crate = model(box(1, 1, 1), (1, 0, 0))
        world.create_entity(Transform(position=(0.0, 1.5, -3.0)), MeshRenderer(crate))
        set_time(world, 12.0)
        return render(ctx, world)[0]

    with_sky, without = scene(True), scene(False)
    clear = np.round(np.array(without[0, 0], float))
    crate = np.abs(without.astype(int) - clear).max(axis=2) > 3
    assert crate.mean() > 0.02  # the crate is in view
    assert np.array_equal(with_sky[crate], without[crate])  # and the sky did not touch it
    assert np.abs(with_sky[:20].astype(int) - without[:20]).mean() > 20  # the sky is above


def test_below_the_horizon_is_the_fog_colour_and_the_horizon_is_smooth(ctx, maps):
    world = sky_world(Sky(maps, rotation_speed=0.0), 0.0, 0.0)
    set_time(world, 12.0)
    pixels, _ = render(ctx, world)
    fog = np.array(world.resource(Environment).fog_color) * 255
    assert np.abs(pixels[70:].astype(float) - fog).max() <= 1.5  # cleared there, not drawn
    # The horizon is at row 64: just above it the sky has faded into the fog colour, so
    # fogged terrain meets it without an edge.
    rows = pixels.astype(float).mean(axis=1)
    assert np.abs(rows[62] - fog).max() < 3
    assert np.abs(np.diff(rows[58:72], axis=0)).max() < 3


def test_reflections_keep_the_whole_sky(ctx, maps):
    world = sky_world(Sky(maps, rotation_speed=0.0), 0.0, 30.0)
    set_time(world, 12.0)
    tick(world, TransformSystem())
    queue = extract(world)
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    try:
        renderer.render(queue, target.fbo)
        plain = read_pixels(target.fbo)
        queue.clip_plane = np.array([0.0, 1.0, 0.0, -1000.0], np.float32)  # clips the world
        renderer.render(queue, target.fbo)
        clipped = read_pixels(target.fbo)
    finally:
        target.release()
        renderer.release()
    assert np.array_equal(plain, clipped)


def test_two_maps_are_mixed_in_linear_light(ctx):
    a, b = (0.8, 0.1, 0.05), (0.05, 0.2, 0.9)
    sky = Sky((_solid(a), _solid(b)), weights=(0.25, 0.75), rotation_speed=0.0, **_no_discs())
    world = sky_world(sky, 0.0, 60.0)
    pixels, _ = render(ctx, world)
    expected = (0.25 * np.array(a) + 0.75 * np.array(b)) ** (1 / 2.2) * 255
    assert np.abs(pixels[10, 64].astype(float) - expected).max() <= 3


def test_cube_faces_meet_without_seams_on_screen(ctx):
    # A map whose colour is its direction: any face uploaded in the wrong place or turned
    # shows as a jump, and the pixel in the middle must show the forward direction's colour.
    dirs = face_directions(32)
    linear = (dirs * 0.5 + 0.5) ** 2.2
    rgb = encode_srgb8(linear, 0.0)
    cube = CubeMapData.from_array(np.concatenate([rgb, np.full((*rgb.shape[:3], 1), 255)], 3))
    # Looking at the corner where the left, top and front faces meet, high above the fog.
    sky = Sky((cube,), weights=(1.0,), rotation_speed=0.0, **_no_discs())
    world = sky_world(sky, 135.0, 50.0, fov=60.0)
    pixels, _ = render(ctx, world)
    image = pixels.astype(float)
    assert np.abs(np.diff(image, axis=0)).max() < 10
    assert np.abs(np.diff(image, axis=1)).max() < 10
    expected = (np.asarray(forward_from_yaw_pitch(135.0, 50.0)) * 0.5 + 0.5) * 255
    assert np.abs(image[64, 64] - expected).max() < 6


def test_renderer_release_frees_the_sky_textures(ctx, maps):
    world = sky_world(Sky(maps), 0.0, 10.0)
    set_time(world, 6.5)  # dawn and day blended: two maps on the GPU
    tick(world, TransformSystem())
    queue = extract(world)
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    cubes = _cube_textures(renderer)
    try:
        renderer.render(queue, target.fbo)
        assert _cube_textures(renderer) == cubes + 2
    finally:
        target.release()
        renderer.release()
    assert _cube_textures(renderer) == cubes


def _cube_textures(renderer: Renderer) -> int:
    """Cube maps alive on the context, from its ledger of live GL objects."""
    return sum(isinstance(t, moderngl.TextureCube) for t in renderer.gl_objects.live("texture"))


def test_sky_is_baked_once_while_it_looks_the_same(ctx, maps):
    from tests.gl_scene import Frames

    world = sky_world(Sky(maps, rotation_speed=0.0), 180.0, 40.0)
    set_time(world, 12.0)
    frames = Frames(ctx, world)
    try:
        first = frames.render()
        assert np.array_equal(frames.render(), first)
        sky = frames.renderer.pass_named("sky")
        assert sky.bakes == 1  # the second frame reused the map
        set_time(world, 18.0)
        dusk = frames.render()
        assert sky.bakes == 2 and np.abs(dusk.astype(int) - first).mean() > 10
    finally:
        frames.close()


def test_sun_and_moon_discs_are_skipped_when_out_of_view():
    from engine.frame.queue import CameraView
    from engine.math.matrices import look_at, perspective
    from engine.render.passes.sky import SUN_SIZE, in_view

    eye = np.zeros(3, np.float32)
    camera = CameraView(
        view=look_at(eye, np.array([0.0, 0.0, -1.0], np.float32)),
        projection=perspective(60.0, 16 / 9, 0.1, 500.0),
        position=eye,
        near=0.1,
        far=500.0,
    )
    ahead, behind = np.array([0.0, 0.3, -1.0]), np.array([0.0, 0.3, 1.0])
    edge = np.array([np.tan(np.radians(50.0)), 0.0, -1.0])  # centre 4 degrees off screen
    assert in_view(camera, ahead, SUN_SIZE) and not in_view(camera, behind, SUN_SIZE)
    assert in_view(camera, edge, SUN_SIZE)  # its disc still reaches in


def test_a_switched_off_pass_draws_nothing_until_switched_back_on(ctx, maps):
    from tests.gl_scene import Frames

    world = sky_world(Sky(maps, rotation_speed=0.0), 180.0, 40.0)
    frames = Frames(ctx, world)
    try:
        with_sky = frames.render()
        sky = frames.renderer.pass_named("sky")
        sky.enabled = False
        without = frames.render()
        fog = np.round(np.asarray(world.resource(Environment).fog_color) * 255)
        assert np.abs(without.reshape(-1, 3) - fog).max() <= 1  # only the clear colour
        assert np.abs(with_sky.reshape(-1, 3) - fog).max() > 20
        sky.enabled = True
        assert np.array_equal(frames.render(), with_sky)
    finally:
        frames.close()


def test_directions_turn_into_the_sky_frame_as_the_rotation_matrix_does():
    from engine.render.passes.sky import rotation_y, to_sky_frame

    rng = np.random.default_rng(3)
    for direction, angle in zip(rng.normal(size=(8, 3)), rng.uniform(-7, 7, 8), strict=True):
        expected = rotation_y(angle).T @ direction
        assert np.allclose(to_sky_frame(direction, angle), expected, atol=1e-6)
