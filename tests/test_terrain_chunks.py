"""Terrain chunks in the render queue: layout, shared index buffers, frustum culling, order,
levels of detail with skirts, caching, stitching neighbours, and keeping entities on the
ground. All without GL."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from engine.components import Camera, OnTerrain, PointLight, Transform
from engine.components.terrain import Terrain
from engine.extraction import default_extraction
from engine.frame.terrain import TerrainDraws
from engine.math.matrices import quat_from_yaw_pitch
from engine.resources import ActiveCamera
from engine.systems.terrain import TerrainSystem, choose_lods
from engine.systems.terrain_follow import TerrainFollowSystem
from engine.systems.transform import TransformSystem
from engine.terrain import height_at, stitch
from engine.terrain.chunks import build_chunks
from engine.terrain.grid import compute_normals
from engine.terrain.mesh import chunk_grid, chunk_indices, chunk_ranges, chunk_surface, samples
from engine.testing import extract, make_world, tick


def _terrain(n=257, size=400.0, origin=(-200.0, -200.0), **kw) -> Terrain:
    xs = np.linspace(0, 1, n)
    h = 5.0 * np.sin(xs[None, :] * 9.0) * np.cos(xs[:, None] * 7.0)
    return Terrain(h, size=size, origin=origin, **kw)


def _world(terrain, position=(0.0, 10.0, 0.0), yaw=0.0, pitch=-10.0, far=500.0):
    world = make_world((320, 180))
    world.create_entity(terrain)
    cam = world.create_entity(
        Transform(position=position, rotation=quat_from_yaw_pitch(yaw, pitch)), Camera(far=far)
    )
    world.resource(ActiveCamera).entity = cam
    tick(world, TransformSystem())
    return world, cam


def test_chunks_tile_the_grid_and_smaller_ones_fill_the_far_edges():
    assert chunk_ranges(257, 64) == [(0, 64), (64, 64), (128, 64), (192, 64)]
    assert chunk_ranges(256, 64)[-1] == (192, 63)
    chunks = build_chunks(_terrain(n=100, chunk_cells=32))
    assert len(chunks) == 16
    cells = sorted({c.cells for c in chunks})
    assert cells == [(3, 3), (3, 32), (32, 3), (32, 32)]
    assert sum(c.cells[0] * c.cells[1] for c in chunks) == 99 * 99


def test_chunks_of_one_size_share_their_grid_and_index_arrays():
    assert chunk_indices(64, 64) is chunk_indices(64, 64)
    assert chunk_grid(64, 64) is chunk_grid(64, 64)
    assert not chunk_indices(64, 64).flags.writeable


def test_chunk_vertices_hold_only_height_and_normal_xz():
    t = _terrain(n=9, size=8.0, origin=(0.0, 0.0), chunk_cells=4)
    chunk = build_chunks(t)[1]  # second chunk along x
    assert chunk.first == (4, 0) and chunk.cells == (4, 4)
    assert chunk.surface.shape == (25 + 4 * 5, 3)
    grid = chunk_grid(4, 4)
    normals = compute_normals(t.heights, t.spacing)
    # Every vertex (skirts too): height and normal x, z of terrain vertex (row, 4 + column).
    for (col, row, skirt), (h, nx, nz) in zip(grid, chunk.surface, strict=True):
        i, j = int(row), int(col) + 4
        assert h == pytest.approx(t.heights[i, j])
        assert (nx, nz) == pytest.approx((normals[i, j, 0], normals[i, j, 2]))
        if not skirt:
            assert chunk.lo[1] <= h <= chunk.hi[1]
    np.testing.assert_allclose(chunk.lo[[0, 2]], [4.0, 0.0])
    np.testing.assert_allclose(chunk.hi[[0, 2]], [8.0, 4.0])


def test_lod_keeps_every_other_row_and_column_and_the_last():
    np.testing.assert_array_equal(samples(8, 1), [0, 2, 4, 6, 8])
    np.testing.assert_array_equal(samples(7, 2), [0, 4, 7])
    full = chunk_indices(16, 16, 0)
    assert len(full) // 3 == 2 * 16 * 16 + 2 * 2 * 4 * 16  # surface + skirts, both windings
    coarse = chunk_indices(16, 16, 2)
    assert len(coarse) // 3 == 2 * 4 * 4 + 2 * 2 * 4 * 4
    with pytest.raises(ValueError, match="lod"):
        chunk_indices(4, 4, 9)


def test_surface_triangles_split_cells_the_way_height_queries_do():
    t = Terrain(np.array([[0.0, 1.0], [4.0, 9.0]]), size=1.0)
    tri = chunk_indices(1, 1, 0)[:6].reshape(2, 3)
    grid = chunk_grid(1, 1)[:4]
    for triangle in tri:
        corners = grid[triangle][:, :2]  # (column, row) = (x, z) here
        centroid = corners.mean(axis=0)
        expected = np.mean([t.heights[int(r), int(c)] for c, r in corners])
        assert height_at(t, *centroid) == pytest.approx(expected)
        # Counter-clockwise seen from above: the normal of (x, h, z) points up.
        p = np.array([[c, t.heights[int(r), int(c)], r] for c, r in corners])
        assert np.cross(p[1] - p[0], p[2] - p[0])[1] > 0


def test_skirts_hang_deep_enough_to_close_lod_gaps():
    t = _terrain(n=65, size=64.0, origin=(0.0, 0.0), chunk_cells=16)
    for chunk in build_chunks(t):
        j0, i0 = chunk.first
        block = t.heights[i0 : i0 + 17, j0 : j0 + 17]
        for lod in range(1, t.max_lod + 1):
            kept = samples(16, lod)
            for edge in (block[0], block[-1], block[:, 0], block[:, -1]):
                coarse = np.interp(np.arange(17), kept, edge[kept])
                assert np.abs(edge - coarse).max() <= chunk.skirt
        assert chunk.lo[1] <= block.min() - chunk.skirt + 1e-6


def test_skirts_hang_only_where_the_neighbour_differs_in_detail():
    t = _terrain(n=49, size=48.0, origin=(0.0, 0.0), chunk_cells=16)
    chunks = {c.first: c for c in build_chunks(t)}  # 3 x 3 chunks
    middle, right, above = chunks[16, 16], chunks[32, 16], chunks[16, 32]
    left, below = chunks[0, 16], chunks[16, 0]
    draws = TerrainDraws(chunks=[middle, right, above, left, below], lods=[0, 0, 1, 0, 0])
    skirts = dict(zip((c.first for c in draws.chunks), draws.edge_skirts(), strict=True))
    # Same level across: the rims are the same vertices, so no skirt; another level: all of it.
    assert skirts[16, 16] == (0.0, 0.0, 0.0, middle.skirt)
    assert skirts[16, 32][2] == above.skirt  # its first row, against the finer middle
    # Across the terrain's border, or a chunk not drawn (culled), the skirt stays.
    assert skirts[0, 16] == (left.skirt, 0.0, left.skirt, left.skirt)
    assert skirts[32, 16] == (0.0, right.skirt, right.skirt, right.skirt)


def test_chunks_outside_the_frustum_are_culled():
    world, _ = _world(_terrain(), position=(0.0, 20.0, 0.0), yaw=0.0, pitch=-20.0)
    queue = extract(world)
    draws = queue.terrain
    assert 0 < len(draws.chunks) < 16
    assert draws.culled == 16 - len(draws.chunks)
    assert len(draws.live) == 16
    # Looking down -z: nothing visible lies wholly behind the camera (z > 0).
    assert all(c.lo[2] < 0.0 for c in draws.chunks)
    assert len(draws.lods) == len(draws.lights) == len(draws.chunks)


def test_visible_chunks_come_nearest_first_and_far_ones_coarser():
    world, _ = _world(_terrain(), position=(-150.0, 8.0, 150.0), yaw=-45.0, pitch=-5.0)
    draws = extract(world).terrain
    eye = np.array([-150.0, 8.0, 150.0])
    dist = [np.linalg.norm(np.clip(eye, c.lo, c.hi) - eye) for c in draws.chunks]
    assert dist == sorted(dist)
    assert draws.lods[0] == 0 and draws.lods[-1] > 0
    assert draws.lods == sorted(draws.lods)
    assert draws.triangles < sum(c.triangle_count(0) for c in draws.chunks)


def test_choose_lods_doubles_the_distance_per_level():
    lods = choose_lods(np.array([0.0, 99.0, 100.0, 199.0, 250.0, 900.0]), np.full(6, 100.0), 3)
    np.testing.assert_array_equal(lods, [0, 0, 1, 1, 2, 3])
    assert choose_lods(np.array([1e6]), np.array([1.0]), np.array([0]))[0] == 0


def test_chunks_are_built_once_and_rebuilt_when_the_heights_change():
    terrain = _terrain()
    world, _ = _world(terrain)
    system = default_extraction()
    first = extract(world, system).terrain
    again = extract(world, system).terrain
    assert [c.id for c in first.chunks] == [c.id for c in again.chunks]
    cache = system.get(TerrainSystem).cache
    built = list(cache.chunks)
    terrain.heights[:] += 1.0
    terrain.revision += 1
    rebuilt = extract(world, system).terrain
    assert not {c.id for c in built} & rebuilt.live
    assert rebuilt.chunks[0].hi[1] == pytest.approx(first.chunks[0].hi[1] + 1.0)


def test_removing_the_terrain_empties_the_queue():
    world, _ = _world(_terrain())
    system = default_extraction()
    assert extract(world, system).terrain.chunks
    entity = next(e for e, _ in world.get_component(Terrain))
    world.delete_entity(entity)
    draws = extract(world, system).terrain
    assert not draws.chunks and not draws.live


def test_point_lights_are_given_to_the_chunks_they_reach():
    world, _ = _world(_terrain(), position=(0.0, 30.0, 60.0), pitch=-30.0)
    world.create_entity(Transform(position=(10.0, 1.0, -10.0)), PointLight(intensity=1.0))
    tick(world, TransformSystem())
    draws = extract(world).terrain
    lit = [c for c, lights in zip(draws.chunks, draws.lights, strict=True) if len(lights)]
    assert lit and len(lit) < len(draws.chunks)
    for chunk in lit:
        assert chunk.lo[0] - 20 < 10.0 < chunk.hi[0] + 20


def test_stitch_makes_separate_heightmaps_meet():
    rng = np.random.default_rng(0)
    tiles = [
        Terrain(rng.random((9, 9)) * 5, size=16.0, origin=(16.0 * i, 16.0 * k))
        for k in range(2)
        for i in range(2)
    ]
    stitch(tiles)
    a, b, c, d = tiles
    np.testing.assert_array_equal(a.heights[:, -1], b.heights[:, 0])
    np.testing.assert_array_equal(a.heights[-1, :], c.heights[0, :])
    assert a.heights[-1, -1] == b.heights[-1, 0] == c.heights[0, -1] == d.heights[0, 0]
    np.testing.assert_allclose(a.normals[:, -1], b.normals[:, 0], atol=1e-6)
    np.testing.assert_allclose(b.normals[-1, :], d.normals[0, :], atol=1e-6)
    with pytest.raises(ValueError, match="grid"):
        stitch([a, Terrain(np.zeros((9, 9)), size=16.0, origin=(3.0, 0.0))])
    with pytest.raises(ValueError, match="same resolution"):
        stitch([a, Terrain(np.zeros((5, 5)), size=16.0, origin=(32.0, 0.0))])


def test_entities_on_terrain_stand_on_it_and_cameras_stay_above_it():
    terrain = _terrain()
    world = make_world()
    world.create_entity(terrain)
    walker = world.create_entity(Transform(position=(12.0, 50.0, -7.0)), OnTerrain(offset=0.5))
    flyer = world.create_entity(
        Transform(position=(3.0, -40.0, 3.0)), OnTerrain(offset=1.5, floor_only=True)
    )
    high = world.create_entity(
        Transform(position=(5.0, 80.0, 5.0)), OnTerrain(offset=1.5, floor_only=True)
    )
    away = world.create_entity(Transform(position=(900.0, 3.0, 0.0)), OnTerrain())
    tick(world, TerrainFollowSystem())
    y = lambda e: float(world.component(e, Transform).position[1])  # noqa: E731
    assert y(walker) == pytest.approx(height_at(terrain, 12.0, -7.0) + 0.5, abs=1e-4)
    assert y(flyer) == pytest.approx(height_at(terrain, 3.0, 3.0) + 1.5, abs=1e-4)
    assert y(high) == 80.0 and y(away) == 3.0


def test_chunk_surface_picks_the_block_of_one_chunk():
    heights = np.arange(25, dtype=np.float32).reshape(5, 5)
    normals = np.zeros((5, 5, 3), np.float32)
    normals[..., 1] = 1
    surface = chunk_surface(heights, normals, (2, 1), (2, 3))
    np.testing.assert_array_equal(surface[:12, 0], heights[1:5, 2:5].reshape(-1))


def test_a_chunk_past_the_vertex_distance_is_drawn_in_bands_by_distance():
    from engine.render.passes.shadow import Receivers
    from engine.render.passes.terrain import shadow_runs

    pixel, vertex = {"SHADOW_CASCADES": 2}, {"SHADOW_CASCADES": 2, "SHADOW_VERTEX": 1}
    shadows = Receivers(pixel, vertex, reach=60.0, vertex_from=30.0)
    flat = Terrain(np.zeros((33, 33)), size=100.0, origin=(0.0, 0.0), chunk_cells=32)
    (chunk,) = build_chunks(flat)
    total = len(chunk_indices(32, 32))
    # The eye over the middle of the near (z = 0) edge: rows, not columns, part by distance.
    runs = shadow_runs(chunk, 0, 0.0, np.array([50.0, 2.0, 0.0]), shadows)
    assert [r.defines for r in runs] == [pixel, vertex, {}]
    assert not any(r.by_column for r in runs)
    assert runs[0].first == 0 and runs[-1].first + runs[-1].count == total
    assert all(a.first + a.count == b.first for a, b in itertools.pairwise(runs))
    # Bands end on whole rows: each row of 32 quads is 192 indices.
    assert runs[1].first % 192 == 0 and runs[1].first // 192 == math.ceil(30.0 / 3.125)
    # Over the left edge's middle, columns part it.
    runs = shadow_runs(chunk, 0, 0.0, np.array([0.0, 2.0, 50.0]), shadows)
    assert all(r.by_column for r in runs) and runs[0].defines == pixel
    # Wholly within the vertex distance, or wholly past it: drawn whole.
    wide = Receivers(pixel, vertex, reach=100.0, vertex_from=80.0)
    near = shadow_runs(chunk, 0, 0.0, np.array([50.0, 2.0, 50.0]), wide)
    assert [(r.first, r.count, r.defines) for r in near] == [(0, total, pixel)]
    far = shadow_runs(chunk, 0, 40.0, np.array([50.0, 2.0, -40.0]), shadows)
    assert [(r.first, r.count, r.defines) for r in far] == [(0, total, vertex)]


def test_bands_get_the_variant_their_own_nearest_point_gets():
    # The bands are found by bisection; each must still get what Receivers gives its box.
    from engine.render.passes.shadow import Receivers
    from engine.render.passes.terrain import _Bands
    from engine.terrain.mesh import surface_bands

    pixel, vertex = {"SHADOW_CASCADES": 2}, {"SHADOW_CASCADES": 2, "SHADOW_VERTEX": 1}
    rng = np.random.default_rng(7)
    for _ in range(40):
        heights = rng.normal(size=(33, 33))
        terrain = Terrain(heights, size=float(rng.uniform(40, 160)), origin=(-20.0, 10.0))
        (chunk,) = build_chunks(terrain)
        shadows = Receivers(pixel, vertex, float(rng.uniform(20, 90)), float(rng.uniform(5, 60)))
        eye = rng.uniform(chunk.lo - 40, chunk.hi + 40)
        lod = int(rng.integers(0, 3))
        for by_column in (False, True):
            bounds, per_band = surface_bands(32, 32, lod, by_column)
            axis = 0 if by_column else 2
            edges = terrain.origin[axis // 2] + np.array(bounds) * terrain.spacing
            expected = []
            for lo_edge, hi_edge in itertools.pairwise(edges):
                lo, hi = chunk.lo.copy(), chunk.hi.copy()
                lo[axis], hi[axis] = lo_edge, hi_edge
                expected.append(shadows.defines(float(np.linalg.norm(np.clip(eye, lo, hi) - eye))))
            got = []
            for run in _Bands(chunk, lod, eye, by_column).runs(shadows):
                got += [run.defines] * (run.count // per_band)
            assert got == expected


def test_the_apps_default_systems_stand_an_on_terrain_entity_on_the_ground():
    from engine.components import FreeFlyController
    from engine.resources import Input
    from engine.simulation import default_simulation

    terrain = _terrain()
    world = make_world()
    world.create_entity(terrain)
    placed = world.create_entity(Transform(position=(12.0, 100.0, -7.0)), OnTerrain())
    flown = world.create_entity(
        Transform(position=(3.0, 0.0, 3.0)), FreeFlyController(), OnTerrain()
    )
    world.resource(Input).keys_down.add("w")  # the controller moves it first, then it lands
    systems = default_simulation().systems
    names = [type(s).__name__ for s in systems]
    assert names.index("CameraSystem") < names.index("TerrainFollowSystem")
    assert names.index("TerrainFollowSystem") < names.index("TransformSystem")
    tick(world, systems)
    y = lambda e: float(world.component(e, Transform).position[1])  # noqa: E731
    assert y(placed) == pytest.approx(height_at(terrain, 12.0, -7.0), abs=1e-4)
    x, _, z = world.component(flown, Transform).position
    assert (x, z) != (3.0, 3.0) and y(flown) == pytest.approx(height_at(terrain, x, z), abs=1e-4)
