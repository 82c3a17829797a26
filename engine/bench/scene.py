"""``scene``: the built-in bench scene, the headless App every rendering benchmark measures
in, and the frame stats of a plain run."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from engine.app import App
from engine.assets import shapes
from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.bench.core import SEED
from engine.components import Camera, DirectionalLight, MeshRenderer, PointLight, Transform
from engine.math.matrices import quat_from_axis_angle, quat_from_yaw_pitch, quat_multiply
from engine.resources import ActiveCamera
from engine.stats import FrameStats
from engine.systems.base import System
from engine.world import World

SCENE_OBJECTS = 320
SCENE_EXTENT = 60.0  # objects are spread over a square of this side, centred on the origin


def _model(mesh: MeshData, color: tuple[float, float, float], **material: float) -> Model:
    return Model([ModelPart(mesh, Material(base_color=(*color, 1.0), **material))], "bench")


def _tree() -> Model:
    """Two parts (trunk, crown) so the scene also has multi-part models."""
    trunk = ModelPart(shapes.cylinder(0.25, 0.18, 2.0), Material(base_color=(0.4, 0.28, 0.16, 1)))
    crown = ModelPart(
        shapes.cylinder(1.2, 0.0, 2.6, segments=12),
        Material(base_color=(0.18, 0.45, 0.2, 1)),
        shapes.transform_matrix(translate=(0.0, 1.5, 0.0)),
    )
    return Model([trunk, crown], "bench-tree")


def build_bench_scene(app: App) -> int:
    """Ground, SCENE_OBJECTS instanced objects of four models, a sun, two lamps and a camera.

    Returns the camera entity (already active). Placement is seeded, so every run is the same.
    """
    world = app.world
    rng = np.random.default_rng(SEED)
    ground = _model(shapes.plane(SCENE_EXTENT * 2, SCENE_EXTENT * 2), (0.35, 0.5, 0.25))
    world.create_entity(Transform(), MeshRenderer(ground, cast_shadows=False))
    models = [  # (model, height of its origin above the ground at scale 1)
        (_tree(), 0.0),
        (_model(shapes.icosphere(0.6, 1), (0.5, 0.5, 0.52)), 0.2),
        (_model(shapes.box(1.0, 1.0, 1.0), (0.7, 0.5, 0.3), reflectivity=0.3), 0.5),
        (_model(shapes.uv_sphere(0.5), (0.8, 0.2, 0.2), reflectivity=0.6, shine_damper=20.0), 0.5),
    ]
    xz = rng.uniform(-SCENE_EXTENT / 2, SCENE_EXTENT / 2, (SCENE_OBJECTS, 2))
    for index, (x, z) in enumerate(xz):
        model, lift = models[index % len(models)]
        turn = quat_from_axis_angle((0.0, 1.0, 0.0), float(rng.uniform(0.0, 360.0)))
        scale = float(rng.uniform(0.7, 1.4))
        transform = Transform(position=(x, lift * scale, z), rotation=turn, scale=scale)
        world.create_entity(transform, MeshRenderer(model))
    world.create_entity(DirectionalLight())
    world.create_entity(Transform(position=(-8.0, 2.0, 5.0)), PointLight(intensity=3.0))
    world.create_entity(
        Transform(position=(10.0, 2.0, -6.0)), PointLight(color=(0.5, 0.7, 1.0), intensity=3.0)
    )
    camera = world.create_entity(
        Transform(position=(0.0, 14.0, 38.0), rotation=quat_from_yaw_pitch(0.0, -22.0)),
        Camera(far=300.0),
    )
    app.set_camera(camera)
    return camera


class Dolly(System):
    """Walks the active camera forward and turns it, so view-dependent work (shadow boxes,
    culling, reflections) is measured as a player sees it, not only for a still camera."""

    stage = "camera"
    SPEED = 2.0  # metres per second
    TURN = 12.0  # degrees per second

    def update(self, world: World, dt: float) -> None:
        camera = world.resource(ActiveCamera).entity
        if camera is None:
            return
        t = world.component(camera, Transform)
        turn = quat_from_axis_angle((0.0, 1.0, 0.0), self.TURN * dt)
        t.rotation = quat_multiply(turn, t.rotation)
        forward = -t.world_matrix[:3, 2]
        t.position = t.position + forward * self.SPEED * dt


def scene_app(size: tuple[int, int], build: Callable[[App], object] | None, moving: bool) -> App:
    """A headless App with the scene built (``build``, or the built-in scene when None, the
    ``--scene`` default), and the camera walking when ``moving``."""
    return built_scene_app(size, build, moving)[0]


def built_scene_app(
    size: tuple[int, int], build: Callable[[App], object] | None, moving: bool
) -> tuple[App, object]:
    """:func:`scene_app`, and what ``build`` returned (a preset's facts about its scene)."""
    app = App(size=size, headless=True)
    try:
        built = (build or build_bench_scene)(app)
    except BaseException:
        app.close()
        raise
    if moving:
        app.add_system(Dolly())
    return app, built


SETTLE_FRAMES = 60  # at most, for the auto render scale to find its step before measuring
SETTLED_AFTER = 12  # frames without a move that count as settled


def settle_render_scale(app: App) -> None:
    """With the auto render scale on a CPU rasteriser, run frames until the scale has held
    for SETTLED_AFTER frames (at most SETTLE_FRAMES), so a benchmark measures the scale a
    player sees after the first second or two, not the controller's way down to it."""
    if app.quality.render_scale != "auto" or not app.software:
        return
    held, last = 0, app.render_scale
    for _ in range(SETTLE_FRAMES):
        app.run(1)
        held = held + 1 if app.render_scale == last else 0
        last = app.render_scale
        if held >= SETTLED_AFTER:
            return


def run_scene(
    size: tuple[int, int],
    frames: int,
    warmup: int,
    passes: bool,
    build: Callable[[App], object] | None = None,
    moving: bool = False,
    screenshot: Path | None = None,
) -> dict:
    """Warm up (shader compiles, uploads), then measure ``frames`` frames; the stats summary,
    with what the builder said of its scene when it returned a dict (a preset's vertex
    count). ``screenshot``: where to write the last measured frame, as the player saw it."""
    app, built = built_scene_app(size, build, moving)
    try:
        app.renderer.profile = passes
        app.run(warmup)
        settle_render_scale(app)
        app.stats = FrameStats()
        app.run(frames)
        if screenshot is not None:
            app.screenshot(screenshot)
        summary = app.stats.summary(app.size)
        if isinstance(built, dict):
            summary.update(built)
        return summary
    finally:
        app.close()


def scene_rows(summary: dict) -> list[tuple[str, str]]:
    """The summary as (metric, value) rows for the printed table."""
    rows = [
        ("frame_ms median", f"{summary['frame_ms']['median']:.2f}"),
        ("frame_ms p95", f"{summary['frame_ms']['p95']:.2f}"),
        ("fps", f"{summary['fps']:.1f}"),
        ("render_scale median", f"{summary['render_scale']['median']:.3f}"),
        ("render_scale last", f"{summary['render_scale']['last']:.3f}"),
        ("cpu_ms median", f"{summary['cpu_ms']['median']:.2f}"),
        ("draw_calls", str(summary["draw_calls"])),
        ("triangles", str(summary["triangles"])),
        ("vertices", str(summary.get("vertices", 0))),
    ]
    rows += _preset_rows(summary)
    rows += [(f"system {name} ms", f"{ms:.3f}") for name, ms in summary["systems_ms"].items()]
    rows += [(f"pass {name} ms", f"{ms:.3f}") for name, ms in summary.get("passes_ms", {}).items()]
    return rows


def _preset_rows(summary: dict) -> list[tuple[str, str]]:
    """What a preset adds: its scene's size and, for the forest, the naive reference."""
    rows = []
    if "preset" in summary:
        rows.append(("preset", str(summary["preset"])))
    if "entities" in summary:
        rows.append(("trees", str(summary["entities"])))
    if "tree_vertices" in summary:
        rows.append(("vertices a tree", ", ".join(map(str, summary["tree_vertices"]))))
    for key, name in (
        ("entity_vertices", "entity vertices"),
        ("terrain_vertices", "terrain vertices"),
        ("particles", "live particles"),
    ):
        if key in summary:
            rows.append((name, str(summary[key])))
    naive = summary.get("naive")
    if naive is not None:
        rows += [
            ("naive frame_ms median", f"{naive['frame_ms']['median']:.2f}"),
            ("naive frame_ms p95", f"{naive['frame_ms']['p95']:.2f}"),
            ("naive fps", f"{naive['fps']:.1f}"),
            ("naive draw_calls", str(naive["draw_calls"])),
            ("naive triangles", str(naive["triangles"])),
            ("speedup (naive / engine)", f"{summary['speedup']:.2f}"),
            ("paired cost ms (engine - naive)", f"{summary['comparison']['paired_cost_ms']:.2f}"),
        ]
        rows += [
            (f"naive pass {name} ms", f"{ms:.3f}")
            for name, ms in naive.get("passes_ms", {}).items()
        ]
    return rows
