"""GPU and memory lifetime (GL): the ledger of live GL objects, what closing an App leaves
on the context, and a shortened soak whose later checkpoints must agree."""

from __future__ import annotations

import pytest

from engine.bench.soak import CYCLE, Churn, build_soak, run_soak
from engine.render.context import check_gl_error
from engine.render.gl_objects import GlObjects
from tests.conftest import require_gl

pytestmark = pytest.mark.gl


def test_the_ledger_counts_objects_until_they_are_released(ctx):
    ledger = GlObjects.of(ctx)
    assert GlObjects.of(ctx) is ledger
    before = ledger.counts()
    buffer = ctx.buffer(reserve=64)
    texture = ctx.texture((4, 4), 4)
    framebuffer = ctx.framebuffer([texture])
    counts = ledger.counts()
    for kind in ("buffer", "texture", "framebuffer"):
        assert counts[kind] == before.get(kind, 0) + 1
    dropped = id(buffer)
    del buffer  # dropped unreleased: still alive on the GPU, so still counted
    assert dropped in map(id, ledger.live("buffer"))
    ledger.live("buffer")[-1].release()
    framebuffer.release()
    texture.release()
    assert ledger.counts() == before


def test_closing_an_app_releases_every_gl_object_it_made(tmp_path):
    require_gl()
    from engine.app import App

    app = App(size=(160, 120), headless=True)
    build_soak(app)
    churn = Churn(app, tmp_path)
    for frame in range(1, 31):  # boxes, a loaded .glb, water, an emitter, a label, a resize
        churn.step(frame)
        app.run(1)
    check_gl_error(app.ctx, "after the frames")
    ledger = GlObjects.of(app.ctx)
    kinds = set(ledger.counts())
    assert {"buffer", "texture", "framebuffer", "vertex_array", "program"} <= kinds
    left: dict[str, int] = {}
    release_context = app.ctx.release

    def release():
        left.update(ledger.counts())
        release_context()

    app.ctx.release = release
    app.close()
    # moderngl gives occlusion queries (the water's) no release: they go with the context.
    assert set(left) <= {"query"}, left
    assert app.stats.errors == []


def test_a_short_soak_keeps_gl_objects_and_dropped_assets_flat(tmp_path):
    require_gl()
    result = run_soak(frames=3 * CYCLE, warmup=2 * CYCLE, every=CYCLE, folder=tmp_path)
    start, end = result["checkpoints"][0], result["checkpoints"][-1]
    assert (start["frame"], end["frame"]) == (2 * CYCLE, 3 * CYCLE)
    assert start["gl"] == end["gl"] and start["gl_total"] > 0
    assert start["objects"] == end["objects"]  # no dropped model, mesh or texture held
    assert result["growth"]["traced_kib"] < 256  # a leak of a few hundred bytes a frame shows
    assert result["errors"] == []


def test_terrain_layer_images_swapped_out_are_not_held_by_the_terrain_pass(frames):
    import numpy as np

    from engine.assets.mesh import ImageData
    from engine.components.terrain import TerrainLayer
    from engine.terrain.build import terrain_from_function
    from tests.gl_scene import terrain_world

    def layers(seed: int) -> tuple[TerrainLayer, ...]:
        return tuple(
            TerrainLayer(ImageData(np.full((8, 8, 4), 40 * i + seed, np.uint8), f"swap-{seed}-{i}"))
            for i in range(4)
        )

    terrain = terrain_from_function(
        lambda x, z: np.zeros((len(z), len(x))), 17, 16.0, (-8.0, -8.0), layers=layers(0)
    )
    terrain.blend_map = ImageData(np.full((4, 4, 4), 128, np.uint8), "blend")
    terrain.detail_distance = 0.0  # every chunk far: drawn with the layers' mean colours
    view = frames(terrain_world(terrain, (0.0, 6.0, 10.0)))
    for seed in range(1, 6):
        terrain.layers = layers(seed)
        view.render()
    held = {image.source for image in view.renderer.pass_named("terrain").held_images()}
    assert held and held <= {f"swap-{seed}-{i}" for seed in (4, 5) for i in range(4)}
