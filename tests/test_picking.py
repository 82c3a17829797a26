"""Raycasts and picking on fake worlds, no GL (#21): the ground's heights by march and
bisection, entities by their boxes (all at once) then their triangles, the nearest winning,
and the pixel under the mouse through the active camera."""

import numpy as np
import pytest

import engine as ng
from engine.assets.shapes import box
from engine.components.terrain import Terrain, TerrainLayer
from engine.picking import RaycastHit, pick, screen_ray
from engine.picking.bodies import slab_distances
from engine.terrain import HeightGenerator, height_at, normal_at, terrain_from_function
from engine.testing import make_world

PLAIN = (TerrainLayer(),)


def _hills_world():
    world = make_world()
    gen = HeightGenerator(seed=3, amplitude=6.0, scale=1.0)
    land = terrain_from_function(gen.grid, 65, 128.0, origin=(-64.0, -64.0), layers=PLAIN)
    return world, world.create_entity(land), land


@pytest.mark.parametrize("direction", [(0, -1, 0), (0.3, -1, 0.2), (1, -1.2, -0.5)])
def test_a_ray_meets_the_ground_on_its_drawn_surface(direction):
    world, entity, land = _hills_world()
    hit = world.raycast((3.0, 40.0, -7.0), direction)
    assert isinstance(hit, RaycastHit) and hit.is_ground and hit.terrain == entity
    x, y, z = hit.point
    assert y == pytest.approx(height_at(land, x, z), abs=1e-3)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    np.testing.assert_allclose(hit.point, np.array([3.0, 40.0, -7.0]) + hit.distance * d)
    np.testing.assert_allclose(hit.normal, normal_at(land, x, z), atol=1e-6)
    # Nothing above the ground along the way: the first crossing, not a later one.
    t = np.linspace(0.0, hit.distance * 0.999, 400)
    p = np.array([3.0, 40.0, -7.0]) + t[:, None] * d
    assert np.all(p[:, 1] > height_at(land, p[:, 0], p[:, 2]) - 1e-6)


def test_rays_that_miss_the_ground_or_stop_short():
    world = _hills_world()[0]
    assert world.raycast((0.0, 40.0, 0.0), (0, 1, 0)) is None  # up into the sky
    assert world.raycast((0.0, 40.0, 0.0), (0, -1, 0), max_distance=10.0) is None
    assert world.raycast((500.0, 40.0, 0.0), (0, -1, 0)) is None  # off the land
    # Skimming in from outside the square, it lands on it.
    hit = world.raycast((-100.0, 30.0, 0.0), (1.0, -0.3, 0.0))
    assert hit is not None and -64.0 <= hit.point[0] <= 64.0


def _crates(world, positions, scale=1.0):
    crate = ng.Model.single(box(2.0, 2.0, 2.0))
    return [
        world.create_entity(ng.Transform(position=p, scale=scale), ng.MeshRenderer(crate))
        for p in positions
    ]


def test_the_nearest_entity_is_hit_on_its_surface_with_its_normal():
    world = make_world()
    near, far = _crates(world, [(0.0, 0.0, -10.0), (0.0, 0.0, -20.0)])
    hit = world.raycast((0.0, 0.0, 0.0), (0.0, 0.0, -1.0))
    assert hit.entity == near and not hit.is_ground
    assert hit.distance == pytest.approx(9.0) and hit.point == pytest.approx((0, 0, -9.0))
    np.testing.assert_allclose(hit.normal, (0, 0, 1), atol=1e-6)
    # From the far side, the other one.
    back = world.raycast((0.0, 0.0, -40.0), (0.0, 0.0, 1.0))
    assert back.entity == far and back.distance == pytest.approx(19.0)
    assert world.raycast((5.0, 0.0, 0.0), (0.0, 0.0, -1.0)) is None  # beside them


def test_moved_scaled_and_turned_entities_are_hit_where_they_are_now():
    world = make_world()
    (crate,) = _crates(world, [(0.0, 0.0, -10.0)], scale=3.0)
    t = world.component(crate, ng.Transform)
    hit = world.raycast((0.0, 0.0, 0.0), (0.0, 0.0, -1.0))
    assert hit.distance == pytest.approx(7.0)  # half-size 3, before any Transform step
    t.position = (20.0, 0.0, -10.0)
    t.look_at((20.0 + 1.0, 0.0, -10.0 + 1.0))  # turned 45 degrees about Y
    hit = world.raycast((20.0, 0.0, 0.0), (0.0, 0.0, -1.0))
    assert hit.entity == crate and hit.distance == pytest.approx(10.0 - 3.0 * np.sqrt(2), abs=1e-4)
    assert hit.normal[2] > 0.5 and abs(hit.normal[1]) < 1e-6


def test_a_ray_through_a_box_but_not_the_mesh_goes_on_to_what_is_behind():
    """A thin diagonal slab's box covers the ray, its triangles do not: the crate behind wins."""
    world = make_world()
    plank = ng.Model.single(box(10.0, 0.2, 0.2))
    slanted = world.create_entity(
        ng.Transform(position=(0.0, 0.0, -5.0), rotation=(0.0, 0.0, 0.3826834, 0.9238795)),
        ng.MeshRenderer(plank),
    )
    (behind,) = _crates(world, [(0.0, 3.0, -20.0)])
    ray = ((0.0, 3.0, 0.0), (0.0, 0.0, -1.0))  # through the plank's box, above its body
    assert world.raycast(*ray).entity == behind
    from engine.picking import raycast

    rough = raycast(world, *ray, precise=False)
    assert rough.entity == slanted  # boxes only: the plank's box is in the way


def test_hidden_entities_the_ground_and_entities_compete_by_distance():
    world, _, land = _hills_world()
    y = height_at(land, 0.0, 0.0)
    crate = ng.Model.single(box(2.0, 2.0, 2.0))
    on_top = world.create_entity(ng.Transform(position=(0.0, y + 1.0, 0.0)), ng.MeshRenderer(crate))
    hit = world.raycast((0.0, 50.0, 0.0), (0.0, -1.0, 0.0))
    assert hit.entity == on_top and hit.point[1] == pytest.approx(y + 2.0)
    assert world.raycast((0.0, 50.0, 0.0), (0, -1, 0), entities=False).is_ground
    world.add_component(on_top, ng.MeshRenderer(crate, visible=False))
    assert world.raycast((0.0, 50.0, 0.0), (0.0, -1.0, 0.0)).is_ground
    # From inside an entity's box, the entity is passed through.
    world.add_component(on_top, ng.MeshRenderer(crate))
    assert world.raycast((0.0, y + 1.0, 0.0), (0.0, -1.0, 0.0)).is_ground


def test_the_slab_test_takes_many_boxes_at_once():
    rng = np.random.default_rng(2)
    lo = rng.uniform(-50, 50, (5000, 3))
    hi = lo + rng.uniform(0.5, 3, (5000, 3))
    o, d = np.array([-60.0, 1.0, 2.0]), np.array([1.0, 0.0, 0.0])
    t = slab_distances(o, d, lo, hi, 1000.0)
    crossing = (lo[:, 1] <= 1.0) & (hi[:, 1] >= 1.0) & (lo[:, 2] <= 2.0) & (hi[:, 2] >= 2.0)
    np.testing.assert_array_equal(np.isfinite(t), crossing)
    np.testing.assert_allclose(t[crossing], lo[crossing, 0] + 60.0)


def test_bad_rays_are_refused():
    world = make_world()
    with pytest.raises(ValueError, match="direction"):
        world.raycast((0, 0, 0), (0, 0, 0))
    with pytest.raises(ValueError, match="origin"):
        world.raycast((np.nan, 0, 0), (0, 0, 1))
    with pytest.raises(ValueError, match="max_distance"):
        world.raycast((0, 0, 0), (0, 0, 1), max_distance=0.0)


def _camera_world():
    world = make_world((200, 100))
    cam = world.create_entity(ng.Transform(position=(0.0, 5.0, 10.0)), ng.Camera(fov_y=60.0))
    world.component(cam, ng.Transform).look_at((0.0, 0.0, 0.0))
    world.resource(ng.ActiveCamera).entity = cam
    return world, cam


def test_the_screen_centre_looks_where_the_camera_looks_and_y_counts_down():
    world, _ = _camera_world()
    origin, direction = screen_ray(world, 100.0, 50.0)
    np.testing.assert_allclose(origin, (0, 5, 10), atol=1e-6)
    np.testing.assert_allclose(direction, np.array([0, -5, -10]) / np.hypot(5, 10), atol=1e-6)
    _, top = screen_ray(world, 100.0, 0.0)  # the top edge: y counts down from it
    _, right = screen_ray(world, 200.0, 50.0)
    assert top[1] > direction[1] and right[0] > 0
    # The top edge is half the vertical field of view above the centre.
    angle = np.degrees(np.arccos(np.clip(top @ direction, -1, 1)))
    assert angle == pytest.approx(30.0, abs=1e-3)


def test_pick_finds_the_entity_or_the_ground_under_a_pixel():
    world, _ = _camera_world()
    world.create_entity(Terrain(np.zeros((9, 9)), size=64.0, origin=(-32.0, -32.0), layers=PLAIN))
    (crate,) = _crates(world, [(0.0, 1.0, 0.0)])
    assert pick(world, 100.0, 50.0).entity == crate
    ground = pick(world, 30.0, 90.0)
    assert ground.is_ground and ground.point[1] == pytest.approx(0.0, abs=1e-6)
    assert pick(world, 100.0, 1.0) is None  # the sky above the land's far edge


@pytest.mark.gl
def test_app_pick_is_the_pixel_under_the_mouse():
    from tests.conftest import require_gl

    require_gl()
    from engine.app import App

    app = App(size=(200, 100), headless=True)
    try:
        cam = app.world.create_entity(ng.Transform(position=(0.0, 5.0, 10.0)), ng.Camera())
        app.world.component(cam, ng.Transform).look_at((0.0, 0.0, 0.0))
        app.set_camera(cam)
        (crate,) = _crates(app.world, [(0.0, 1.0, 0.0)])
        app.run(frames=1)
        assert app.pick(100.0, 50.0).entity == crate
        assert app.pick(2.0, 2.0) is None
        x, y = app.world_to_screen(app.world.component(crate, ng.Transform).position)
        assert app.pick(x, y).entity == crate and x == pytest.approx(100.0)
        eye = app.world.component(cam, ng.Transform).position
        centre = app.world.component(crate, ng.Transform).position
        distance = float(np.linalg.norm(centre - eye))
        np.testing.assert_allclose(app.screen_to_world(x, y, distance), centre, atol=1e-3)
    finally:
        app.close()


def test_world_to_screen_projects_known_points_and_screen_to_world_inverts_it():
    from engine.screen import from_gl, screen_to_world, to_ndc, world_to_screen

    world, _ = _camera_world()  # 200x100, at (0, 5, 10) looking at the origin, 60 degrees
    np.testing.assert_allclose(world_to_screen(world, (0.0, 0.0, 0.0)), (100.0, 50.0), atol=1e-4)
    # A point on the top edge's ray, 30 degrees above the view axis: y 0, the top.
    eye, axis = np.array([0.0, 5.0, 10.0]), np.array([0.0, -5.0, -10.0]) / np.hypot(5, 10)
    up = np.array([0.0, 10.0, -5.0]) / np.hypot(5, 10)
    top = eye + 7.0 * (axis + np.tan(np.radians(30.0)) * up)
    np.testing.assert_allclose(world_to_screen(world, top), (100.0, 0.0), atol=1e-3)
    points = np.array([[0.0, 0.0, 0.0], [0.0, 5.0, 20.0], [3.0, 1.0, -2.0]])  # one behind
    screen = world_to_screen(world, points)
    assert screen.shape == (3, 2) and np.isnan(screen[1]).all() and screen[2, 0] > 100.0
    x, y = screen[2]
    distance = float(np.linalg.norm(points[2] - eye))
    np.testing.assert_allclose(screen_to_world(world, x, y, distance), points[2], atol=1e-4)
    assert from_gl(20.0, 30.0, 100.0) == (20.0, 70.0)  # pyglet's y, up from the bottom
    np.testing.assert_allclose(to_ndc(0.0, 0.0, 200.0, 100.0), (-1.0, 1.0))  # top-left
