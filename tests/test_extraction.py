"""The frame's extraction: each system on a fake world (no GL) writes its own sections and
only them (View, Render, Terrain, Sky, Shadow, Water); the schedule runs them in FRAME_STAGES
order, times each under its name, removes and replaces them, and reports a failing one once
while discarding what it wrote; the FrameBuilder refuses a second writer or an unknown
section and keeps view ids stable. The last tests (GL, headless) run these in an App."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from engine.assets.cubemap import CubeMapData
from engine.assets.mesh import Model
from engine.assets.shapes import box
from engine.components import (
    Camera,
    DirectionalLight,
    MeshRenderer,
    PointLight,
    Sky,
    Terrain,
    Transform,
    WaterSurface,
)
from engine.extraction import ExtractionSchedule, default_extraction
from engine.frame.builder import FrameBuilder
from engine.frame.queue import RenderQueue
from engine.frame.terrain import TerrainDraws
from engine.math.matrices import quat_from_yaw_pitch, view_from_world
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Environment
from engine.stats import FrameStats
from engine.systems.base import FRAME_STAGES, ExtractionSystem, System
from engine.systems.batches import BatchSystem
from engine.systems.grass import GrassSystem
from engine.systems.gui import GuiRenderSystem, GuiSystem
from engine.systems.particle_draws import ParticleRenderSystem
from engine.systems.post import PostSystem
from engine.systems.previews import PreviewSystem
from engine.systems.shadow import ShadowPlanner, ShadowSettings, ShadowSystem
from engine.systems.skinned import SkinnedSystem
from engine.systems.sky import SkySystem
from engine.systems.terrain import TerrainChunkCache, TerrainSystem
from engine.systems.transform import TransformSystem
from engine.systems.view import ViewSystem
from engine.systems.water import WaterSystem
from engine.testing import extract, make_world, tick
from tests.conftest import require_gl
from tests.helpers import row_of_trees

DEFAULT = [
    "GuiSystem", "ViewSystem", "PostSystem", "BatchSystem", "SkinnedSystem", "TerrainSystem",
    "GrassSystem", "SkySystem", "ParticleRenderSystem", "ShadowSystem", "WaterSystem",
    "GuiRenderSystem", "PreviewSystem",
]  # fmt: skip
CRATE = Model.single(box(1.0, 1.0, 1.0))


def _camera(world, position=(0.0, 3.0, 0.0), pitch=-15.0) -> int:
    rotation = quat_from_yaw_pitch(0.0, pitch)
    cam = world.create_entity(Transform(position=position, rotation=rotation), Camera(far=300.0))
    world.resource(ActiveCamera).entity = cam
    return cam


def _world(crates=(), sun=None, **camera):
    """A camera at (0, 3, 0) looking down -Z (15 degrees down), crates, and a sun if given."""
    world = make_world((1280, 720))
    for position in crates:
        world.create_entity(Transform(position=position), MeshRenderer(CRATE))
    if sun is not None:
        world.create_entity(DirectionalLight(direction=sun))
    _camera(world, **camera)
    tick(world, TransformSystem())
    return world


def _sunny(sun=(-0.3, -1.0, -0.2)):
    """Two crates ahead (one batch) and one far behind the camera (another), and a sun."""
    return _world(crates=[(0.0, 0.5, -8.0), (4.0, 0.5, -12.0), (0.0, 0.5, 70.0)], sun=sun)


def _same(a, b) -> bool:
    """Deep equality through numpy arrays, lists and dataclasses (a Batch by its fields)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a), np.asarray(b))
    if dataclasses.is_dataclass(a) and type(a) is type(b):
        return all(_same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(map(_same, a, b))
    return a == b


def _changed(queue: RenderQueue, before: RenderQueue | None = None) -> set[str]:
    """The sections of ``queue`` that differ from ``before`` (by default, an empty queue)."""
    before = RenderQueue() if before is None else before
    fields = dataclasses.fields(RenderQueue)
    return {f.name for f in fields if not _same(getattr(queue, f.name), getattr(before, f.name))}


def _names(schedule) -> list[str]:
    return [s.name for s in schedule.systems]


def _system(name: str, stage: str, extract) -> ExtractionSystem:
    """A frame system of a class of its own, ``name``, whose extract is ``extract(frame)``."""
    return type(
        name, (ExtractionSystem,), {"stage": stage, "extract": lambda s, w, f: extract(f)}
    )()


def _recorder(stage: str, log: list, name: str | None = None) -> ExtractionSystem:
    """A frame system in ``stage`` that notes its name (``At_<stage>``) in ``log``."""
    name = name or f"At_{stage}"
    return _system(name, stage, lambda frame: log.append(name))


class CountingPlanner(ShadowPlanner):
    """The engine's planner, noting each plan's arguments and answer."""

    def __init__(self) -> None:
        super().__init__()
        self.plans: list[tuple[tuple, object]] = []

    def plan(self, *args, **kwargs):
        self.plans.append((args, super().plan(*args, **kwargs)))
        return self.plans[-1][1]


# each system writes its own section


def test_view_system_writes_the_active_cameras_view_the_lights_and_the_fog():
    world = make_world((1280, 720))
    _camera(world, position=(9.0, 9.0, 9.0))  # the first camera, but not the active one
    cam = _camera(world, position=(1.0, 2.0, 3.0))
    world.create_entity(DirectionalLight(direction=(0, -2, 0), color=(1, 0.5, 0.25), intensity=2))
    world.create_entity(Transform(position=(5.0, 0.0, 0.0)), PointLight())
    fog = {"fog_density": 0.05, "fog_gradient": 2.5, "ambient": 0.4}
    world.set_resource(Environment((0.1, 0.2, 0.3), **fog))
    tick(world, TransformSystem())
    queue = extract(world, [ViewSystem()])
    np.testing.assert_allclose(queue.camera.position, (1.0, 2.0, 3.0))
    matrix = world.component(cam, Transform).world_matrix
    np.testing.assert_allclose(queue.camera.view, view_from_world(matrix), atol=1e-6)
    assert queue.camera.far == 300.0
    np.testing.assert_allclose(queue.lights.sun_direction, (0.0, -1.0, 0.0))
    np.testing.assert_allclose(queue.lights.sun_color, (2.0, 1.0, 0.5))
    np.testing.assert_allclose(queue.lights.point_positions, [[5.0, 0.0, 0.0]])
    assert queue.lights.ambient == pytest.approx(0.4)
    assert (queue.fog_color, queue.fog_density, queue.fog_gradient) == ((0.1, 0.2, 0.3), 0.05, 2.5)
    assert _changed(queue) == {"camera", "lights", "fog_color", "fog_density", "fog_gradient"}


def test_render_system_writes_batches_in_view_nearest_first_and_keeps_every_batch():
    crates = [(0.0, 3.0, -30.0), (0.0, 3.0, -10.0), (0.0, 3.0, -20.0), (0.0, 3.0, 50.0)]
    world = _world(crates=crates, pitch=0.0)
    view, render = ViewSystem(), BatchSystem(cell_size=4.0)  # one batch per crate
    before = extract(world, [view])
    queue = extract(world, [view, render])
    [drawn] = queue.batches  # the three in view, merged into one draw...
    assert [round(float(z)) for z in drawn.matrices[:, 2, 3]] == [-10, -20, -30]  # nearest first
    assert queue.culled_batches == 1  # the one behind the camera
    assert len(render._batches) == 4 and len(queue.live_batch_ids) == 5  # ...and the merged one
    assert drawn.id in queue.live_batch_ids
    assert _changed(queue, before) == {"batches", "culled_batches", "live_batch_ids"}


def test_batches_stay_built_through_entities_that_draw_nothing_and_follow_a_new_transform():
    """A one-shot sound (a Transform and no MeshRenderer) made and deleted keeps every batch
    and its instances; a drawn entity given a new Transform is drawn where that one is."""
    crates = [(0.0, 3.0, -30.0), (0.0, 3.0, -10.0)]
    world = _world(crates=crates, pitch=0.0)
    view, render = ViewSystem(), BatchSystem(cell_size=4.0)
    extract(world, [view, render])
    built = {key: (batch, batch.version) for key, batch in render._batches.items()}
    sound = world.create_entity(Transform(position=(0.0, 1.0, -5.0)))
    tick(world, TransformSystem())
    extract(world, [view, render])
    world.delete_entity(sound)
    extract(world, [view, render])
    assert {k: (b, b.version) for k, b in render._batches.items()} == built
    (crate, _) = next(iter(world.get_components(MeshRenderer, Transform)))
    world.add_component(crate, Transform(position=(0.0, 3.0, -12.0)))
    tick(world, TransformSystem())
    queue = extract(world, [view, render])
    drawn = sorted(round(float(z)) for b in queue.batches for z in b.matrices[:, 2, 3])
    assert -12 in drawn and drawn != [-30, -10]
    world.remove_component(crate, Transform)  # no Transform, not drawn: the batch goes
    queue = extract(world, [view, render])
    assert -12 not in [round(float(z)) for b in queue.batches for z in b.matrices[:, 2, 3]]


def test_terrain_system_writes_chunks_in_view_from_a_cache_of_its_own():
    world = _world()
    world.create_entity(Terrain(np.zeros((65, 65)), size=64.0, origin=(-32, -32), chunk_cells=16))
    view, terrain = ViewSystem(), TerrainSystem()
    before = extract(world, [view])
    draws = extract(world, [view, terrain]).terrain
    assert draws.chunks and draws.culled > 0  # half the terrain is behind the camera
    assert len(draws.chunks) + draws.culled == len(terrain.cache.chunks) == 16
    assert draws.distances == sorted(draws.distances)
    assert draws.live == {c.id for c in terrain.cache.chunks}
    assert world.try_resource(TerrainChunkCache) is None
    assert _changed(extract(world, [view, terrain]), before) == {"terrain"}
    assert extract(world, [view, terrain]).terrain.chunks[0] is draws.chunks[0]  # kept
    assert extract(world, [view, TerrainSystem()]).terrain.chunks[0] is not draws.chunks[0]


def test_sky_system_writes_the_sky_components_draw_and_none_without_one():
    night, day = (CubeMapData.from_array(np.zeros((6, 2, 2, 4), np.uint8)) for _ in range(2))
    world = make_world()
    sky = Sky((night, day), weights=(0.25, 0.75), rotation=90.0, sun_direction=(0, 2, 0))
    world.create_entity(sky)
    queue = extract(world, [SkySystem()])
    sky = queue.sky
    assert sky.cubemaps == (night, day) and (sky.first, sky.second) == (1, 0)
    assert sky.blend == pytest.approx(0.25) and sky.rotation == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(sky.to_sun, (0.0, 1.0, 0.0))
    assert _changed(queue) == {"sky"}
    assert extract(make_world(), [SkySystem()]).sky is None


def test_shadow_system_plans_cascades_with_casters_when_the_sun_is_up():
    world = _sunny()
    view, render = ViewSystem(), BatchSystem()
    before = extract(world, [view, render])
    queue = extract(world, [view, render, ShadowSystem()])
    assert len(queue.shadows.cascades) == ShadowSettings().cascades
    casters = [b for cascade in queue.shadows.cascades for b in cascade.casters]
    assert casters and {b.id for b in casters} <= queue.live_batch_ids
    assert "shadows" in _changed(queue, before) <= {"shadows", "live_batch_ids"}


def test_shadow_system_writes_none_when_shadows_are_off_or_the_sun_is_down():
    world = _sunny()
    world.set_resource(ShadowSettings(enabled=False))
    assert extract(world, [ViewSystem(), BatchSystem(), ShadowSystem()]).shadows is None
    night = _sunny(sun=(0.3, 1.0, 0.2))  # light travelling up: the sun is below the horizon
    assert extract(night, [ViewSystem(), BatchSystem(), ShadowSystem()]).shadows is None


def test_shadow_system_uses_the_planner_it_is_given():
    planner = CountingPlanner()
    queue = extract(_sunny(), [ViewSystem(), BatchSystem(), ShadowSystem(planner=planner)])
    [((camera, sun, casters, settings, cull), planned)] = planner.plans
    assert queue.shadows is planned and planned is not None
    assert camera is queue.camera and cull is not None and settings == ShadowSettings()
    np.testing.assert_allclose(sun, queue.lights.sun_direction)
    assert len(queue.batches) == 1 and len(casters) == 2  # every batch, in view or not
    assert {b.id for b in casters} <= queue.live_batch_ids


def _lake():
    """A lake ahead of the camera, a crate and a shore (terrain at y = 1) beyond it."""
    world = _world(crates=[(0.0, 2.0, -30.0)])
    world.create_entity(WaterSurface(size=10.0, height=0.0, centre=(0.0, -15.0)))
    world.create_entity(Terrain(np.ones((17, 17)), size=60.0, origin=(-30, -80), chunk_cells=8))
    return world


def test_water_system_asks_the_builder_for_its_reflection():
    world = _lake()
    alone = extract(world, [ViewSystem(), WaterSystem()])
    [level] = alone.water.levels
    assert level.height == 0.0 and len(level.tiles) == 1
    assert level.reflection.camera.position[1] == pytest.approx(-3.0)
    # No section answered the view: water draws none of its own (it imports neither).
    assert level.reflection.batches == [] and level.reflection.terrain.chunks == []
    assert _changed(alone, extract(world, [ViewSystem()])) == {"water"}
    full = extract(world, [ViewSystem(), BatchSystem(), TerrainSystem(), WaterSystem()])
    reflection = full.water.levels[0].reflection
    assert reflection.terrain.chunks
    # The crate, 30 m off: an impostor in a quarter-size reflection (past a quarter of the
    # impostor distance), a mesh in the main view.
    assert reflection.batches == [] and len(reflection.impostors) == 1
    assert len(full.batches) == 1 and full.impostors == []
    assert reflection.shadows is None and reflection.water is None


# the schedule


def test_systems_run_in_frame_stage_order_whatever_the_add_order():
    log, world = [], make_world()
    schedule = ExtractionSchedule()
    for stage in reversed(FRAME_STAGES):
        schedule.add(_recorder(stage, log))
    schedule.add(_recorder("view", log, "SecondView"))  # after the view added before it
    schedule.run(world)
    after_input = [f"At_{stage}" for stage in FRAME_STAGES[1:]]
    assert log == [after_input[0], "SecondView", *after_input[1:]]
    log.clear()
    schedule.run_input(world)
    assert log == ["At_input"]
    shuffled = [
        GuiRenderSystem(), PreviewSystem(), WaterSystem(), ShadowSystem(),
        ParticleRenderSystem(), SkySystem(), GrassSystem(), TerrainSystem(), SkinnedSystem(),
        BatchSystem(), GuiSystem(),
    ]  # fmt: skip
    assert _names(ExtractionSchedule([*shuffled, ViewSystem(), PostSystem()])) == DEFAULT
    assert _names(default_extraction()) == DEFAULT


def test_an_unknown_stage_or_a_simulation_system_is_refused():
    late = _recorder("transform", [])  # a simulation stage, not a frame stage
    with pytest.raises(ValueError, match="At_transform: unknown stage 'transform'"):
        ExtractionSchedule().add(late)
    schedule = default_extraction()
    with pytest.raises(ValueError, match="unknown stage"):
        schedule.replace(late, "SkySystem")
    assert _names(schedule) == DEFAULT  # nothing changed
    with pytest.raises(TypeError):
        schedule.add(TransformSystem())


def test_systems_are_removed_and_replaced_by_type_or_name():
    world = _sunny()
    schedule = default_extraction()
    assert extract(world, schedule).shadows is not None
    shadow = schedule.get(ShadowSystem)
    assert schedule.remove(ShadowSystem) is shadow and schedule.get("ShadowSystem") is None
    assert extract(world, schedule).shadows is None
    with pytest.raises(KeyError, match="ShadowSystem"):
        schedule.remove(ShadowSystem)
    assert isinstance(schedule.remove("WaterSystem"), WaterSystem)
    with pytest.raises(KeyError, match="WaterSystem"):
        schedule.remove("WaterSystem")
    sky = SkySystem()
    assert schedule.replace(sky) is sky and schedule.get(SkySystem) is sky
    other = schedule.replace(type("OtherTerrain", (TerrainSystem,), {})(), "TerrainSystem")
    assert schedule.get("OtherTerrain") is other and schedule.get("TerrainSystem") is None
    assert _names(schedule) == [
        "GuiSystem", "ViewSystem", "PostSystem", "BatchSystem", "SkinnedSystem", "OtherTerrain",
        "GrassSystem", "SkySystem", "ParticleRenderSystem", "GuiRenderSystem", "PreviewSystem",
    ]  # fmt: skip
    with pytest.raises(KeyError, match="WaterSystem"):
        schedule.replace(WaterSystem())
    with pytest.raises(KeyError, match="Nothing"):
        schedule.replace(SkySystem(), "Nothing")


def test_each_system_is_timed_under_its_own_name():
    stats, world = FrameStats(), _sunny()
    schedule = default_extraction()
    schedule.add(_recorder("gui", []))
    for _ in range(2):
        schedule.run(world, stats)
    assert set(stats.systems_ms) == {*DEFAULT, "At_gui"} - {"GuiSystem"}  # input: run_input
    assert all(len(ms) == 2 and min(ms) >= 0.0 for ms in stats.systems_ms.values())


def _half_done(frame) -> None:
    frame.write(sky="half", terrain="half")  # the terrain is another system's, later
    raise RuntimeError("boom")


def test_a_failing_system_is_reported_once_and_what_it_wrote_is_discarded():
    log, stats, world = [], FrameStats(), _world()
    failing = _system("HalfDone", "batches", _half_done)
    systems = [ViewSystem(), failing, TerrainSystem(), _recorder("gui", log)]
    schedule = ExtractionSchedule(systems)
    for _ in range(3):
        queue = schedule.run(world, stats, catch=True)
        assert queue.sky is None  # the default: its write was dropped
        assert isinstance(queue.terrain, TerrainDraws)  # and it owns nothing the next frame
        np.testing.assert_allclose(queue.camera.position, (0.0, 3.0, 0.0))
    assert stats.errors == ["HalfDone: RuntimeError: boom"]
    assert log == ["At_gui"] * 3  # the frame went on
    with pytest.raises(RuntimeError, match="boom"):
        schedule.run(world)


# the frame builder


def test_a_section_has_one_writer_a_frame_and_unknown_sections_are_refused():
    again = _system("SkyAgain", "water", lambda frame: frame.write(sky=None))
    with pytest.raises(ValueError, match="SkyAgain: section 'sky' is written by SkySystem"):
        ExtractionSchedule([SkySystem(), again]).run(make_world())
    frame = FrameBuilder()
    frame.begin("Mine")
    frame.write(fog_density=0.1)
    frame.write(fog_density=0.2)  # its own writer may change its mind
    frame.commit()
    frame.begin("Theirs")
    with pytest.raises(ValueError, match="Theirs: section 'fog_density' is written by Mine"):
        frame.write(fog_density=0.3)
    assert frame.queue.fog_density == 0.2
    with pytest.raises(ValueError, match="Theirs: the frame has no section 'clouds'"):
        frame.write(clouds=[])
    with pytest.raises(ValueError, match="live_batch_ids"):
        frame.write(live_batch_ids=set())  # grown through keep(), never written


def test_view_ids_are_distinct_per_key_and_stable_across_frames():
    keys, seen, world = [("shadow", 0), ("shadow", 1), ("water", 0), ("water", 9), "x"], [], _lake()
    world.create_entity(DirectionalLight())
    schedule = default_extraction()  # shadows and water take ids of their own first
    schedule.add(_system("AsksIds", "gui", lambda f: seen.append([f.view_id(k) for k in keys])))
    schedule.run(world)
    schedule.run(world)
    first, second = seen
    assert first == second and len(set(first)) == len(first)


# in an App (GL)


@pytest.fixture
def app():
    require_gl()
    from engine.app import App

    made = App(size=(64, 64), headless=True)
    try:
        yield made
    finally:
        made.close()


@pytest.mark.gl
def test_app_adds_each_system_to_its_schedule_and_input_runs_before_the_steps(app):
    log = []
    sim = type("SimRecorder", (System,), {"update": lambda s, w, dt: log.append("sim")})()
    first, last = _recorder("input", log), _recorder("gui", log)
    for system in (last, sim, first):
        assert app.add_system(system) is system
    assert first in app.extraction.systems and last in app.extraction.systems
    assert sim in app.scheduler.systems and sim not in app.extraction.systems
    assert app.get_system("At_gui") is last and app.get_system("SimRecorder") is sim
    app.run(2)
    assert log == ["At_input", "sim", "At_gui"] * 2
    assert app.stats.errors == []


@pytest.mark.gl
def test_app_times_its_frame_systems_and_removes_or_replaces_them(app):
    from engine.bench.scene import build_bench_scene

    build_bench_scene(app)
    app.run(2)
    assert set(DEFAULT) <= set(app.stats.summary(app.size)["systems_ms"])
    assert isinstance(app.remove_system(ShadowSystem), ShadowSystem)
    app.stats = FrameStats()
    app.run(2)
    assert "ShadowSystem" not in app.stats.systems_ms and app.stats.errors == []
    app.add_system(ShadowSystem())
    planner = CountingPlanner()
    replacement = app.replace_system(ShadowSystem(planner=planner))
    assert app.get_system(ShadowSystem) is replacement
    app.run(2)
    assert len(planner.plans) == 2 and planner.plans[-1][1] is not None
    assert app.stats.errors == []


def test_instances_past_the_lod_distance_are_split_off_to_draw_coarse():
    lod = QualitySettings().lod_distance
    # One cell (64 m), so one batch, straddling the distance.
    world = row_of_trees([5.0, 20.0, lod + 10.0, lod + 20.0, lod + 25.0])
    schedule = ExtractionSchedule([ViewSystem(), BatchSystem()])
    first = extract(world, schedule).batches
    assert sorted((b.far, b.instance_count) for b in first) == [(False, 2), (True, 3)]
    again = extract(world, schedule).batches
    assert {b.id for b in again} == {b.id for b in first}  # still camera: nothing new to upload
    assert all(b.fade is None for b in first)  # none near the edge: none cross-fading


def test_an_instance_at_the_lod_distance_is_drawn_at_both_levels_fading():
    lod, impostor = QualitySettings().lod_distance, QualitySettings().impostor_distance
    world = row_of_trees([5.0, lod + 1.0, lod + 20.0])
    batches = extract(world, ExtractionSchedule([ViewSystem(), BatchSystem()])).batches
    drawn = sorted((b.near, b.far, b.fade or (), b.instance_count) for b in batches)
    assert drawn == [
        (False, False, (), 1),  # the near tree's cell, drawn whole
        (False, True, (), 1),
        (False, True, (lod, impostor), 1),
        (True, False, (-math.inf, lod), 1),
    ]
    fading = [b for b in batches if b.fade is not None]
    assert fading[0].matrices.tobytes() == fading[1].matrices.tobytes()  # the same tree


def test_with_no_fade_fraction_every_instance_is_drawn_whole_at_one_level():
    """A reflection asks for no cross-fade: no band, however narrow, draws a tree twice."""
    from engine.batching.detail import detail_levels

    gap = np.linspace(-5.0, 300.0, 4000)
    levels = detail_levels(gap, [60.0, 120.0], 0.0)
    assert not np.any(np.stack([f for _, f, _ in levels]))
    assert np.all(np.stack([s for s, _, _ in levels]).sum(axis=0) == 1)


@pytest.mark.parametrize("fraction", [0.05, 1.0 / 6.0, 0.6])
def test_detail_levels_draw_each_instance_whole_once_or_fading_at_two_neighbours(fraction):
    from engine.batching.detail import detail_levels

    gap = np.linspace(-5.0, 300.0, 4000)
    levels = detail_levels(gap, [60.0, 120.0], fraction)
    solid = np.stack([s for s, _, _ in levels]).astype(int)
    fade = np.stack([f for _, f, _ in levels]).astype(int)
    whole = solid.sum(axis=0) == 1
    assert np.all(whole | (fade.sum(axis=0) >= 2))
    assert not np.any(whole & (fade.sum(axis=0) > 0))
    for level, (_, f, (lower, upper)) in enumerate(levels):
        assert (lower, upper) == ((-math.inf, 60.0, 120.0)[level], (60.0, 120.0, math.inf)[level])
        near_lower = np.abs(gap[f] - lower) <= fraction * abs(lower)
        assert np.all(near_lower | (np.abs(gap[f] - upper) <= fraction * abs(upper)))
