"""engine.bench: its JSON shapes, an honest naive baseline, one-line errors, and a ``ticks``
that loads no GL."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from engine.bench.__main__ import main
from engine.bench.ticks import (
    TICK_BENCHMARKS,
    NaiveTransformWorld,
    TransformData,
    engine_transform_world,
    run_ticks,
    tick_benchmarks,
)
from engine.cli import run_cli
from engine.components import Transform

ROOT = Path(__file__).resolve().parents[1]


def bench(*args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "engine.bench", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=ROOT, env=env)


def test_ticks_writes_one_row_per_system_and_count(tmp_path):
    out = tmp_path / "ticks.json"
    result = bench("ticks", "--counts", "200,300", "--repeats", "2", "--json", str(out))
    assert result.returncode == 0, result.stderr
    rows = json.loads(out.read_text())
    assert [(r["system"], r["entities"]) for r in rows if r["system"] == "transform"] == [
        ("transform", 200),
        ("transform", 300),
    ]
    assert len(rows) == 2 * len(tick_benchmarks())
    for row in rows:
        assert {"system", "entities", "ms", "naive_ms"} <= row.keys()
        assert row["ms"] > 0 and row["naive_ms"] > 0
    assert "transform" in result.stdout


def test_naive_baseline_computes_the_same_matrices():
    data = TransformData.random(50)
    world, scheduler = engine_transform_world(data)
    naive = NaiveTransformWorld(data)
    try:
        for _ in range(2):
            scheduler.step(world, 0.1)
            naive.tick(0.1)
        fast = np.array([t.world_matrix for _, t in sorted(world.get_component(Transform))])
        slow = np.array([naive.matrices[e] for e in sorted(naive.matrices)])
    finally:
        world.close()
        naive.close()
    np.testing.assert_allclose(fast, slow, atol=1e-4)
    assert not np.allclose(fast[:, :3, 3], data.position)  # they did move


def test_registered_tick_benchmarks_get_rows(monkeypatch):
    monkeypatch.setitem(TICK_BENCHMARKS, "fake", lambda count, repeats: (1.0, 3.0))
    rows = run_ticks([10], 1)
    fake = [r for r in rows if r["system"] == "fake"]
    assert fake == [
        {"system": "fake", "entities": 10, "ms": 1.0, "naive_ms": 3.0, "repeats": 1,
         "naive_repeats": 1}
    ]  # fmt: skip


@pytest.mark.gl
def test_scene_writes_summary_with_passes(tmp_path, gl_context):
    out = tmp_path / "scene.json"
    args = ["scene", "--size", "64x64", "--frames", "2", "--warmup", "1", "--passes"]
    result = bench(*args, "--json", str(out))
    assert result.returncode == 0, result.stderr
    summary = json.loads(out.read_text())
    assert summary["frames"] == 2 and summary["size"] == [64, 64]
    assert summary["draw_calls"] > 0 and summary["triangles"] > 0
    assert summary["frame_ms"]["median"] > 0 and summary["errors"] == []
    assert "main" in summary["passes_ms"]
    assert "TransformSystem" in summary["systems_ms"]
    assert "pass main ms" in result.stdout


@pytest.mark.gl
def test_scene_flag_benches_the_demo(tmp_path, gl_context):
    out = tmp_path / "demo.json"
    args = ["scene", "--scene", "game.scene:build_scene", "--size", "64x64", "--frames", "1"]
    result = bench(*args, "--warmup", "0", "--json", str(out))
    assert result.returncode == 0, result.stderr
    assert json.loads(out.read_text())["draw_calls"] > 10  # the forest, not the bench scene


@pytest.mark.gl
def test_crowd_compares_walking_and_still_characters(tmp_path, gl_context):
    out = tmp_path / "crowd.json"
    args = ["crowd", "--characters", "3", "--pairs", "2", "--size", "64x64"]
    result = bench(*args, "--json", str(out))
    assert result.returncode == 0, result.stderr
    row = json.loads(out.read_text())
    assert row["characters"] == 3 and row["frame_ms"]["walking"] > 0
    assert row["frame_ms"]["still"] > 0 and "walking" in result.stdout
    unanimated = tmp_path / "box.obj"
    unanimated.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    result = bench("crowd", "--model", str(unanimated), "--size", "32x32")
    assert result.returncode == 1 and "skeleton and animations" in result.stderr


@pytest.mark.gl
def test_particles_compares_frames_with_and_without_them(tmp_path, gl_context):
    out = tmp_path / "particles.json"
    result = bench(
        "particles", "--count", "500", "--pairs", "2", "--size", "64x64", "--json", str(out)
    )
    assert result.returncode == 0, result.stderr
    row = json.loads(out.read_text())
    assert 300 < row["particles"] < 700 and row["frame_ms"]["with"] > 0
    assert row["frame_ms"]["without"] > 0 and "particles" in result.stdout


def assert_one_line_error(stderr: str) -> None:
    assert "Traceback" not in stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bench: error: "), stderr


def test_bad_subcommand_in_a_subprocess_is_one_line():
    result = bench("bogus")
    assert result.returncode == 2
    assert_one_line_error(result.stderr)


def test_an_unknown_pass_is_a_usage_error_naming_the_passes():
    from engine.bench.passes import pass_names

    result = bench("pass", "bogus")
    assert result.returncode == 2
    assert_one_line_error(result.stderr)
    assert "'bogus'" in result.stderr
    assert all(repr(name) in result.stderr for name in pass_names())


GL_MODULES = ("moderngl", "pyglet", "glcontext", "engine.app", "engine.render")

NO_GL_SCRIPT = f"""
import sys
GL = {GL_MODULES!r}

def loaded():
    return sorted(m for m in sys.modules if any(m == g or m.startswith(g + ".") for g in GL))

import engine.bench.ticks
assert not loaded(), ("import engine.bench.ticks", loaded())
from engine.bench.__main__ import main
assert main(["ticks", "--counts", "10", "--repeats", "1"]) == 0
assert not loaded(), ("bench ticks", loaded())
"""


def test_ticks_loads_no_gl():
    """``ticks`` must run where no OpenGL does: a fresh interpreter, so nothing is loaded yet."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-c", NO_GL_SCRIPT]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=ROOT, env=env)
    assert result.returncode == 0, result.stderr
    assert "transform" in result.stdout


@pytest.mark.parametrize(
    "args",
    [
        ["scene", "--size", "12x"],
        ["scene", "--frames", "-1"],
        ["ticks", "--counts", "10,x"],
        ["ticks", "--bogus"],
        ["scene", "--scene", "game.scene"],
        ["scene", "--scene", "game.scene:missing"],
        ["pass", "bogus"],
        ["pass", "sky", "--pairs", "0"],
        [],
    ],
)
def test_bad_input_is_one_line_and_nonzero(args, capsys):
    assert run_cli(main, "bench", args) == 2
    assert_one_line_error(capsys.readouterr().err)


@pytest.mark.gl
def test_shadows_compares_settings_in_one_run(tmp_path, gl_context):
    out = tmp_path / "shadows.json"
    result = bench("shadows", "--size", "64x64", "--blocks", "1", "--json", str(out))
    assert result.returncode == 0, result.stderr
    summary = json.loads(out.read_text())
    assert set(summary["frame_ms"]) == {"off", "default", "one_cascade", "naive"}
    assert summary["frames_per_variant"] == 3
    for name, cost in summary["cost_ms"].items():
        assert cost == pytest.approx(summary["frame_ms"][name] - summary["frame_ms"]["off"])
    settings = {"default", "one_cascade", "naive"}
    assert set(summary["paired_cost_ms"]) == set(summary["cpu_cost_ms"]) == settings
    assert all(ms > 0 for ms in summary["cpu_ms"].values())
    shares = summary["share_of_naive"]
    naive = summary["paired_cost_ms"]["naive"]
    for name, cost in summary["paired_cost_ms"].items():
        assert (
            shares[name] == pytest.approx(cost / naive) if naive > 0 else math.isnan(shares[name])
        )
    assert "one_cascade" in result.stdout and "of naive" in result.stdout


@pytest.mark.gl
def test_pass_cost_alternates_frames_with_and_without_the_pass(tmp_path, gl_context):
    from engine.bench.passes import PASS_WARMUP, run_pass_cost
    from engine.bench.scene import build_bench_scene

    drawn = []

    def build(app):
        build_bench_scene(app)
        terrain = app.renderer.pass_named("terrain")
        real = terrain.draw
        terrain.draw = lambda *args: drawn.append(1) or real(*args)

    result = run_pass_cost((64, 64), "terrain", 3, build)
    assert len(drawn) == PASS_WARMUP + 3  # once a pair, besides the warm-up frames
    assert result["pairs"] == 3
    assert result["cost_ms"] == pytest.approx(
        result["frame_ms"]["with"] - result["frame_ms"]["without"]
    )
    out = tmp_path / "pass.json"
    run = bench("pass", "sky", "--size", "64x64", "--pairs", "2", "--json", str(out))
    assert run.returncode == 0, run.stderr
    assert json.loads(out.read_text())["pass"] == "sky" and "pair differences" in run.stdout


def test_the_naive_reference_maps_every_caster_in_one_box():
    from engine.assets.shapes import box
    from engine.bench.shadows import WholeScenePlanner
    from engine.components.terrain import Terrain
    from engine.frame.queue import Batch, CameraView
    from engine.systems.shadow import ShadowSettings

    def caster(centre, radius):
        made = Batch(box(1, 1, 1), None, np.zeros(1, np.int64), np.eye(4))
        made.centre, made.radius = np.array(centre, np.float32), radius
        return made

    near, far_away = caster((0.0, 1.0, 0.0), 1.0), caster((150.0, 2.0, -90.0), 3.0)
    ground = caster((5.0, 0.0, 5.0), 2.0)
    ground.casts_shadows = False
    land = Terrain(np.full((3, 3), 4.0), size=100.0, origin=(-200.0, 20.0))
    camera = CameraView(np.eye(4), np.eye(4), np.zeros(3), 0.1, 500.0)
    settings = ShadowSettings(map_size=512, distance=50.0)
    planner = WholeScenePlanner([land])
    frame = planner.plan(camera, np.array([0.3, -1.0, 0.2]), [near, far_away, ground], settings)
    (cascade,) = frame.cascades
    assert cascade.casters == [near, far_away] and frame.map_size == 512
    assert frame.vertex_distance == math.inf  # everything receives per pixel
    m = cascade.view_projection.astype(np.float64)
    corners = [(-200.0, 4.0, 20.0), (-100.0, 4.0, 120.0)]
    for centre, radius in [(b.centre, b.radius) for b in (near, far_away)] + [
        (c, 0) for c in corners
    ]:
        clip = m[:3, :3] @ np.asarray(centre) + m[:3, 3]
        reach = radius * np.linalg.norm(m[:3, :3], axis=1)
        assert np.all(np.abs(clip) + reach <= 1.0 + 1e-6)  # the whole scene in the box
    assert planner.plan(camera, np.array([0.0, 1.0, 0.0]), [near], settings) is None


def test_naive_animation_baseline_computes_the_same_palettes():
    from engine.bench.animation_ticks import JOINTS, NaiveCrowd, engine_crowd

    world, scheduler, members = engine_crowd(12)
    naive = NaiveCrowd(12)
    try:
        for _ in range(3):
            scheduler.step(world, 0.05)
            naive.tick(0.05)
    finally:
        world.close()
    fast = np.array([m.palette for m in members])
    slow = np.array(naive.palettes)
    assert fast.shape == (12, JOINTS, 4, 4)
    np.testing.assert_allclose(fast, slow, atol=1e-9)
    assert not np.allclose(fast[0], fast[1])  # the crowd is not in step


def test_particle_benchmark_holds_the_live_count_on_both_sides():
    from engine.bench.particle_ticks import NaiveParticles, engine_particles

    world, scheduler, emitter = engine_particles(2000)
    naive = NaiveParticles(2000)
    try:
        for _ in range(30):
            scheduler.step(world, 1 / 60)
            naive.tick(1 / 60)
    finally:
        world.close()
    assert 1600 < emitter.count < 2400 and 1600 < len(naive.particles) < 2400
    ages = emitter.state.alive("age")
    assert ages.max() > 2.0 and np.mean([p.age for p in naive.particles]) > 0.5  # lived, died


@pytest.mark.gl
def test_thesis_preset_holds_the_seeds_scene(tmp_path, gl_context):
    out = tmp_path / "thesis.json"
    args = ["scene", "--preset", "thesis", "--size", "64x64", "--frames", "1", "--warmup", "0"]
    result = bench(*args, "--passes", "--json", str(out))
    assert result.returncode == 0, result.stderr
    summary = json.loads(out.read_text())
    assert summary["preset"] == "thesis" and summary["errors"] == []
    assert summary["entity_vertices"] >= 40_000
    assert summary["terrain_vertices"] == 129 * 129
    assert summary["particles"] >= 200
    for key in ("frame_ms", "fps", "cpu_ms", "draw_calls", "triangles", "systems_ms"):
        assert key in summary
    assert {"shadow", "water_reflection", "main", "particles", "gui"} <= summary["passes_ms"].keys()
    assert "PathCamera" in summary["systems_ms"]
    assert "entity vertices" in result.stdout


@pytest.mark.gl
def test_forest_preset_measures_the_naive_reference_in_the_same_run(tmp_path, gl_context):
    out = tmp_path / "forest.json"
    args = ["scene", "--preset", "forest", "--entities", "50", "--size", "64x64"]
    result = bench(*args, "--frames", "1", "--warmup", "0", "--json", str(out))
    assert result.returncode == 0, result.stderr
    summary = json.loads(out.read_text())
    assert summary["preset"] == "forest" and summary["entities"] == 50
    assert summary["frames"] == 1 and summary["errors"] == []
    assert all(350 <= v <= 450 for v in summary["tree_vertices"])  # "about 400 vertices"
    assert summary["entity_vertices"] >= 50 * min(summary["tree_vertices"])
    naive = summary["naive"]
    assert naive["frame_ms"]["median"] > 0 and naive["triangles"] > 0
    assert summary["speedup"] > 0
    assert set(summary["comparison"]["frame_ms"]) == {"engine", "naive"}
    assert "speedup (naive / engine)" in result.stdout


def test_full_detail_switches_every_level_of_detail_off_and_back():
    from engine.bench.presets import full_detail, model_vertices
    from engine.frame.detail import DetailSettings
    from engine.frame.queue import Batch
    from engine.quality import QualitySettings
    from engine.render.passes import entities, shadow
    from engine.testing import make_world
    from game.presets import FOREST_TREE_VERTICES, forest_tree

    assert model_vertices(forest_tree(0)) == FOREST_TREE_VERTICES
    part = forest_tree(0).parts[1]
    assert part.lod_mesh is not None  # the crown has a stand-in: the comparison means something
    rows = np.zeros(1, np.int64)
    batch = Batch(part.mesh, part.material, rows, part.matrix, lod_mesh=part.lod_mesh)
    far = QualitySettings().lod_distance + 1.0
    marked = Batch(part.mesh, part.material, rows, part.matrix, lod_mesh=part.lod_mesh, far=True)
    world = make_world()

    def detail() -> DetailSettings:
        return DetailSettings.of(world.try_resource(QualitySettings) or QualitySettings())

    assert entities.lod_mesh_for(batch, far, detail()) is part.lod_mesh
    assert entities.lod_mesh_for(marked, 0.0, detail()) is part.lod_mesh  # split off
    assert shadow.caster_mesh(batch, 1, detail().stand_ins) is part.lod_mesh
    with full_detail(world):
        assert entities.lod_mesh_for(batch, far, detail()) is part.mesh
        assert entities.lod_mesh_for(marked, 0.0, detail()) is part.mesh
        assert shadow.caster_mesh(batch, 1, detail().stand_ins) is part.mesh
    assert entities.lod_mesh_for(batch, far, detail()) is part.lod_mesh
    assert shadow.caster_mesh(batch, 1, detail().stand_ins) is part.lod_mesh


def test_preset_flags_are_usage_errors_where_they_do_not_fit(capsys):
    for args in (
        ["scene", "--preset", "thesis", "--entities", "5"],
        ["scene", "--preset", "forest", "--moving"],
        ["scene", "--preset", "forest", "--scene", "game.scene:build_scene"],
        ["scene", "--preset", "nope"],
    ):
        assert run_cli(main, "bench", args) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("bench: error:") and "\n" not in err


@pytest.mark.gl
def test_startup_times_the_demo_to_its_first_frame(tmp_path, gl_context):
    out = tmp_path / "startup.json"
    result = bench("startup", "--runs", "1", "--no-ursina", "--json", str(out))
    assert result.returncode == 0, result.stderr
    row = json.loads(out.read_text())
    assert row["ours"]["median_s"] > 0 and len(row["ours"]["runs_s"]) == 1
    assert row["ursina"] is None and "ours" in result.stdout


USER_BENCH = """
import numpy as np

from engine.bench.ticks import register_tick_benchmark, time_systems
from engine.components import Transform
from engine.systems.base import System
from engine.testing import make_world


class Sink(System):
    def update(self, world, dt):
        store = world.transforms
        store.position[store.alive, 1] -= dt


@register_tick_benchmark("sink", counts=(20,))
def bench_sink(count, repeats):
    world = make_world()
    try:
        world.create_entities(count, positions=np.zeros((count, 3)))
        return time_systems(world, Sink(), repeats)
    finally:
        world.close()
"""


def test_ticks_runs_a_users_module_beside_or_instead_of_the_engines(tmp_path, capsys):
    from engine.bench.__main__ import main
    from engine.bench.ticks import TICK_MODULES

    module = tmp_path / "my_bench.py"
    module.write_text(USER_BENCH)
    out = tmp_path / "ticks.json"
    try:
        args = ["ticks", "--module", str(module), "--only-module", "--repeats", "1"]
        assert main([*args, "--json", str(out)]) == 0
        rows = json.loads(out.read_text())
        assert [(r["system"], r["entities"], r["naive_ms"]) for r in rows] == [("sink", 20, None)]
        assert rows[0]["ms"] > 0
        assert "sink" in capsys.readouterr().out
        args = ["ticks", "--module", str(module), "--counts", "10", "--repeats", "1"]
        assert main([*args, "--json", str(out)]) == 0  # loaded again: it replaces its own row
        systems = [r["system"] for r in json.loads(out.read_text())]
        assert systems.count("sink") == 1 and "transform" in systems
    finally:
        for name in [n for n, source in TICK_MODULES.items() if source == "tick_bench_my_bench"]:
            for table in (TICK_BENCHMARKS, TICK_MODULES):
                table.pop(name, None)


def test_ticks_refuses_a_module_that_cannot_load_or_registers_nothing(tmp_path):
    from engine.bench.__main__ import main
    from engine.cli import UsageError

    empty = tmp_path / "empty_bench.py"
    empty.write_text("x = 1\n")
    clash = tmp_path / "clash_bench.py"
    clash.write_text(
        "from engine.bench.ticks import register_tick_benchmark\n"
        "register_tick_benchmark('transform')(lambda count, repeats: 1.0)\n"
    )
    for args, message in [
        (["--module", str(tmp_path / "missing.py")], "no such file"),
        (["--module", "no_such_module_anywhere"], "cannot import"),
        (["--module", str(empty)], "registers no tick benchmark"),
        (["--module", str(clash)], "registered already"),
        (["--only-module"], "needs a --module"),
    ]:
        with pytest.raises(UsageError, match=message):
            main(["ticks", *args])
