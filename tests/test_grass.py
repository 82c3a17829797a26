"""Grass fields: blades placed per tile where the blend map says grass, repeatable, thinned
with distance, culled to the view, written to the frame and counted in the stats."""

import numpy as np
import pytest

from engine.assets.mesh import ImageData
from engine.components import CharacterController, Transform
from engine.components.grass import Grass
from engine.components.terrain import Terrain
from engine.frame.builder import FrameBuilder
from engine.quality import QualitySettings
from engine.systems.grass import MAX_NEW_TILES, GrassSystem, pushers
from engine.systems.transform import TransformSystem
from engine.terrain.grass import TILE, kept_fraction, make_tile, tiles_within
from engine.testing import extract, make_world, tick


def _terrain(size: float = 64.0, red_half: bool = False) -> Terrain:
    blend = None
    if red_half:  # the +x half of the ground is dirt (red), the rest grass (background)
        pixels = np.zeros((16, 16, 4), np.uint8)
        pixels[:, 8:, 0] = 255
        pixels[..., 3] = 255
        blend = ImageData(pixels, "<half dirt>")
    return Terrain(np.zeros((33, 33)), size=size, origin=(-size / 2, -size / 2), blend_map=blend)


def test_a_tile_is_the_same_each_time_it_is_made():
    terrain, grass = _terrain(), Grass(seed=4)
    a, b = make_tile(terrain, grass, (2, 3), 10.0), make_tile(terrain, grass, (2, 3), 10.0)
    np.testing.assert_array_equal(a.blades, b.blades)
    other = make_tile(terrain, Grass(seed=5), (2, 3), 10.0)
    assert not np.array_equal(a.blades[:10], other.blades[:10])


def test_a_tile_holds_its_density_sorted_by_rank_inside_its_square():
    terrain = _terrain()
    tile = make_tile(terrain, Grass(), (1, 1), 10.0)
    assert abs(tile.count - 10.0 * TILE * TILE) < 4 * np.sqrt(10.0 * TILE * TILE)
    x, z, rank = tile.blades[:, 0], tile.blades[:, 2], tile.blades[:, 5]
    assert np.all(np.diff(rank) >= 0)
    assert x.min() >= -32 + TILE and x.max() <= -32 + 2 * TILE
    assert z.min() >= -32 + TILE and z.max() <= -32 + 2 * TILE


def test_grass_grows_only_on_its_layer():
    terrain = _terrain(red_half=True)
    blades = np.concatenate(
        [make_tile(terrain, Grass(), (c, r), 8.0).blades for c in range(8) for r in range(8)]
    )
    assert len(blades) > 1000
    assert blades[:, 0].max() < 2.0  # none on the dirt half past x = 0 (the blend's edge)
    dirt = np.concatenate(
        [make_tile(terrain, Grass(layer="red"), (c, 2), 8.0).blades for c in range(8)]
    )
    assert dirt[:, 0].min() > -2.0


def test_the_drawn_share_falls_to_nothing_at_the_grass_distance():
    share = kept_fraction(np.array([0.0, 5.0, 20.0, 29.0, 30.0, 50.0]), 30.0)
    assert share[0] == share[1] == 1.0
    assert 1.0 > share[2] > share[3] > share[4] == share[5] == 0.0


def test_tiles_within_reach_of_the_camera_only():
    tiles = tiles_within(_terrain(), (0.0, 0.0), 10.0)
    assert len(tiles) > 0
    centres = (tiles + 0.5) * TILE - 32.0
    assert np.all(np.hypot(centres[:, 0], centres[:, 1]) < 10.0 + TILE)


def _world(**quality):
    world = make_world((128, 128))
    world.create_entity(_terrain(), Grass())
    world.set_resource(QualitySettings(**quality))
    return world


def test_the_frame_has_grass_only_where_a_terrain_has_a_grass():
    world = make_world((128, 128))
    world.create_entity(_terrain())
    assert extract(world).grass is None
    assert extract(_world(grass_density=0.0)).grass is None


def test_the_grass_system_draws_near_tiles_whole_and_far_ones_thinned():
    world = _world(grass_density=8.0, grass_distance=30.0)
    system = GrassSystem()
    queue = extract(world)  # the camera: at the origin looking down -Z
    frame = FrameBuilder()
    frame.queue.camera = queue.camera
    for _ in range(10):  # MAX_NEW_TILES a frame: a few frames fill the field
        frame.begin("grass")
        system.extract(world, frame)
        frame.commit()
    grass = frame.queue.grass
    tiles = grass.fields[0].tiles
    assert grass.blades == sum(t.count for t in tiles) > 0
    whole = [t for t in tiles if t.count == len(t.blades)]
    thinned = [t for t in tiles if t.count < len(t.blades)]
    assert whole and thinned
    assert all(np.abs(t.blades[:, 2]).min() > 5 for t in thinned)


def test_few_tiles_are_made_a_frame():
    world = _world(grass_density=1.0, grass_distance=30.0)
    system = GrassSystem()
    extract(world, [system])
    assert len(system._tiles) <= MAX_NEW_TILES


def test_characters_push_the_grass_nearest_first():
    world = make_world()
    for x in (9.0, 1.0, 5.0, 20.0, 3.0):
        world.create_entity(Transform(position=(x, 0.0, 0.0)), CharacterController())
    tick(world, TransformSystem())
    rows = pushers(world, np.zeros(3))
    assert rows[:, 0].tolist() == [1.0, 3.0, 5.0, 9.0]
    assert np.all(rows[:, 3] > 0)
    assert np.all(pushers(make_world(), np.zeros(3)) == 0)


@pytest.mark.parametrize("bad", [dict(layer="purple"), dict(height=(0.5, 0.2)), dict(width=0)])
def test_bad_grass_is_refused(bad):
    with pytest.raises(ValueError):
        Grass(**bad)


def test_bad_grass_quality_is_refused():
    with pytest.raises(ValueError, match="grass_density"):
        QualitySettings(grass_density=-1.0)
