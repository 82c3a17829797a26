"""GPU skinning on a headless context: a posed bar bends where its palette says, in the main
view and in its shadow, and a skinned model at rest draws as the same model unposed."""

import math

import numpy as np
import pytest

from engine.animation.clip import AnimationClip, Channel
from engine.animation.sampling import Track
from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.assets.shapes import box, plane
from engine.components import Camera, DirectionalLight, MeshRenderer, Transform
from engine.components.animation import Animator, Skeleton
from engine.math.matrices import quat_from_yaw_pitch
from engine.resources import ActiveCamera, Environment
from engine.systems.animation import AnimationSystem
from engine.testing import make_world, tick
from tests.gl_scene import SIZE, model, top_down_scene
from tests.helpers import chain

pytestmark = pytest.mark.gl

BAR_COLOR = (0.9, 0.2, 0.1)


def _bar(segments: int = 8) -> Model:
    """A 0.3 m thick bar 2 m tall, in ``segments`` slabs: the lower half follows joint 0, the
    upper half joint 1 (which sits at y = 1), blended over the middle slab."""
    slabs = []
    for i in range(segments):
        slab = box(0.3, 2.0 / segments, 0.3)
        slabs.append((slab, (i + 0.5) * 2.0 / segments))
    positions = np.concatenate([s.positions + np.array([0.0, y, 0.0]) for s, y in slabs])
    normals = np.concatenate([s.normals for s, _ in slabs])
    uvs = np.concatenate([s.uvs for s, _ in slabs])
    offsets = np.cumsum([0] + [len(s.positions) for s, _ in slabs[:-1]])
    indices = np.concatenate([s.indices + o for (s, _), o in zip(slabs, offsets, strict=True)])
    upper = np.clip((positions[:, 1] - 0.875) / 0.25, 0.0, 1.0)
    joints = np.tile(np.array([0, 1, 0, 0], np.uint16), (len(positions), 1))
    weights = np.column_stack([1 - upper, upper, np.zeros((len(positions), 2))])
    mesh = MeshData(positions, normals, uvs, indices, "bar", joints, weights)
    half = math.radians(45.0)
    bend = AnimationClip(
        "bend",
        [
            Channel(
                1,
                "rotation",
                Track([0.0, 1.0], [[0, 0, 0, 1], [0, 0, math.sin(half), math.cos(half)]]),
            )
        ],
    )
    material = Material(base_color=(*BAR_COLOR, 1.0))
    return Model([ModelPart(mesh, material)], "bar", chain(2), [bend])


def _front_view(sun=(0.0, -1.0, -0.3)):
    world = make_world(SIZE)
    cam = world.create_entity(Transform(position=(0, 1, 5)), Camera())
    world.resource(ActiveCamera).entity = cam
    world.resource(Environment).fog_density = 0.0
    world.create_entity(DirectionalLight(direction=sun))
    return world


def _is_bar(pixel) -> bool:
    r, g, b = (int(c) for c in pixel[:3])
    return r > 100 and r > 2 * g and r > 2 * b


def _pixel(x: float, y: float) -> tuple[int, int]:
    """Row and column of the point (x, y, 0) seen from the front camera at (0, 1, 5)."""
    scale = SIZE[1] / 2 / (5 * math.tan(math.radians(30)))
    return int(SIZE[1] / 2 - (y - 1) * scale), int(SIZE[0] / 2 + x * scale)


def _add_bent_bar(world) -> None:
    """The bar at the origin, posed at the end of its clip: bent 90 degrees at y = 1."""
    bar = _bar()
    world.create_entity(
        Transform(),
        MeshRenderer(bar),
        Skeleton(bar.skeleton),
        Animator(bar.animations, time=1.0, loop=False, playing=False),
    )
    tick(world, AnimationSystem())


def test_a_posed_bar_bends_at_its_joint(frames):
    world = _front_view()
    _add_bent_bar(world)
    pixels = frames(world).render()
    assert _is_bar(pixels[_pixel(0.0, 0.5)])  # the lower half stands
    assert _is_bar(pixels[_pixel(-0.6, 1.05)])  # the upper half points left
    assert not _is_bar(pixels[_pixel(0.0, 1.7)])  # nothing where it stood


def test_a_skinned_bar_at_rest_draws_as_the_bar_unposed(frames):
    posed_world, still_world = _front_view(), _front_view()
    bar = _bar()
    posed_world.create_entity(Transform(), MeshRenderer(bar), Skeleton(bar.skeleton))
    still_world.create_entity(Transform(), MeshRenderer(bar))
    posed = frames(posed_world).render().astype(int)
    still = frames(still_world).render().astype(int)
    assert np.abs(posed - still).max() <= 2
    assert np.mean([_is_bar(p) for p in posed.reshape(-1, 3)]) > 0.01  # the bar is there


def test_the_bent_bar_casts_a_bent_shadow(frames):
    world, _ = top_down_scene(sun=(0.0, -1.0, -1.0))  # shadows towards -z
    _add_bent_bar(world)
    luma = frames(world).render().astype(float).mean(axis=2)
    px_per_m = SIZE[0] / (2 * 8 * math.tan(math.radians(30)))
    at = lambda x, z: luma[int(64 + z * px_per_m), int(64 + x * px_per_m)]  # noqa: E731
    # The upper half lies along -x at height 1, so its shadow falls 1 m towards -z there.
    assert at(-0.6, -1.0) < 0.7 * at(0.6, -1.0)
    # Straight, the bar's top would shadow 1.5 m out along -z; bent, that ground is lit.
    assert at(0.0, -1.8) > 0.9 * at(0.6, -1.8)


def _hiker_world(camera: Transform, sun=(-0.4, -1.0, -0.5)):
    from game.character import build_character

    world = make_world(SIZE)
    world.create_entity(Transform(), MeshRenderer(model(plane(8, 8), (0.45, 0.6, 0.35))))
    world.resource(ActiveCamera).entity = world.create_entity(camera, Camera(fov_y=40.0))
    world.resource(Environment).fog_density = 0.0
    world.resource(Environment).ambient = 0.25
    world.create_entity(DirectionalLight(direction=sun))
    hiker = build_character()
    world.create_entity(
        Transform(),
        MeshRenderer(hiker),
        Skeleton(hiker.skeleton),
        Animator(hiker.animations, "walk", time=0.3, playing=False),
    )
    tick(world, AnimationSystem())
    return world


def test_golden_the_hiker_mid_walk(frames, golden):
    side = Transform(position=(4.0, 1.2, 2.0), rotation=quat_from_yaw_pitch(63.4, -4.0))
    pixels = frames(_hiker_world(side)).render()
    golden("hiker_walk", pixels)
    shirt = pixels[:, :, 0].astype(int) - pixels[:, :, 2].astype(int) > 60  # the red plaid
    assert shirt.mean() > 0.005


def test_golden_the_hiker_mid_walk_shadow(frames, golden):
    above = Transform(position=(0.0, 6.0, 0.0), rotation=quat_from_yaw_pitch(0.0, -90.0))
    world = _hiker_world(above, sun=(0.0, -1.0, -0.6))
    pixels = frames(world).render()
    golden("hiker_walk_shadow", pixels)
    luma = pixels.astype(float).mean(axis=2)
    px_per_m = SIZE[0] / (2 * 6 * math.tan(math.radians(20)))
    # The sun leans towards -z: the body's shadow lies about a metre that way, none behind.
    shadowed = luma[int(64 - 1.0 * px_per_m), 64]
    assert shadowed < 0.75 * luma[int(64 + 1.0 * px_per_m), 64]


def test_a_moving_character_redraws_its_shadow_not_the_still_casters(frames):
    world, _ = top_down_scene(sun=(0.0, -1.0, -1.0))
    world.create_entity(
        Transform(position=(2.0, 0.5, 0.0)), MeshRenderer(model(box(1, 1, 1), (0.3, 0.3, 0.8)))
    )
    bar = _bar()
    world.create_entity(
        Transform(position=(-1.0, 0.0, 0.0)),
        MeshRenderer(bar),
        Skeleton(bar.skeleton),
        Animator(bar.animations, loop=False),
    )
    shown = frames(world)
    shadow = shown.renderer.pass_named("shadow")
    px_per_m = SIZE[0] / (2 * 8 * math.tan(math.radians(30)))

    def luma_at(x: float, z: float) -> float:
        pixels = shown.render().astype(float).mean(axis=2)
        return pixels[int(64 + z * px_per_m), int(64 + x * px_per_m)]

    tick(world, AnimationSystem())
    upright_tip = luma_at(-1.0, -1.8)  # the straight bar's top shadows 1.5-2 m towards -z
    assert shadow.redrawn > 0
    tick(world, AnimationSystem(), dt=0.5, steps=2)  # now bent: its top lies along -x
    bent_tip = luma_at(-1.0, -1.8)
    assert shadow.redrawn == 0 and shadow.moved > 0  # the plane and crate were not redrawn
    assert bent_tip > 1.3 * upright_tip
    assert luma_at(2.0, -1.0) < 0.7 * luma_at(2.0, 1.0)  # the crate's shadow is still there
