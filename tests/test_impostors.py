"""Impostors: far static instances drawn as camera-facing quads from baked views."""

import math

import numpy as np
import pytest

from engine.assets.mesh import Material, Model, ModelPart
from engine.assets.shapes import box, transform_matrix
from engine.components import Camera, DirectionalLight, MeshRenderer, Transform
from engine.extraction import ExtractionSchedule
from engine.frame.impostors import ImpostorDraw, impostor_rows
from engine.math.matrices import quat_from_yaw_pitch
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Environment
from engine.systems.batches import BatchSystem
from engine.systems.shadow import ShadowSettings
from engine.systems.transform import TransformSystem
from engine.systems.view import ViewSystem
from engine.testing import extract, make_world, tick

IMPOSTOR_DISTANCE = QualitySettings().impostor_distance


def _against_blue(camera_at: Transform, fov_y: float, quality: QualitySettings):
    """A sunlit world with no fog or shadows and a blue sky, seen from ``camera_at``
    through a narrow lens, so a far tree fills the view and its outline counts."""
    from tests.gl_scene import SIZE

    world = make_world(SIZE)
    world.set_resource(quality)
    world.set_resource(ShadowSettings(enabled=False))
    world.resource(Environment).fog_density = 0.0
    world.resource(Environment).fog_color = (0.0, 0.0, 1.0)
    world.create_entity(DirectionalLight(direction=(-0.5, -1.0, -0.4)))
    camera = world.create_entity(camera_at, Camera(fov_y=fov_y, far=1000.0))
    world.resource(ActiveCamera).entity = camera
    return world


def _row_of_boxes(depths):
    part = ModelPart(box(1.0, 2.0, 1.0), Material(name="post"), lod_mesh=box(1.0, 2.0, 1.0))
    world = make_world()
    camera = world.create_entity(Transform(position=(0.0, 1.0, 0.0)), Camera(far=1000.0))
    world.resource(ActiveCamera).entity = camera
    post = Model([part])
    for z in depths:
        world.create_entity(Transform(position=(0.0, 0.0, -z)), MeshRenderer(post))
    return world, camera


def test_instances_past_the_impostor_distance_become_impostors_and_come_back():
    limit = IMPOSTOR_DISTANCE
    depths = [limit + 15.0, limit + 25.0, limit + 40.0]  # one cell: one batch, none fading
    world, camera = _row_of_boxes(depths)
    tick(world, TransformSystem())
    schedule = ExtractionSchedule([ViewSystem(), BatchSystem(cell_size=1000.0)])
    queue = extract(world, schedule)
    assert queue.batches == []
    (draw,) = queue.impostors
    assert draw.instance_count == 3
    np.testing.assert_allclose(sorted(-draw.positions[:, 2]), depths, rtol=1e-5)
    np.testing.assert_allclose(draw.scales, 1.0, rtol=1e-5)
    world.component(camera, Transform).position = (0.0, 1.0, -limit)  # walk up to them
    tick(world, TransformSystem())
    queue = extract(world, schedule)
    assert queue.impostors == []
    assert sum(b.instance_count for b in queue.batches) == 3


def test_no_impostor_distance_keeps_every_instance_a_batch():
    world, _ = _row_of_boxes([500.0])
    world.set_resource(QualitySettings(impostor_distance=math.inf))
    tick(world, TransformSystem())
    queue = extract(world, ExtractionSchedule([ViewSystem(), BatchSystem()]))
    assert queue.impostors == [] and len(queue.batches) == 1


def test_impostor_draws_take_yaw_and_scale_from_the_instance_matrix():
    matrices = np.stack(
        [transform_matrix((1.0, 2.0, 3.0), yaw, 2.5) for yaw in (0.0, 0.5, -2.0)]
    ).astype(np.float32)
    mesh = box(1.0, 1.0, 1.0)
    draw = ImpostorDraw(mesh, Material(), impostor_rows(matrices))
    np.testing.assert_allclose(draw.yaws, [0.0, 0.5, -2.0], atol=1e-5)
    np.testing.assert_allclose(draw.scales, 2.5, rtol=1e-5)
    np.testing.assert_allclose(draw.positions, [[1.0, 2.0, 3.0]] * 3)


@pytest.mark.gl
def test_a_far_tree_as_an_impostor_looks_like_its_mesh(ctx):
    from game.presets import forest_tree
    from tests.gl_scene import render

    tree = forest_tree(0)
    distance = IMPOSTOR_DISTANCE + 20.0

    def drawn(quality: QualitySettings):
        at = Transform(position=(0.0, 3.0, distance), rotation=quat_from_yaw_pitch(0, 0))
        world = _against_blue(at, 4.0, quality)
        world.create_entity(
            Transform(position=(0.0, 0.0, 0.0), rotation=quat_from_yaw_pitch(30, 0)),
            MeshRenderer(tree),
        )
        return render(ctx, world)

    impostor, stats = drawn(QualitySettings())
    assert stats.triangles == 2 * len(tree.parts)  # a quad a part
    mesh, _ = drawn(QualitySettings(impostor_distance=math.inf))
    sky = np.array([0, 0, 255])
    covered = [np.abs(p.astype(int) - sky).sum(axis=2) > 30 for p in (impostor, mesh)]
    union, both = covered[0] | covered[1], covered[0] & covered[1]
    assert covered[1].sum() > 500  # the tree fills a good part of the view
    assert both.sum() / union.sum() > 0.5
    means = [
        p[c].astype(float).mean(axis=0) for p, c in zip((impostor, mesh), covered, strict=True)
    ]
    assert np.abs(means[0] - means[1]).max() < 25, means


def test_full_detail_switches_impostors_off_and_back():
    from engine.bench.presets import full_detail

    world = make_world()
    held = QualitySettings(full_detail_budget=10)
    world.set_resource(held)
    with full_detail(world):
        quality = world.resource(QualitySettings)
        assert math.isinf(quality.impostor_distance) and math.isinf(quality.lod_distance)
        assert quality.full_detail_budget == 10  # the other knobs as they were
    assert world.resource(QualitySettings) is held


def _coverage_across_a_switch(ctx, limit_name: str, model: Model, **fixed: float) -> dict:
    """What covers the sky at the far level, the near level and half-way across the band
    where the first gives way to the second (``limit_name`` set to the instance's gap, the
    ``fixed`` settings as given)."""
    from tests.gl_scene import render

    distance = 150.0

    def drawn(limit: float):
        quality = QualitySettings(**{limit_name: limit, **fixed})
        world = _against_blue(Transform(position=(0.0, 1.0, distance)), 3.0, quality)
        world.create_entity(Transform(position=(0.0, 1.0, 0.0)), MeshRenderer(model))
        pixels, stats = render(ctx, world)
        covered = np.abs(pixels.astype(int) - (0, 0, 255)).sum(axis=2) > 30
        return covered, stats.draw_calls

    _, radius = model.parts[0].mesh.bounds()
    gap = distance - radius
    return {"far": drawn(gap - 30.0), "near": drawn(gap + 30.0), "fading": drawn(gap)}


def _assert_dithered_between(levels: dict, hole_tolerance: float) -> None:
    (far, far_draws), (near, near_draws), (fading, fading_draws) = (
        levels["far"],
        levels["near"],
        levels["fading"],
    )
    assert fading_draws == far_draws + near_draws  # both levels drawn in the band
    both, either = near & far, near | far
    assert np.mean(fading[both]) >= 1.0 - hole_tolerance  # no holes where both cover
    assert not np.any(fading & ~either)  # nothing neither level draws
    only_one = either & ~both
    assert only_one.sum() > 30  # the levels differ enough for the dither to show
    assert 0.25 < np.mean(fading[only_one]) < 0.75  # each level keeps about half


@pytest.mark.gl
def test_a_mesh_and_its_stand_in_dither_into_each_other_across_the_lod_distance(ctx):
    from engine.assets.shapes import uv_sphere

    ball = Model(
        [ModelPart(uv_sphere(1.0, 32, 16), Material(name="ball"), lod_mesh=uv_sphere(1.0, 5, 3))]
    )
    levels = _coverage_across_a_switch(ctx, "lod_distance", ball, impostor_distance=math.inf)
    _assert_dithered_between(levels, hole_tolerance=0.0)


@pytest.mark.gl
def test_a_stand_in_and_its_impostor_dither_into_each_other(ctx):
    from game.presets import forest_tree

    levels = _coverage_across_a_switch(ctx, "impostor_distance", forest_tree(0), lod_distance=1.0)
    # A quad's cut-out edge and the mesh's differ by a pixel here and there.
    _assert_dithered_between(levels, hole_tolerance=0.05)


@pytest.mark.gl
def test_a_bake_is_read_back_from_the_asset_cache(ctx, monkeypatch):
    from engine.render.framebuffer import RenderTarget
    from engine.render.impostors import ImpostorCache
    from engine.render.renderer import Renderer
    from game.presets import forest_tree

    part = forest_tree(3).parts[1]
    renderer = Renderer(ctx)
    target = RenderTarget(ctx, (8, 8))
    target.fbo.use()  # a bake binds its own framebuffer, then the one it found
    try:
        first = ImpostorCache(ctx).get(renderer, part.mesh, part.material)
        baked = first.albedo.read()

        def no_render(*args):
            raise AssertionError("baked again: the cache was not read")

        monkeypatch.setattr(ImpostorCache, "_render", no_render)
        again = ImpostorCache(ctx).get(renderer, part.mesh, part.material)
        assert again.albedo.read() == baked
        assert again.normals.read() == first.normals.read()
        first.release()
        again.release()
    finally:
        renderer.release()
        target.release()
