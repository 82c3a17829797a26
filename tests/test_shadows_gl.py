"""Shadows on a headless context: where they fall, soft edges, no acne, cutouts, stability."""

import numpy as np
import pytest

from engine.assets.shapes import box, plane
from engine.components import MeshRenderer, Transform
from engine.math.matrices import quat_from_yaw_pitch
from engine.systems.shadow import ShadowSettings
from game.models import fern
from tests.gl_scene import SIZE, model, top_down_scene

pytestmark = pytest.mark.gl


def _luma(pixels):
    return pixels.astype(float).mean(axis=2)


# The top-down camera 8 m over the ground with a 60-degree view: image pixels per metre.
PX_PER_M = SIZE[0] / (2 * 8 * np.tan(np.radians(30)))


def _add_cube(world) -> None:
    """A 1 m cube standing at the origin, which the default sun shadows towards +x."""
    world.create_entity(
        Transform(position=(0, 0.5, 0)), MeshRenderer(model(box(1, 1, 1), (0.8, 0.3, 0.2)))
    )


def _beside_cube(luma) -> tuple[float, float]:
    """(ground 1 m on the cube's shadow side, open ground 1.5 m on its sunny side)."""
    return luma[64, int(64 + 1.0 * PX_PER_M)], luma[64, int(64 - 1.5 * PX_PER_M)]


def test_cube_shadow_falls_away_from_the_sun_with_a_soft_edge(frames, golden):
    world, _ = top_down_scene()
    _add_cube(world)
    pixels = frames(world).render()
    golden("shadow_cube", pixels)
    luma = _luma(pixels)
    at = lambda x: luma[64, int(64 + x * PX_PER_M)]  # noqa: E731
    assert at(1.0) < 0.7 * at(-1.5)  # shadow on the far side from the sun
    assert at(-1.0) == pytest.approx(at(-3.0), abs=3)  # lit ground is even: no acne


def test_percentage_closer_filtering_widens_the_soft_edge(frames):
    """More taps, a wider penumbra; even one hardware-filtered tap is a ramp, not a step."""
    widths = []
    for taps in (1, 4, 9):
        # A coarse map, so one shadow texel spans a couple of pixels and the filter shows.
        settings = ShadowSettings(map_size=128, filter_taps=taps, cascades=1, distance=12)
        world, _ = top_down_scene(settings=settings)
        _add_cube(world)
        row = _luma(frames(world).render())[64, 72:100]  # from the cube's foot outwards
        shadow, lit = row.min(), row.max()
        assert lit - shadow > 50, "no shadow beside the cube"
        widths.append(int(((row > shadow + 4) & (row < lit - 4)).sum()))
    assert widths[0] >= 2 and widths[0] < widths[1] <= widths[2], widths


def test_flat_ground_under_a_low_sun_has_no_acne(frames):
    world, _ = top_down_scene(sun=(1.0, -0.35, 0.2))
    luma = _luma(frames(world).render())
    centre = luma[16:112, 16:112]
    assert centre.std() < 2.5, "self-shadowing speckles on a plane with nothing above it"


def test_shadows_can_be_turned_off(frames):
    world, _ = top_down_scene(settings=ShadowSettings(enabled=False))
    _add_cube(world)
    under, open_ground = _beside_cube(_luma(frames(world).render()))
    assert under == pytest.approx(open_ground, abs=2)


def test_cutout_fern_casts_the_shadow_of_its_leaves(frames, golden):
    world, _ = top_down_scene(sun=(0.0, -1.0, 1.0))  # the shadow falls towards +Z: down the image
    world.create_entity(Transform(position=(0, 0, 0), scale=3.0), MeshRenderer(fern()))
    pixels = frames(world).render()
    golden("shadow_fern", pixels)
    shadow = _luma(pixels)[74:100, 40:88]
    dark, light = (shadow < 120).mean(), (shadow > 150).mean()
    assert dark > 0.05 and light > 0.2  # leaves' shadow with gaps, not the card's rectangle


def test_moving_camera_keeps_shadow_pixels_stable(frames):
    world, cam = top_down_scene()
    _add_cube(world)
    frame = frames(world)
    # Slide the camera sideways by whole pixels: the image should shift, the shadow not shimmer.
    shots = []
    for step in range(3):
        world.component(cam, Transform).position = (step * 4 / PX_PER_M, 8, 0)
        shots.append(_luma(frame.render()))
    for step in (1, 2):
        shifted = np.roll(shots[0], -4 * step, axis=1)[:, 16:-16]
        assert np.abs(shifted - shots[step][:, 16:-16]).mean() < 1.0


def test_still_scene_does_not_redraw_shadow_maps(frames):
    world, _ = top_down_scene()
    _add_cube(world)
    frame = frames(world)
    shadow = frame.renderer.pass_named("shadow")
    frame.render()
    assert shadow.redrawn == 2
    frame.render()
    assert shadow.redrawn == 0


def test_far_cascades_draw_casters_lod_stand_ins(frames):
    from engine.assets.mesh import Material, Model, ModelPart
    from engine.assets.shapes import uv_sphere

    fine, coarse = uv_sphere(0.5, 32, 16), uv_sphere(0.5, 8, 4)
    world, _ = top_down_scene()
    ball = Model([ModelPart(fine, Material(name="ball"), lod_mesh=coarse)])
    world.create_entity(Transform(position=(0, 0.5, 0)), MeshRenderer(ball))
    frame = frames(world)
    frame.render()
    shadow = frame.renderer.pass_named("shadow")
    assert shadow.redrawn == 2  # both cascades drawn, and the ball is in both boxes
    ground = 2  # the plane's two triangles, in each cascade
    assert shadow.triangles == fine.triangle_count + coarse.triangle_count + 2 * ground


def test_only_batches_within_the_shadow_distance_receive(frames):
    world, cam = top_down_scene(settings=ShadowSettings(distance=20.0))
    world.component(cam, Transform).rotation = quat_from_yaw_pitch(0, -10)  # looking along -z
    near = model(box(1, 1, 1), (0.8, 0.3, 0.2))
    far = model(box(1, 1, 1), (0.2, 0.3, 0.8))
    world.create_entity(Transform(position=(0, 0.5, -8)), MeshRenderer(near))
    world.create_entity(Transform(position=(0, 0.5, -60)), MeshRenderer(far))
    frame = frames(world)
    shaders = frame.renderer.shaders
    asked: list[tuple[str, dict]] = []
    real_get = shaders.get
    shaders.get = lambda name, **defines: asked.append((name, defines)) or real_get(name, **defines)
    frame.render()
    entity_draws = [d for name, d in asked if name == "entity"]
    receiving = [d for d in entity_draws if d.get("SHADOW_CASCADES", 0) > 0]
    # The main view draws three batches (ground, near box, far box): the far one past the
    # 20 m reach without the shadow variant.
    assert len(entity_draws) == 3 and len(receiving) == 2


def test_shadows_end_at_the_shadow_distance(frames):
    """Past the distance the fade has reached 1: no shadow, however the map's taps land."""

    def shade(distance: float) -> tuple[float, float]:
        settings = ShadowSettings(distance=distance, fade=0.1)
        world, _ = top_down_scene(settings=settings)
        _add_cube(world)
        return _beside_cube(_luma(frames(world).render()))

    shadowed, lit = shade(20.0)  # the ground under the camera is 8 m away
    assert shadowed < 0.7 * lit
    beyond, lit = shade(6.0)
    assert beyond == pytest.approx(lit, abs=2)


def test_switching_the_shadow_pass_off_turns_shadows_off(frames):
    world, _ = top_down_scene()
    _add_cube(world)
    frame = frames(world)
    under, open_ground = _beside_cube(_luma(frame.render()))
    assert under < 0.7 * open_ground
    frame.renderer.pass_named("shadow").enabled = False
    under, open_ground = _beside_cube(_luma(frame.render()))
    assert under == pytest.approx(open_ground, abs=2)  # no stale map sampled


def test_vertex_shadows_fall_on_dense_meshes_from_the_vertex_shader(frames):
    """A material asking for shadows per vertex gets the variant that taps in its vertex
    shader, and on ground of small triangles the cube's shadow falls as it does per pixel."""
    world, _ = top_down_scene()
    ground = model(plane(10, 10, 80, 80), (0.8, 0.8, 0.8), vertex_shadows=True)
    world.create_entity(Transform(position=(0, 0.01, 0)), MeshRenderer(ground))
    _add_cube(world)
    frame = frames(world)
    shaders = frame.renderer.shaders
    asked: list[dict] = []
    real_get = shaders.get
    shaders.get = lambda name, **defines: asked.append(defines) or real_get(name, **defines)
    under, open_ground = _beside_cube(_luma(frame.render()))
    assert under < 0.7 * open_ground
    assert any(d.get("SHADOW_VERTEX") and d.get("SHADOW_CASCADES", 0) > 0 for d in asked)


def test_batches_wholly_past_the_vertex_distance_receive_per_vertex(frames):
    world, cam = top_down_scene(settings=ShadowSettings(distance=40.0, vertex_distance=20.0))
    world.component(cam, Transform).rotation = quat_from_yaw_pitch(0, -10)  # looking along -z
    for z, color in ((-8, (0.8, 0.3, 0.2)), (-30, (0.2, 0.3, 0.8))):
        world.create_entity(
            Transform(position=(0, 0.5, z)), MeshRenderer(model(box(1, 1, 1), color))
        )
    frame = frames(world)
    shaders = frame.renderer.shaders
    asked: list[tuple[float, dict]] = []
    real_get = shaders.get
    shaders.get = lambda name, **defines: asked.append(defines) or real_get(name, **defines)
    frame.render()
    receiving = [d for d in asked if d.get("SHADOW_CASCADES", 0) > 0]
    # The ground under the camera and the near box per pixel, the box at 30 m per vertex.
    assert sorted(bool(d.get("SHADOW_VERTEX")) for d in receiving) == [False, False, True]


def test_receivers_get_the_cascades_again_only_when_the_boxes_change(frames, monkeypatch):
    import engine.render.passes.shadow as shadow_pass

    world, cam = top_down_scene()
    _add_cube(world)
    frame = frames(world)
    writes: list[str] = []
    real_write = shadow_pass.write_array
    monkeypatch.setattr(
        shadow_pass,
        "write_array",
        lambda p, name, rows: writes.append(name) or real_write(p, name, rows),
    )
    first = frame.render()
    assert "u_shadow_matrix" in writes
    writes.clear()
    assert np.array_equal(frame.render(), first)  # a still scene: boxes held, nothing rewritten
    assert writes == []
    world.component(cam, Transform).position = (3.0, 8, 0)  # past the near box's margin
    frame.render()
    assert "u_shadow_matrix" in writes


def test_invalidated_maps_are_drawn_again(frames):
    world, _ = top_down_scene()
    _add_cube(world)
    frame = frames(world)
    shadow = frame.renderer.pass_named("shadow")
    first = frame.render()
    frame.render()
    assert shadow.redrawn == 0  # a still scene: the map is kept
    shadow.invalidate()
    assert np.array_equal(frame.render(), first) and shadow.redrawn == 2  # both cascades
