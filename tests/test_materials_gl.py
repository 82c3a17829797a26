"""Golden images and pixel checks for each material technique of the entity pass."""

import numpy as np
import pytest

from engine.assets.mesh import ImageData, Material, Model, ModelPart
from engine.assets.normal_maps import normal_map_from_height
from engine.assets.shapes import plane
from engine.assets.textures import checker_texture
from engine.components import Camera, DirectionalLight, MeshRenderer, Transform
from engine.math.matrices import quat_from_yaw_pitch
from engine.resources import ActiveCamera, Environment
from engine.systems.transform import TransformSystem
from engine.testing import extract, make_world, tick
from game.models import fern
from tests.gl_scene import SIZE, render

pytestmark = pytest.mark.gl


def _world(camera_at=(0, 0, 3), yaw=0.0, pitch=0.0, sun=(-0.3, -0.4, -1.0)):
    world = make_world(SIZE)
    cam = world.create_entity(
        Transform(position=camera_at, rotation=quat_from_yaw_pitch(yaw, pitch)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    world.resource(Environment).fog_density = 0.0
    world.resource(Environment).ambient = 0.1
    world.create_entity(DirectionalLight(direction=sun))
    return world


def _wall(material: Material, **transform):
    """A 2x2 m square facing the camera (+Z)."""
    card = plane(2.0, 2.0)
    stand = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], np.float32)
    return Model([ModelPart(card, material, stand)]), transform


def _bumps(size=64, cells=4) -> np.ndarray:
    y, x = np.mgrid[0:size, 0:size] / size * cells * 2 * np.pi
    return (np.sin(x) * np.sin(y) + 1.0) * 0.5


def test_normal_map_shows_relief_that_flat_shading_lacks(ctx, golden):
    grey = Material(base_color=(0.7, 0.7, 0.7, 1))
    bumpy = Material(
        base_color=(0.7, 0.7, 0.7, 1), normal_map=normal_map_from_height(_bumps(), strength=20.0)
    )
    images = []
    for material in (grey, bumpy):
        world = _world()
        model, _ = _wall(material)
        world.create_entity(Transform(), MeshRenderer(model))
        images.append(render(ctx, world)[0])
    flat, relief = (image.astype(float).mean(axis=2)[32:96, 32:96] for image in images)
    assert flat.std() < 2.0  # a flat wall under a sun is evenly lit
    assert relief.std() > 12.0  # the normal map's bumps catch and lose the light
    golden("normal_map", images[1])


def test_tangents_follow_mirrored_uvs(ctx):
    """A wall whose U runs the other way must shade its bumps the same way round."""
    heights = np.tile(np.linspace(0, 1, 64), (64, 1))  # a ramp rising towards +U
    material = Material(normal_map=normal_map_from_height(heights * 8, strength=4.0))
    results = []
    for flip in (1.0, -1.0):
        world = _world(sun=(-1.0, 0.0, -0.3))  # light from +X
        model, _ = _wall(material)
        part = model.parts[0]
        part.mesh.uvs[:, 0] = part.mesh.uvs[:, 0] * flip
        part.mesh.tangents = None
        model = Model([ModelPart(part.mesh, material, part.matrix)])
        world.create_entity(Transform(), MeshRenderer(model))
        results.append(render(ctx, world)[0][64, 64].astype(float).mean())
    # A ramp rising to +U tilts normals to -U: lit less when U runs along +X (towards the sun).
    assert results[0] < results[1]


def test_specular_map_makes_some_texels_shiny_and_others_matte(ctx, golden):
    spec = checker_texture(64, 2, (255, 255, 255, 255), (0, 0, 0, 255))
    world = _world(sun=(0.0, 0.0, -1.0))
    shiny = Material(
        base_color=(0.2, 0.2, 0.25, 1), reflectivity=1.0, shine_damper=2.0, specular_map=spec
    )
    model, _ = _wall(shiny)
    world.create_entity(Transform(), MeshRenderer(model))
    pixels = render(ctx, world)[0].astype(float)
    golden("specular_map", pixels.astype(np.uint8))
    quadrants = [pixels[30:60, 30:60], pixels[30:60, 68:98], pixels[68:98, 30:60]]
    means = [q.mean() for q in quadrants]
    assert abs(means[0] - means[1]) > 40  # neighbouring checker cells: shiny vs matte
    assert abs(means[0] - means[2]) > 40
    assert abs(means[1] - means[2]) < 10


def _atlas() -> ImageData:
    colours = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0)]
    cells = [np.full((8, 8, 4), (*c, 255), np.uint8) for c in colours]
    return ImageData(np.vstack([np.hstack(cells[:2]), np.hstack(cells[2:])]), "atlas")


def test_atlas_index_picks_the_cell_and_instances_share_a_draw(ctx, golden):
    world = _world(camera_at=(0, 0, 6))
    material = Material(texture=_atlas(), atlas_rows=2)
    model, _ = _wall(material)
    xs = (-3.3, -1.1, 1.1, 3.3)
    for index, x in enumerate(xs):
        world.create_entity(
            Transform(position=(x, 0, 0), scale=0.5), MeshRenderer(model, atlas_index=index)
        )
    pixels, stats = render(ctx, world)
    assert stats.draw_calls == 1 + 2  # one instanced draw, and one in each shadow cascade
    golden("atlas", pixels)
    row = pixels[64].astype(int)
    saturated = row.max(axis=1) - row.min(axis=1) > 120  # atlas cells, not the grey sky
    starts = np.flatnonzero(np.diff(np.concatenate([[0], saturated.astype(int)])) == 1)
    seen = [tuple((row[s + 2] > 128).astype(int)) for s in starts]
    assert seen == [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0)]  # left to right: index 0..3


def test_atlas_entities_share_one_batch_in_the_queue():
    world = _world()
    model = fern()
    for index in range(4):
        world.create_entity(
            Transform(position=(index, 0, -2)), MeshRenderer(model, atlas_index=index)
        )
    tick(world, TransformSystem())
    queue = extract(world)
    assert queue.draw_calls == 1
    assert sorted(queue.batches[0].atlas.tolist()) == [0, 1, 2, 3]


def test_cutout_fern_from_both_sides(ctx, golden):
    shots = []
    for yaw, z in ((0.0, 1.6), (180.0, -1.6)):
        world = _world(camera_at=(0, 0.5, z), yaw=yaw)
        world.resource(Environment).fog_color = (0.2, 0.3, 0.9)
        world.create_entity(Transform(), MeshRenderer(fern()))
        shots.append(render(ctx, world)[0])
    front, back = shots
    golden("fern_cutout", np.hstack([front, back]))
    for image in (front, back):
        rgb = image.astype(float)
        background = (rgb[..., 2] > rgb[..., 1] + 40).mean()
        leaves = (rgb[..., 1] > rgb[..., 2] + 10).mean()
        assert 0.3 < background < 0.97  # the cut-out shows the sky through the card
        assert leaves > 0.03  # and leaves, lit, from this side too
        assert rgb[rgb[..., 1] > rgb[..., 2] + 10].mean() > 25  # not black from behind
