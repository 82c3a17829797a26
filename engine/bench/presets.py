"""What the benchmark presets (``python -m engine.bench scene --preset NAME``) share: a camera
on a fixed path parametrised by the simulated time, so two runs (headless frames advance the
clock by one fixed step each) see the same frames and compare; a stats label; the vertex
count; and the forest's A/B against the naive reference (:func:`run_forest`: every visible
tree at full detail, :func:`full_detail`, in interleaved blocks of the same run).

The scenes themselves are the demo's (``game.presets``, named in
:data:`engine.bench.core.PRESETS`): they are built from its land and models, and the
framework never imports its demo.

The entity vertex count a table prints is counted from the scene itself
(:func:`entity_vertices`): each MeshRenderer's model's parts' vertices, summed over entities.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator
from dataclasses import replace
from functools import partial

from engine.app import App
from engine.assets.mesh import Model
from engine.bench.core import PRESETS, scene_builder
from engine.components import Camera, Emitter, GuiNode, MeshRenderer, TextLabel, Transform
from engine.gui.layout import Place
from engine.gui.style import TextStyle
from engine.math.matrices import quat_from_yaw_pitch
from engine.quality import QualitySettings
from engine.resources import Clock
from engine.stats import FrameStats
from engine.systems.base import System
from engine.world import World

# The camera's path: a pose (position, yaw, pitch in degrees) at a simulated time in seconds.
CameraPath = Callable[[float], tuple[tuple[float, float, float], float, float]]

LABEL_EVERY_S = 0.5
FOREST_BLOCK = 4  # measured frames a variant per block, after one unmeasured
DEFAULT_ENTITIES = 1000


# ---------------------------------------------------------------------------------------------
# What both presets share: the camera on a path, the vertex count.


class PathCamera(System):
    """Puts the active camera where ``path`` says at the clock's time: the same frames every
    run, however long each takes."""

    stage = "camera"

    def __init__(self, path: CameraPath) -> None:
        self.path = path

    def update(self, world: World, dt: float) -> None:
        from engine.resources import ActiveCamera

        camera = world.resource(ActiveCamera).entity
        if camera is None:
            return
        position, yaw, pitch = self.path(world.resource(Clock).time)
        t = world.component(camera, Transform)
        t.position = position
        t.rotation = quat_from_yaw_pitch(yaw, pitch)


def facing(dx: float, dz: float) -> float:
    """The yaw (degrees) that looks along (dx, dz): yaw 0 looks down -Z."""
    return math.degrees(math.atan2(-dx, -dz))


def add_path_camera(app: App, path: CameraPath, camera: Camera) -> int:
    """A camera entity placed on ``path`` at time 0, made active, and the PathCamera."""
    position, yaw, pitch = path(0.0)
    entity = app.world.create_entity(
        Transform(position=position, rotation=quat_from_yaw_pitch(yaw, pitch)), camera
    )
    app.set_camera(entity)
    app.add_system(PathCamera(path))
    return entity


def model_vertices(model: Model) -> int:
    """Vertices of a model at full detail: its parts' meshes' positions."""
    return sum(len(part.mesh.positions) for part in model.parts)


def entity_vertices(world: World) -> int:
    """Vertices of every visible MeshRenderer's model at full detail, summed over entities
    (what "the scene draws N entity vertices" means: instances counted, not models)."""
    return sum(model_vertices(r.model) for _, r in world.get_component(MeshRenderer) if r.visible)


def live_particles(world: World) -> int:
    return sum(e.state.count for _, e in world.get_component(Emitter))


class StatsLabel(System):
    """GUI text that says the frame rate, rewritten every LABEL_EVERY_S like a game's
    readout (so the bench measures text being laid out again, not only drawn)."""

    def __init__(self, app: App, entity: int) -> None:
        self.app, self.entity, self.since = app, entity, LABEL_EVERY_S

    def update(self, world: World, dt: float) -> None:
        self.since += dt
        if self.since < LABEL_EVERY_S:
            return
        self.since = 0.0
        stats = self.app.stats
        if not stats.frame_ms:
            return
        ms = stats.frame_ms[-1]
        fps = 1000.0 / ms if ms > 0 else 0.0
        label = world.component(self.entity, TextLabel)
        label.text = (
            f"Natura  {fps:.1f} fps  {ms:.1f} ms\n"
            f"{stats.draw_calls} draws  {stats.triangles} triangles"
        )


def add_stats_label(app: App, style: TextStyle | None = None) -> int:
    """A stats label at the top left, in ``style`` (the default text's when None), kept up
    to date by a StatsLabel."""
    label = TextLabel("Natura", size_px=15.0, style=style or TextStyle())
    entity = app.world.create_entity(GuiNode(Place(12, 12, 360, 44)), label)
    app.add_system(StatsLabel(app, entity))
    return entity


def simulate_seconds(app: App, seconds: float) -> None:
    """Run the fixed steps of ``seconds`` without rendering (fires reach their size)."""
    for _ in range(round(seconds / app.fixed.step)):
        app.scheduler.step(app.world, app.fixed.step)


@contextlib.contextmanager
def full_detail(world: World) -> Iterator[None]:
    """The naive reference's drawing: every visible instance at full detail, in the main
    view, the reflections and every shadow cascade (today's path without level of detail),
    through the world's QualitySettings (an infinite LOD distance also keeps stand-ins out
    of the shadow maps).

    Whatever level of detail the engine gains must be switched off here too, or the
    forest's ratio stops meaning "against drawing everything at full detail"."""
    held = world.try_resource(QualitySettings) or QualitySettings()
    world.set_resource(replace(held, lod_distance=math.inf, impostor_distance=math.inf))
    try:
        yield
    finally:
        world.set_resource(held)


def _block(app: App, stats: FrameStats, frames: int, naive: bool) -> None:
    """One unmeasured frame (the switch's: shadow maps redrawn with this side's casters),
    then ``frames`` measured into ``stats``."""
    with full_detail(app.world) if naive else contextlib.nullcontext():
        app.renderer.pass_named("shadow").invalidate()
        app.stats = FrameStats()
        app.run(1)
        app.stats = stats
        app.run(frames)


def run_forest(
    size: tuple[int, int],
    entities: int,
    frames: int,
    warmup: int,
    passes: bool,
    render_scale: float | str | None = None,
) -> dict:
    """The forest with the engine's level of detail and, in the same App, the naive
    reference: ``frames`` measured frames each, in blocks of FOREST_BLOCK ordered ABBA so a
    drifting host speed touches both alike. The engine side's stats summary, its vertex
    count, and the naive side's frame times, draws and triangles with the ratio. Both sides
    draw at one render scale: ``render_scale``, or where the engine side's auto scale
    settled (then held, so the naive side's frames do not move it)."""
    from engine.bench.core import ab_summary
    from engine.bench.scene import settle_render_scale

    app = App(size=size, headless=True)
    try:
        built = preset_builder("forest", entities)(app)
        if render_scale is not None:
            app.quality.render_scale = render_scale
        app.renderer.profile = passes
        app.run(max(warmup, 1))
        settle_render_scale(app)
        app.quality.render_scale = app.render_scale
        for naive in (False, True):
            with full_detail(app.world) if naive else contextlib.nullcontext():
                app.run(max(warmup, 1))  # both sides' meshes uploaded, programs compiled
        stats = {False: FrameStats(), True: FrameStats()}
        done, block = 0, 0
        while done < frames:
            count = min(FOREST_BLOCK, frames - done)
            for naive in (False, True) if block % 2 == 0 else (True, False):
                _block(app, stats[naive], count, naive)
            done, block = done + count, block + 1
        summary = stats[False].summary(app.size)
        naive = stats[True].summary(app.size)
        times = {True: stats[False].frame_ms, False: stats[True].frame_ms}
        comparison = ab_summary(times, "engine", "naive")
        summary.update(built)
        summary["naive"] = {
            key: naive[key]
            for key in ("frame_ms", "fps", "cpu_ms", "draw_calls", "triangles", "passes_ms")
            if key in naive
        }
        summary["comparison"] = comparison
        engine_ms, naive_ms = summary["frame_ms"]["median"], naive["frame_ms"]["median"]
        summary["speedup"] = naive_ms / engine_ms if engine_ms > 0 else float("nan")
        return summary
    finally:
        app.close()


def preset_builder(name: str, entities: int | None = None) -> Callable[[App], object]:
    """The function(app) that builds preset ``name``, for any subcommand's ``build``."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; expected one of {tuple(PRESETS)}")
    build = scene_builder(PRESETS[name])
    if name == "forest":
        return partial(build, entities=entities or DEFAULT_ENTITIES)
    return build
