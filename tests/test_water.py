"""Water without GL: the mirrored camera, clip planes, Fresnel, wave drift, maps, extraction."""

import math

import numpy as np
import pytest
from PIL import Image

from engine.assets.mesh import ImageData, Material, Model, ModelPart
from engine.assets.normal_maps import decode_normal_map
from engine.assets.shapes import box
from engine.assets.water_maps import load_water_maps, slopes, water_maps, wave_heights
from engine.components import Camera, DirectionalLight, MeshRenderer, Transform
from engine.components.water import WaterSurface
from engine.errors import AssetError
from engine.extraction import default_extraction
from engine.frame.queue import CameraView
from engine.math.matrices import perspective, quat_from_yaw_pitch, view_from_world
from engine.math.transforms import compose_matrices
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Clock
from engine.systems.transform import TransformSystem
from engine.systems.water import (
    CLIP_OFFSET,
    WATER_F0,
    WaterSettings,
    camera_pitch,
    fresnel,
    group_by_height,
    mirrored_camera,
    reflection_clip_plane,
    reflection_matrix,
    refraction_clip_plane,
    screen_rect,
    tile_corners,
    wave_offset,
)
from engine.testing import extract, make_world, tick


def _camera(position, yaw, pitch) -> CameraView:
    rotation = quat_from_yaw_pitch(yaw, pitch)[None]
    world = compose_matrices(np.array([position], float), rotation, np.ones((1, 3)))[0]
    return CameraView(
        view=view_from_world(world),
        projection=perspective(60.0, 1.5, 0.1, 300.0),
        position=np.asarray(position, np.float32),
        near=0.1,
        far=300.0,
    )


# the mirrored camera


@pytest.mark.parametrize("height", [0.0, -2.5, 3.0])
@pytest.mark.parametrize(("yaw", "pitch"), [(0.0, -20.0), (35.0, 10.0), (-120.0, -60.0)])
def test_mirrored_camera_sits_below_the_water_with_pitch_inverted(height, yaw, pitch):
    camera = _camera((4.0, height + 5.0, -2.0), yaw, pitch)
    mirror = mirrored_camera(camera, height)
    np.testing.assert_allclose(mirror.position, (4.0, height - 5.0, -2.0), atol=1e-5)
    assert camera_pitch(camera.view) == pytest.approx(pitch, abs=1e-3)
    assert camera_pitch(mirror.view) == pytest.approx(-pitch, abs=1e-3)
    # The same as a camera placed there with the pitch inverted (same yaw, no roll).
    expected = _camera((4.0, height - 5.0, -2.0), yaw, -pitch)
    np.testing.assert_allclose(mirror.view, expected.view, atol=1e-4)


def test_mirrored_camera_sees_the_mirror_image_upside_down():
    height = 1.0
    camera = _camera((0.0, 4.0, 6.0), 10.0, -15.0)
    mirror = mirrored_camera(camera, height)
    point = np.array([1.5, 3.0, -4.0, 1.0])
    seen = mirror.view_projection @ point
    mirrored_point = reflection_matrix(height) @ point
    truth = camera.view_projection @ mirrored_point
    np.testing.assert_allclose(seen[[0, 2, 3]], truth[[0, 2, 3]], rtol=1e-4, atol=1e-4)
    np.testing.assert_allclose(seen[1], -truth[1], rtol=1e-4, atol=1e-4)
    # A proper rotation: triangles keep their winding, back faces stay culled.
    assert np.linalg.det(mirror.view[:3, :3]) == pytest.approx(1.0, abs=1e-5)


def test_mirror_of_the_mirror_is_the_camera():
    camera = _camera((2.0, 7.0, 1.0), 50.0, -30.0)
    twice = mirrored_camera(mirrored_camera(camera, 2.0), 2.0)
    np.testing.assert_allclose(twice.view, camera.view, atol=1e-5)
    np.testing.assert_allclose(twice.position, camera.position, atol=1e-5)


# clip planes


def test_clip_plane_equations():
    np.testing.assert_allclose(reflection_clip_plane(2.0, 0.0), (0, 1, 0, -2.0))
    np.testing.assert_allclose(refraction_clip_plane(2.0, 0.0), (0, -1, 0, 2.0))
    np.testing.assert_allclose(reflection_clip_plane(-1.5), (0, 1, 0, 1.5 + CLIP_OFFSET))
    np.testing.assert_allclose(refraction_clip_plane(-1.5), (0, -1, 0, -1.5 + CLIP_OFFSET))


@pytest.mark.parametrize("height", [0.0, 4.0, -3.0])
def test_clip_planes_keep_each_side_and_overlap_only_by_the_offset(height):
    def kept(plane, y):
        return float(np.dot(plane, (3.0, y, -7.0, 1.0))) >= 0.0

    above, below = reflection_clip_plane(height), refraction_clip_plane(height)
    assert kept(above, height + 1.0) and not kept(above, height - 1.0)
    assert kept(below, height - 1.0) and not kept(below, height + 1.0)
    # Both keep a thin band at the surface, so the waves never uncover a gap.
    assert kept(above, height - CLIP_OFFSET / 2) and kept(below, height + CLIP_OFFSET / 2)
    assert not kept(above, height - 2 * CLIP_OFFSET)


# Fresnel and waves


def test_fresnel_is_clear_straight_down_and_a_mirror_at_grazing_angles():
    assert fresnel(1.0) == pytest.approx(WATER_F0)
    assert fresnel(0.0) == pytest.approx(1.0)
    assert fresnel(math.cos(math.radians(85))) > 0.6
    assert fresnel(math.cos(math.radians(30))) < 0.05
    angles = np.linspace(0.0, 1.0, 50)
    assert np.all(np.diff(fresnel(angles)) < 0)  # less reflection as the view steepens
    assert fresnel(-1.0) == pytest.approx(WATER_F0)  # seen from below: the same


def test_wave_offset_drifts_with_time_and_wraps():
    assert wave_offset(0.03, 0.0) == 0.0
    assert wave_offset(0.03, 10.0) == pytest.approx(0.3)
    assert wave_offset(0.03, 40.0) == pytest.approx(0.2)  # 1.2 wrapped
    values = [wave_offset(0.25, t) for t in np.linspace(0.0, 100.0, 401)]
    assert all(0.0 <= v < 1.0 for v in values)
    assert wave_offset(-0.1, 1.0) == pytest.approx(0.9)


# the component and settings


@pytest.mark.parametrize("size", [0.0, -3.0, float("nan"), float("inf")])
def test_water_tile_with_a_bad_size_is_refused(size):
    with pytest.raises(ValueError, match="size"):
        WaterSurface(size=size)


def test_water_tile_checks_its_other_numbers():
    with pytest.raises(ValueError, match="texture_tile"):
        WaterSurface(texture_tile=0.0)
    with pytest.raises(ValueError, match="edge_softness"):
        WaterSurface(edge_softness=-1.0)
    with pytest.raises(ValueError, match="height"):
        WaterSurface(height=float("nan"))


def test_water_maps_must_come_as_a_matching_pair():
    maps = water_maps()
    small = ImageData(np.zeros((16, 16, 4), np.uint8), "small.png")
    with pytest.raises(AssetError, match=r"small\.png"):
        WaterSurface(dudv_map=maps.dudv, normal_map=small)
    with pytest.raises(AssetError, match="both maps"):
        WaterSurface(dudv_map=maps.dudv)
    WaterSurface(dudv_map=maps.dudv, normal_map=maps.normal)  # fine


def test_water_maps_that_fail_to_load_name_the_file(tmp_path):
    good = tmp_path / "dudv.png"
    Image.fromarray(water_maps().dudv.pixels).save(good)
    with pytest.raises(AssetError, match=r"missing\.png"):
        load_water_maps(good, tmp_path / "missing.png")
    broken = tmp_path / "broken.png"
    broken.write_bytes(b"not a png")
    with pytest.raises(AssetError, match=r"broken\.png"):
        load_water_maps(broken, good)
    other = tmp_path / "other.png"
    Image.fromarray(np.zeros((8, 8, 4), np.uint8)).save(other)
    with pytest.raises(AssetError, match="must match"):
        load_water_maps(good, other)
    assert load_water_maps(good, good).dudv.width == 128


def test_water_settings_are_checked():
    with pytest.raises(ValueError, match="reflection_scale"):
        WaterSettings(reflection_scale=0.0)
    with pytest.raises(ValueError, match="refraction"):
        WaterSettings(refraction="mirror")


# the maps


def test_wave_maps_tile_and_the_normal_map_matches_the_dudv_map():
    maps = water_maps(64, seed=3)
    assert maps.dudv.pixels.shape == maps.normal.pixels.shape == (64, 64, 4)
    height = wave_heights(64, seed=3)
    # Tileable: the step across the wrap is no bigger than the steps inside the map.
    inner = np.abs(np.diff(height, axis=1)).max()
    assert np.abs(height[:, 0] - height[:, -1]).max() <= inner * 1.01
    assert np.abs(height[0, :] - height[-1, :]).max() <= np.abs(np.diff(height, axis=0)).max()
    # Matching: the normal leans against the slope the DuDv map stores, texel by texel.
    du = maps.dudv.pixels[..., 0].astype(float) - 127.5
    dv = maps.dudv.pixels[..., 1].astype(float) - 127.5
    normal = decode_normal_map(maps.normal)
    assert np.corrcoef(du.ravel(), normal[..., 0].ravel())[0, 1] < -0.95
    assert np.corrcoef(dv.ravel(), normal[..., 1].ravel())[0, 1] < -0.95
    # Slopes from the same field.
    su, _ = slopes(height)
    assert np.corrcoef(su.ravel(), du.ravel())[0, 1] > 0.99
    # Not flat: the DuDv map uses its range.
    assert du.std() > 15 and abs(du.mean()) < 3


def test_wave_maps_are_deterministic_per_seed():
    a, b = water_maps(32, seed=1), water_maps(32, seed=1)
    assert np.array_equal(a.dudv.pixels, b.dudv.pixels)
    assert not np.array_equal(a.dudv.pixels, water_maps(32, seed=2).dudv.pixels)


# grouping and screen rectangles


def test_tiles_at_one_height_share_a_level():
    tiles = [WaterSurface(height=1.0, centre=(0, 0)), WaterSurface(height=1.0, centre=(20, 0))]
    tiles.append(WaterSurface(height=-2.0))
    groups = group_by_height(tiles)
    assert [h for h, _ in groups] == [-2.0, 1.0]
    assert len(groups[1][1]) == 2


def test_screen_rect_clips_tiles_behind_the_camera():
    camera = _camera((0.0, 2.0, 0.0), 0.0, -10.0)
    ahead = tile_corners(WaterSurface(size=10.0, centre=(0.0, -20.0)))
    rect = screen_rect(camera.view_projection, ahead)
    assert rect is not None and -1 < rect[0] < 0 < rect[2] < 1 and rect[3] < 0.5
    around = tile_corners(WaterSurface(size=100.0, centre=(0.0, 0.0)))  # under the camera
    rect = screen_rect(camera.view_projection, around)
    assert rect == pytest.approx((-1.0, -1.0, 1.0, rect[3])) and rect[3] < 1.0
    behind = tile_corners(WaterSurface(size=10.0, centre=(0.0, 30.0)))
    assert screen_rect(camera.view_projection, behind) is None


# extraction


def _crate() -> Model:
    return Model([ModelPart(box(1, 1, 1), Material())])


def _lake_world(camera_y=3.0, pitch=-15.0, tiles=((0.0, -15.0),), height=0.0, impostors=True):
    """A lake ahead of the camera; with ``impostors`` off, things past a quarter of the
    impostor distance stay meshes in the quarter-size reflection."""
    world = make_world((1280, 720))
    if not impostors:
        world.set_resource(QualitySettings(impostor_distance=math.inf))
    for x, z in tiles:
        world.create_entity(WaterSurface(size=10.0, height=height, centre=(x, z)))
    cam = world.create_entity(
        Transform(position=(0, camera_y, 0), rotation=quat_from_yaw_pitch(0, pitch)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    tick(world, TransformSystem())
    return world, cam


def test_extraction_gives_each_height_a_mirrored_reflection_queue():
    world, _ = _lake_world()
    crate = _crate()
    # Beyond the lake and above it; far to the side; wholly under the surface.
    for position in ((0, 2, -30), (60, 2, -30), (0, -3, -15)):
        world.create_entity(Transform(position=position), MeshRenderer(crate))
    tick(world, TransformSystem())
    queue = extract(world)
    assert queue.water is not None and len(queue.water.levels) == 1
    level = queue.water.levels[0]
    reflection = level.reflection
    assert reflection.camera.position[1] == pytest.approx(-3.0)
    np.testing.assert_allclose(reflection.clip_plane, reflection_clip_plane(0.0))
    assert reflection.shadows is None and reflection.water is None
    centres = [tuple(np.round(b.centre)) for b in reflection.batches]
    centres += [tuple(np.round(p)) for d in reflection.impostors for p in d.positions]
    assert centres == [(0.0, 2.0, -30.0)]  # the one the water can mirror (as an impostor)
    assert queue.water.reflection_scale == WaterSettings().reflection_scale


def test_tiles_at_one_height_share_a_reflection():
    world, _ = _lake_world(tiles=((-5.0, -15.0), (5.0, -15.0)))
    queue = extract(world)
    assert len(queue.water.levels) == 1 and len(queue.water.levels[0].tiles) == 2


def test_no_water_in_view_means_no_water_work():
    world, _ = _lake_world(tiles=((0.0, 40.0),))  # behind the camera
    assert extract(world).water is None
    world, _ = _lake_world()
    world.set_resource(WaterSettings(enabled=False))
    assert extract(world).water is None
    assert extract(make_world()).water is None


def test_under_the_surface_there_is_no_reflection():
    world, _ = _lake_world(camera_y=-1.0, pitch=10.0, height=0.0)
    queue = extract(world)
    assert queue.water.levels[0].reflection is None


def test_waves_drift_with_the_clock():
    world, _ = _lake_world()
    world.resource(Clock).time = 10.0
    level = extract(world).water.levels[0]
    assert level.wave_offset[0] == pytest.approx(wave_offset(0.03, 10.0))


def test_refraction_pass_mode_adds_a_clipped_main_view():
    world, _ = _lake_world()
    world.set_resource(WaterSettings(refraction="pass", refraction_scale=0.5))
    queue = extract(world)
    assert (queue.water.refraction, queue.water.refraction_scale) == ("pass", 0.5)
    refraction = queue.water.levels[0].refraction
    np.testing.assert_allclose(refraction.clip_plane, refraction_clip_plane(0.0))
    np.testing.assert_allclose(refraction.camera.view, queue.camera.view)


def test_reflection_draws_only_the_instances_it_can_see_and_keeps_them_batched():
    world, _ = _lake_world(impostors=False)
    crate = _crate()
    # One batch (same model, same cell): a row of crates, only some beyond the lake.
    for x in range(-30, 31, 3):
        world.create_entity(Transform(position=(x, 1, -25)), MeshRenderer(crate))
    tick(world, TransformSystem())
    system = default_extraction()
    first = extract(world, system)
    [batch] = first.water.levels[0].reflection.batches
    assert 0 < batch.instance_count < 21
    assert batch.id in first.live_batch_ids  # the renderer keeps its instance buffer
    again = extract(world, system).water.levels[0].reflection.batches[0]
    assert again is batch  # nothing moved: the same sub-batch, no new upload


def test_instances_too_small_to_see_are_left_out_of_the_reflection():
    world, _ = _lake_world(impostors=False)
    pebble = Model([ModelPart(box(0.02, 0.02, 0.02), Material())])
    world.create_entity(Transform(position=(0, 1, -28)), MeshRenderer(pebble))
    world.create_entity(Transform(position=(0, 1, -28)), MeshRenderer(_crate()))
    tick(world, TransformSystem())
    batches = extract(world).water.levels[0].reflection.batches
    assert len(batches) == 1 and batches[0].mesh.triangle_count == 12
    world.set_resource(WaterSettings(reflection_min_pixels=0.0))
    assert len(extract(world).water.levels[0].reflection.batches) == 2


def test_reflection_and_shadow_cascades_never_share_a_culler_view():
    # A lake at y = 1.0 m and the near cascade once collided (keys 1000 and 1000 + 0): each
    # evicted the other's sub-batches, and a walking camera rebuilt the reflection's on
    # frames where nothing it holds had changed.
    world, cam = _lake_world(height=1.0, camera_y=4.0, impostors=False)
    world.create_entity(DirectionalLight(direction=(-0.4, -1.0, -0.3)))
    crate = _crate()
    for x in range(-30, 31, 3):
        world.create_entity(Transform(position=(x, 2, -25)), MeshRenderer(crate))
    transform = world.component(cam, Transform)
    system = default_extraction()
    rebuilt_unchanged, last = 0, None
    for _ in range(60):
        transform.position = transform.position + np.array([0.0, 0.0, -0.05])
        tick(world, TransformSystem())
        [batch] = extract(world, system).water.levels[0].reflection.batches
        if last is not None and batch is not last and np.array_equal(batch.rows, last.rows):
            rebuilt_unchanged += 1
        last = batch
    assert 0 < last.instance_count < 21  # a sub-batch: some crates are out of the mirror
    assert rebuilt_unchanged == 0
