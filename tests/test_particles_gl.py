"""The particle presets rendered on a headless context: a fire and a smoke column over
plain ground, stepped a fixed time with fixed seeds, against goldens and plain checks of
what a person would see (fire bright and warm, smoke grey, both standing on the ground)."""

import numpy as np
import pytest

from engine.assets.shapes import plane
from engine.components import Camera, DirectionalLight, MeshRenderer, Transform
from engine.math.matrices import quat_from_yaw_pitch
from engine.particles import presets
from engine.resources import ActiveCamera, Environment
from engine.systems.particles import ParticleSystem
from engine.testing import extract, make_world, tick
from tests.gl_scene import SIZE, model

pytestmark = pytest.mark.gl

FIRE_BASE = (0.0, 0.25, 0.0)  # the emitter, among where the logs would be
SMOKE_BASE = (0.0, 0.3, 0.0)


def _scene(camera: tuple[float, float, float], pitch: float, dusk: bool = False):
    world = make_world(SIZE)
    world.create_entity(Transform(), MeshRenderer(model(plane(20, 20), (0.35, 0.45, 0.3))))
    cam = world.create_entity(
        Transform(position=camera, rotation=quat_from_yaw_pitch(0, pitch)), Camera()
    )
    world.resource(ActiveCamera).entity = cam
    env = world.resource(Environment)
    env.fog_density, env.ambient, env.fog_color = 0.0, 0.25, (0.55, 0.65, 0.8)
    sun = DirectionalLight(direction=(-0.5, -1.0, -0.4))
    if dusk:  # where a campfire is seen: its glow over darkening ground
        env.ambient, env.fog_color = 0.08, (0.22, 0.24, 0.34)
        sun.intensity = 0.3
    world.create_entity(sun)
    return world


def _row_of(world, point) -> float:
    """The image row (0 at the top) where a world point projects."""
    clip = extract(world).camera.view_projection @ np.array([*point, 1.0])
    return (1.0 - clip[1] / clip[3]) / 2.0 * SIZE[1]


def _with_and_without(frames, world, emitter, at, steps):
    """The scene rendered before and after adding ``emitter`` at ``at`` and stepping it."""
    frame = frames(world)
    empty = frame.render().astype(int)
    world.create_entity(Transform(position=at), emitter)
    tick(world, ParticleSystem(), steps=steps)
    return empty, frame.render()


def test_fire_is_bright_warm_and_rises_from_the_ground(frames, golden):
    world = _scene(camera=(0.0, 1.2, 2.2), pitch=-14.0, dusk=True)
    empty, pixels = _with_and_without(frames, world, presets.fire(seed=1), FIRE_BASE, 90)
    golden("particles_fire", pixels)
    shot = pixels.astype(int)
    changed = np.abs(shot - empty).max(axis=2) > 24
    assert changed.sum() > 150, "no fire drawn"
    r, g, b = (shot - empty)[changed].mean(axis=0)  # additive: the light the flames add
    assert r > g + 15 and g > b + 15 and r > 60, f"the flames add no warm light: {(r, g, b)}"
    hot = (shot[..., 0] > 245) & (shot[..., 1] > 190)
    assert hot.sum() > 10, "no yellow-white core"
    # Flames cover a little of what is behind them (ADDITIVE_COVER) and add far more.
    assert (shot - empty).min() >= -0.4 * empty.max(), "the flames hide what is behind"
    assert shot.sum() > empty.sum()
    rows, columns = np.nonzero(changed)
    ground = _row_of(world, (0.0, 0.0, 0.0))
    assert np.percentile(rows, 98) <= ground + 1  # nothing under the ground
    assert rows.mean() < ground - 8 and rows.min() < _row_of(world, (0.0, 0.8, 0.0))
    assert abs(columns.mean() - SIZE[0] / 2) < 8


def test_smoke_is_grey_and_rises_in_a_column(frames, golden):
    world = _scene(camera=(0.0, 1.6, 5.0), pitch=4.0)
    empty, pixels = _with_and_without(frames, world, presets.smoke(seed=2), SMOKE_BASE, 300)
    golden("particles_smoke", pixels)
    shot = pixels.astype(int)
    changed = np.abs(shot - empty).max(axis=2) > 12
    assert changed.sum() > 200, "no smoke drawn"

    def saturation(image):
        return (image.max(axis=1) - image.min(axis=1)) / np.maximum(image.max(axis=1), 1)

    assert saturation(shot[changed]).mean() < 0.75 * saturation(empty[changed]).mean()
    # Grey over the blue sky or the green ground: each difference between two channels
    # lies between what was behind and 0 (a tint of the smoke's own would take it past).
    for a, b in ((0, 2), (1, 2), (0, 1)):
        behind = empty[changed, a] - empty[changed, b]
        seen = shot[changed, a] - shot[changed, b]
        low, high = np.minimum(behind, 0) - 6, np.maximum(behind, 0) + 6
        assert ((seen >= low) & (seen <= high)).mean() > 0.95, f"smoke tinted in {a}, {b}"
    assert shot[changed].max() < 250, "smoke glows"
    rows, columns = np.nonzero(changed)
    assert np.percentile(rows, 98) <= _row_of(world, (0.0, 0.0, 0.0)) + 1
    assert rows.min() < _row_of(world, (0.0, 1.8, 0.0))  # a column, not a puff
    assert rows.mean() < _row_of(world, (0.0, 0.6, 0.0))
    assert columns.mean() > SIZE[0] / 2 + 1  # leaning downwind (+x, to the right)
