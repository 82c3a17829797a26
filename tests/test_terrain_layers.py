"""Terrain layers (#21): one to four, padded by the engine, checked when assigned too; with
none, the engine's own grass, dirt and rock, painted by slope, so any grid looks like land."""

import numpy as np
import pytest

from engine.assets.mesh import ImageData
from engine.components.terrain import Terrain, TerrainLayer
from engine.terrain import blend_weights_at, ground_layers
from engine.terrain.ground import PAINTED_SOURCE


def _ramp(n: int = 33, size: float = 64.0) -> np.ndarray:
    """Flat on the west half, a 45 degree face on the east half."""
    x = np.linspace(0.0, size, n)
    return np.tile(np.maximum(x - size / 2, 0.0), (n, 1))


def _image(colour) -> ImageData:
    return ImageData(np.full((4, 4, 4), (*colour, 255), np.uint8), f"<{colour}>")


def test_three_layers_are_padded_to_four_with_the_background():
    grass, dirt, rock = (TerrainLayer(_image(c)) for c in ((0, 200, 0), (120, 80, 40), (90,) * 3))
    terrain = Terrain(np.zeros((5, 5)), layers=(grass, dirt, rock))
    assert terrain.layers == (grass, dirt, rock, grass)
    # Assigned after construction (where three layers used to reach the render pass and
    # fail there with struct.error), the same.
    terrain.layers = [dirt, rock]
    assert terrain.layers == (dirt, rock, dirt, dirt)
    assert Terrain(np.zeros((3, 3)), layers=(rock,)).layers == (rock,) * 4


def test_an_image_is_a_layer_tiled_every_four_metres():
    image = _image((10, 20, 30))
    terrain = Terrain(np.zeros((3, 3)), layers=(image,))
    assert all(layer.texture is image and layer.tile == 4.0 for layer in terrain.layers)


@pytest.mark.parametrize(
    ("layers", "error", "message"),
    [
        ((TerrainLayer(),) * 5, ValueError, "1 to 4 layers"),
        (("grass.png",), TypeError, "layer 0 .background. must be a TerrainLayer"),
        ((TerrainLayer(), 3), TypeError, "layer 1 .red. must be a TerrainLayer"),
        (7, TypeError, "sequence of 1 to 4 TerrainLayer"),
    ],
)
def test_wrong_layers_are_refused_where_they_are_given(layers, error, message):
    with pytest.raises(error, match=message):
        Terrain(np.zeros((3, 3)), layers=layers)
    terrain = Terrain(np.zeros((3, 3)), layers=(TerrainLayer(),))
    with pytest.raises(error, match=message):
        terrain.layers = layers


def test_a_blend_map_must_be_an_image():
    with pytest.raises(TypeError, match="blend_map must be an ImageData"):
        Terrain(np.zeros((3, 3)), blend_map=np.zeros((4, 4, 4), np.uint8))


def test_a_terrain_given_no_layers_is_the_engines_grass_dirt_and_rock():
    terrain = Terrain(_ramp(), size=64.0)
    grass, dirt, rock = ground_layers()
    assert terrain.layers == (grass, dirt, rock, grass)
    for layer, green_over_red in ((grass, True), (rock, False)):
        mean = layer.texture.pixels[..., :3].reshape(-1, 3).mean(axis=0)
        assert (mean[1] > mean[0]) == green_over_red  # grass is green, rock is not
    assert not np.all(grass.texture.pixels[..., :3] == 255)  # not white
    # Painted by slope: grass on the flat half, rock on the 45 degree face.
    assert terrain.blend_map is not None and terrain.blend_map.source == PAINTED_SOURCE
    flat, steep = blend_weights_at(terrain, 10.0, 30.0), blend_weights_at(terrain, 50.0, 30.0)
    assert flat[0] > 0.9 and steep[2] > 0.9


def test_own_layers_keep_their_own_blend_map_or_none():
    mine = TerrainLayer(_image((1, 2, 3)))
    assert Terrain(_ramp(), layers=(mine,)).blend_map is None
    blend = _image((255, 0, 0))
    assert Terrain(_ramp(), blend_map=blend).blend_map is blend  # the ground's layers, my map
    later = Terrain(_ramp())
    later.layers = (mine,)  # the painting was for the ground's layers: it goes with them
    assert later.blend_map is None


@pytest.mark.gl
def test_the_engines_ground_and_three_assigned_layers_render(ctx):
    from engine.components import Camera, DirectionalLight, Transform
    from engine.math.matrices import quat_from_yaw_pitch
    from engine.resources import ActiveCamera
    from engine.testing import make_world
    from tests.gl_scene import SIZE, render

    def picture(terrain: Terrain) -> np.ndarray:
        world = make_world(SIZE)
        world.create_entity(terrain)
        world.create_entity(DirectionalLight(direction=(-0.4, -1.0, -0.3)))
        eye = Transform(position=(32.0, 30.0, 80.0), rotation=quat_from_yaw_pitch(0.0, -35.0))
        world.resource(ActiveCamera).entity = world.create_entity(eye, Camera())
        return render(ctx, world)[0][..., :3].astype(float)

    ground = picture(Terrain(_ramp(), size=64.0))
    lower = ground[SIZE[1] // 2 :].reshape(-1, 3).mean(axis=0)  # the land, under the horizon
    assert lower.max() < 200 and lower[1] > lower[2]  # not white snow: green-brown ground
    three = Terrain(_ramp(), size=64.0, layers=(TerrainLayer(),))
    three.layers = tuple(TerrainLayer(_image(c)) for c in ((0, 160, 0), (160, 0, 0), (0, 0, 160)))
    assert picture(three)[SIZE[1] // 2 :].mean() > 5  # drawn, not a struct.error
