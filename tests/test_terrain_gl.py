"""Terrain on the GPU: golden images of a heightmap terrain and a procedural one with a blend
map, the tutorials' heightmap and blend map, no cracks between chunks or terrains, the clip
plane, point-lit chunks, and GPU objects released with the terrain."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.assets.image import load_image
from engine.assets.textures import dirt_texture, grass_texture, path_texture, rock_texture
from engine.components import Camera, DirectionalLight, PointLight, Transform
from engine.components.terrain import Terrain, TerrainLayer
from engine.extraction import default_extraction
from engine.math.matrices import quat_from_yaw_pitch
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.resources import ActiveCamera, Environment
from engine.systems.transform import TransformSystem
from engine.terrain import (
    HeightGenerator,
    blend_map_image,
    height_at,
    path_distance,
    slope_field,
    smooth_path,
    terrain_from_function,
    terrain_from_heightmap,
)
from engine.testing import extract, make_world, tick
from tests.conftest import require_testdata
from tests.gl_scene import SIZE, render, terrain_world

pytestmark = pytest.mark.gl
MAGENTA = (1.0, 0.0, 1.0)


# Plain white layers: these tests look at shape and light, not at the engine's ground.
WHITE = (TerrainLayer(),)


def _layers(size: int = 64) -> tuple[TerrainLayer, ...]:
    return (
        TerrainLayer(grass_texture(size, 1), 4.0),
        TerrainLayer(dirt_texture(size, 2), 3.0),
        TerrainLayer(rock_texture(size, 3), 5.0),
        TerrainLayer(path_texture(size, 4), 2.0),
    )


def _save(folder: Path, name: str, pixels: np.ndarray) -> None:
    """Keep the render beside the test's other output, to look at when it fails."""
    Image.fromarray(pixels).save(folder / f"{name}.png")


def _hill_png(path: Path) -> None:
    n = 33
    t = np.linspace(-1.0, 1.0, n)
    x, z = np.meshgrid(t, t)
    h = np.exp(-((x - 0.2) ** 2 + (z + 0.1) ** 2) * 4.0) + 0.25 * np.sin(x * 6.0) * (z + 1) / 2
    h = (h - h.min()) / (h.max() - h.min())
    Image.fromarray((h * 65535).astype(np.uint16)).save(path)


def test_heightmap_terrain_golden(ctx, golden, tmp_path):
    _hill_png(tmp_path / "hill.png")
    terrain = terrain_from_heightmap(
        tmp_path / "hill.png", size=32.0, min_height=0.0, max_height=8.0, origin=(-16.0, -16.0)
    )
    terrain.layers = (TerrainLayer(grass_texture(64, 1), 4.0), *_layers()[1:])
    world = terrain_world(terrain, (0.0, 13.0, 15.0), pitch=-28.0)
    pixels, stats = render(ctx, world)
    _save(tmp_path, "terrain_heightmap", pixels)
    # One chunk, in two bands: its far rows are past the shadows' vertex distance.
    assert stats.draw_calls == 2 and stats.triangles >= 2 * 32 * 32
    green = pixels[90:120].reshape(-1, 3).astype(int)
    assert (green[:, 1] > green[:, 0]).mean() > 0.8  # grass in front
    golden("terrain_heightmap", pixels)


def _procedural(n=65, size=64.0, origin=(-32.0, -32.0)) -> Terrain:
    gen = HeightGenerator(seed=5, octaves=((16.0, 0.7), (8.0, 0.2), (4.0, 0.1)), amplitude=14.6)
    terrain = terrain_from_function(gen.grid, n, size, origin, layers=_layers(), chunk_cells=16)
    slope = slope_field(terrain, 128)
    line = smooth_path(np.array([(-30.0, 20.0), (-5.0, 5.0), (5.0, -10.0), (30.0, -25.0)]))
    path = np.clip(2.0 - path_distance(terrain, 128, line, 4.0), 0.0, 1.0)
    dirt = np.zeros((128, 128))
    dirt[:, :40] = 1.0
    rock = np.clip((slope - 18.0) / 8.0, 0.0, 1.0)
    terrain.blend_map = blend_map_image(dirt * (1 - path), rock * (1 - path), path)
    return terrain


def test_procedural_terrain_with_blend_map_golden(ctx, golden, tmp_path):
    terrain = _procedural()
    y = height_at(terrain, 0.0, 28.0)
    world = terrain_world(terrain, (0.0, y + 14.0, 28.0), pitch=-30.0)
    pixels, stats = render(ctx, world)
    _save(tmp_path, "terrain_blend", pixels)
    assert stats.draw_calls >= 4
    colours = pixels.reshape(-1, 3).astype(int)
    brown = (colours[:, 0] > colours[:, 1] + 10).mean()  # dirt strip and path
    green = (colours[:, 1] > colours[:, 0] + 10).mean()
    assert brown > 0.05 and green > 0.1
    golden("terrain_blend", pixels)


def test_tutorial_heightmap_and_blend_map_render(ctx, golden, tmp_path):
    folder = require_testdata() / "terrain" / "thinmatrix"
    layers = _layers()
    terrain = terrain_from_heightmap(
        folder / "heightmap.png",
        size=800.0,
        min_height=-40.0,
        max_height=40.0,
        origin=(-400.0, -800.0),
        blend_map=load_image(folder / "blendMap.png"),
        layers=(layers[0], layers[1], TerrainLayer(grass_texture(64, 9), 6.0), layers[3]),
    )
    # Over the south-west corner of the map, looking north-east across the paths.
    world = terrain_world(terrain, (-330.0, 70.0, -70.0), yaw=-35.0, pitch=-22.0, fog=0.002)
    pixels, stats = render(ctx, world)
    _save(tmp_path, "terrain_thinmatrix", pixels)
    assert stats.draw_calls > 4
    golden("terrain_thinmatrix", pixels, tolerance=3.0)


def _top_down(ctx, terrains, height=70.0, size=(128, 128)):
    world = make_world(size)
    for terrain in terrains:
        world.create_entity(terrain)
    cam = world.create_entity(
        Transform(position=(0.0, height, 0.0), rotation=quat_from_yaw_pitch(0.0, -89.9)),
        Camera(fov_y=60.0, far=1000.0),
    )
    world.resource(ActiveCamera).entity = cam
    env = world.resource(Environment)
    env.fog_color, env.fog_density = MAGENTA, 0.0
    world.create_entity(DirectionalLight(direction=(0.0, -1.0, 0.0)))
    tick(world, TransformSystem())
    lods = set(extract(world).terrain.lods)
    return (*render(ctx, world), lods)


def _magenta(pixels: np.ndarray) -> np.ndarray:
    p = pixels.astype(int)
    return (p[..., 0] > 200) & (p[..., 2] > 200) & (p[..., 1] < 60)


def test_no_cracks_between_chunks_at_different_detail_or_between_terrains(ctx, tmp_path):
    gen = HeightGenerator(seed=2, octaves=((8.0, 0.6), (3.0, 0.4)), amplitude=21.5)
    terrains = [
        terrain_from_function(
            gen.grid, 65, 64.0, (x, z), chunk_cells=8, lod_distance=70.0, layers=WHITE
        )
        for x in (-64.0, 0.0)
        for z in (-64.0, 0.0)
    ]
    pixels, stats, lods = _top_down(ctx, terrains)
    _save(tmp_path, "terrain_cracks", pixels)
    assert stats.draw_calls > 100 and len(lods) > 1  # neighbours at different detail
    # The camera sees only terrain: any background showing through is a crack.
    assert _magenta(pixels).sum() == 0
    for terrain in terrains:
        terrain.max_lod = 0
        terrain.revision += 1
    full, _, lods = _top_down(ctx, terrains)
    assert lods == {0} and _magenta(full).sum() == 0


def test_clip_plane_cuts_the_terrain(ctx):
    terrain = _procedural()
    world = terrain_world(terrain, (0.0, 40.0, 40.0), pitch=-40.0)
    tick(world, TransformSystem())
    queue = extract(world)
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    try:
        renderer.render(queue, target.fbo)
        whole = read_pixels(target.fbo)
        clipped = dataclasses.replace(queue, clip_plane=np.array([0, 1, 0, -100.0], np.float32))
        renderer.render(clipped, target.fbo)
        cut = read_pixels(target.fbo)
    finally:
        target.release()
        renderer.release()
    fog = np.array(queue.fog_color) * 255
    assert np.abs(whole[100].astype(float) - fog).mean() > 20
    assert np.abs(cut[100].astype(float) - fog).mean() < 2


def test_a_lamp_lights_the_chunks_it_reaches(ctx, tmp_path):
    flat = Terrain(
        np.zeros((33, 33)), size=32.0, origin=(-16.0, -16.0), chunk_cells=8, layers=WHITE
    )
    world = terrain_world(flat, (0.0, 10.0, 14.0), pitch=-40.0, sun=False)
    world.create_entity(DirectionalLight(color=(0.0, 0.0, 0.0)))  # night: only the lamp
    world.resource(Environment).ambient = 0.05
    dark, _ = render(ctx, world)
    world.create_entity(
        Transform(position=(0.0, 0.5, 2.0)),
        PointLight(color=(1.0, 0.6, 0.2), intensity=3.0, attenuation=(1.0, 0.3, 0.6)),
    )
    lit, _ = render(ctx, world)
    _save(tmp_path, "terrain_lamp", np.hstack([dark, lit]))
    centre = lit[58:70, 56:70].astype(float).mean(axis=(0, 1))
    assert centre.sum() > dark[58:70, 56:70].astype(float).mean(axis=(0, 1)).sum() + 150
    assert centre[0] > centre[2]  # warm light
    corner = np.abs(lit[5:15, 5:15].astype(float) - dark[5:15, 5:15]).mean()
    assert corner < 8  # far from the lamp nothing changes


def test_terrain_gpu_objects_are_released_with_the_terrain(ctx):
    """Counted on the context's ledger of live GL objects (``renderer.gl_objects``): once a
    terrain leaves, its chunk meshes and shared buffers go at once and its textures once
    idle, so the frame holds what it held before the terrain came (less the programs,
    which stay for the renderer's life)."""
    from engine.render.textures import IDLE_FRAMES

    terrain = _procedural()
    world = terrain_world(terrain, (0.0, 40.0, 40.0), pitch=-40.0)
    renderer, system, target = Renderer(ctx), default_extraction(), RenderTarget(ctx, (32, 32))

    def frames(count: int = 1) -> dict[str, int]:
        for _ in range(count):
            renderer.render(extract(world, system), target.fbo)
        counts = renderer.gl_objects.counts()
        counts.pop("program", None)
        return counts

    try:
        tick(world, TransformSystem())
        entity = next(e for e, _ in world.get_component(Terrain))
        world.delete_entity(entity)
        before = frames()
        world.create_entity(terrain)
        with_terrain = frames()
        assert with_terrain["vertex_array"] > before.get("vertex_array", 0)
        assert with_terrain["texture"] > before["texture"]
        world.delete_entity(next(e for e, _ in world.get_component(Terrain)))
        gone = frames()
        for kind in ("buffer", "vertex_array"):
            assert gone.get(kind, 0) == before.get(kind, 0), kind
        assert frames(IDLE_FRAMES + 1) == before  # the textures too, once idle
    finally:
        target.release()
        renderer.release()


def test_things_standing_on_the_terrain_cast_shadows_on_it(ctx, tmp_path):
    from engine.assets.mesh import Material, Model
    from engine.assets.shapes import box
    from engine.components import MeshRenderer

    flat = Terrain(
        np.zeros((33, 33)), size=32.0, origin=(-16.0, -16.0), chunk_cells=16, layers=WHITE
    )
    world = terrain_world(flat, (0.0, 12.0, 12.0), pitch=-45.0, sun=False, fog=0.0)
    world.create_entity(DirectionalLight(direction=(0.0, -1.0, 0.0)))  # straight down
    plain, _ = render(ctx, world)
    slab = Model.single(box(4.0, 0.2, 4.0), Material(base_color=(1.0, 0.0, 0.0, 1.0)))
    world.create_entity(Transform(position=(0.0, 3.0, -4.0)), MeshRenderer(slab))
    shaded, _ = render(ctx, world)
    _save(tmp_path, "terrain_shadow", np.hstack([plain, shaded]))
    reds = shaded.astype(int)
    ground = (reds[..., 0] - reds[..., 1] < 30) & (np.abs(shaded.astype(int) - plain).sum(-1) > 60)
    assert ground.sum() > 50  # a patch of terrain went dark, and it is not the red slab
    far = np.abs(shaded[110:, :20].astype(int) - plain[110:, :20]).mean()
    assert far < 2


def test_terrain_past_the_vertex_distance_receives_per_vertex(ctx):
    from engine.systems.shadow import ShadowSettings

    flat = Terrain(
        np.zeros((65, 65)), size=128.0, origin=(-64.0, -128.0), chunk_cells=16, layers=WHITE
    )
    world = terrain_world(flat, (0.0, 5.0, 0.0), pitch=-10.0, fog=0.0)
    world.set_resource(ShadowSettings(distance=100.0, vertex_distance=40.0))
    tick(world, TransformSystem())
    queue = extract(world)
    renderer, target = Renderer(ctx), RenderTarget(ctx, SIZE)
    asked: list[dict] = []
    real_get = renderer.shaders.get
    renderer.shaders.get = lambda name, **d: asked.append(d) or real_get(name, **d)
    try:
        renderer.render(queue, target.fbo)
    finally:
        target.release()
        renderer.release()
    kinds = [
        "vertex" if d.get("SHADOW_VERTEX") else "pixel" if d.get("SHADOW_CASCADES") else "none"
        for d in asked
        if "BLEND_MAP" in d
    ]
    draws = queue.terrain
    wholly_past = [40.0 < draws.distance(i) < 100.0 for i in range(len(draws.chunks))]
    assert any(wholly_past) and not all(wholly_past)
    # Chunks wholly past it are drawn whole, per vertex; the camera's own chunks in bands,
    # per pixel near the eye and per vertex (or without shadows) beyond.
    assert kinds.count("vertex") >= sum(wholly_past)
    assert "pixel" in kinds and len(kinds) > len(draws.chunks)


def test_terrain_drawn_in_pieces_by_shadow_variant_has_no_cracks(ctx, tmp_path):
    from engine.systems.shadow import ShadowSettings

    gen = HeightGenerator(seed=2, octaves=((8.0, 0.6), (3.0, 0.4)), amplitude=2.15)
    terrain = terrain_from_function(
        gen.grid, 65, 64.0, (-32.0, -32.0), chunk_cells=32, layers=WHITE
    )
    world = terrain_world(terrain, (0.0, 9.0, 0.0), pitch=-45.0, fog=0.0)
    world.resource(Environment).fog_color = MAGENTA
    # The vertex distance's sphere crosses the view: the camera's chunks are drawn in bands.
    world.set_resource(ShadowSettings(distance=40.0, vertex_distance=12.0))
    tick(world, TransformSystem())
    chunks = len(extract(world).terrain.chunks)
    pixels, stats = render(ctx, world)
    _save(tmp_path, "terrain_pieces", pixels)
    assert stats.draw_calls > chunks
    lower = pixels[int(pixels.shape[0] * 0.4) :]  # ground within about 20 m
    assert _magenta(lower).sum() == 0
