"""What a long run keeps, without GL: frame timings in fixed rings, the GUI's text layouts
only while a label shows them, batches only for the parts they draw (see tests/test_soak.py
for the GPU side)."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.mesh import Material, ModelPart
from engine.components import MeshRenderer, Skeleton, Transform
from engine.components.gui import TextBox, TextLabel
from engine.gui import Place
from engine.stats import HISTORY, FrameStats, Series
from engine.testing import extract, make_world, tick
from tests.gui_harness import FONT, Gui
from tests.helpers import bar_model


def test_a_series_keeps_its_last_values_in_order_and_counts_them_all():
    series = Series(capacity=4)
    series.extend([1.0, 2.0, 3.0])
    assert list(series) == [1.0, 2.0, 3.0] and len(series) == 3 and series[-1] == 3.0
    series.extend([4.0, 5.0, 6.0])
    assert list(series) == [3.0, 4.0, 5.0, 6.0] and series.total == 6
    assert series[0] == 3.0 and series[-2:] == [5.0, 6.0]
    assert series.since(4) == [5.0, 6.0] and series.since(0) == [3.0, 4.0, 5.0, 6.0]
    assert float(np.median(series)) == 4.5


def test_a_series_refuses_no_room():
    with pytest.raises(ValueError, match="at least one"):
        Series(capacity=0)


def test_frame_stats_keep_the_last_history_frames_however_many_ran():
    stats = FrameStats()
    for _ in range(HISTORY + 500):
        stats.frame_ms.append(2.0)
        stats.systems_ms["BatchSystem"].append(2.0)
    stats.frame_ms.append(4.0)
    assert stats.frames == HISTORY + 501 and len(stats.frame_ms) == HISTORY
    assert len(stats.systems_ms["BatchSystem"]) == HISTORY
    assert stats.frame_ms.since(HISTORY + 500) == [4.0]
    assert stats.summary((64, 64))["frame_ms"]["median"] == 2.0


def test_the_gui_forgets_a_text_layout_two_frames_after_its_label_stops_showing_it():
    gui = Gui()
    label = gui.node(Place(0, 0, 200, 20), TextLabel("first", font=FONT))
    gui.frame()
    drawer = gui.render.drawer
    shown = drawer.layout(FONT, "first", 16.0)
    gui.frame()
    assert drawer.layout(FONT, "first", 16.0) is shown  # kept while shown
    for frame in range(3):
        gui.world.component(label, TextLabel).text = f"frame {frame}"
        gui.frame()
    assert drawer.layout(FONT, "first", 16.0) is not shown  # dropped, laid out anew
    assert drawer.layout(FONT, "frame 2", 16.0) is drawer.layout(FONT, "frame 2", 16.0)


def test_a_skinned_batch_follows_a_new_part_under_the_same_model_id():
    """What a dropped model's id, reused by a new model, looks like to the SkinnedSystem:
    the same key, another mesh. The batch must draw (and hold) the new one."""
    world = make_world()
    model = bar_model()
    world.create_entity(
        Transform(position=(0, 0, -8)), MeshRenderer(model), Skeleton(model.skeleton)
    )
    old = extract(world).skinned[0]
    model.parts[0] = ModelPart(bar_model().parts[0].mesh, Material())
    (batch,) = extract(world).skinned
    assert batch.mesh is model.parts[0].mesh and batch is not old
    assert batch.palettes is not None and batch.matrices.shape == (1, 4, 4)


def test_the_gui_forgets_the_scroll_of_a_deleted_text_box():
    gui = Gui()
    box = gui.node(Place(10, 10, 40, 30), TextBox(text="a long line of text", font=FONT))
    gui.frame()
    assert box in gui.state.scroll
    gui.world.delete_entity(box)
    gui.frame()
    assert box not in gui.state.scroll


def test_views_of_a_rising_tide_are_forgotten_with_their_merged_draws():
    """A water level whose height changes every frame asks for a new reflection view each
    frame; views (and the BatchSystem's merged draws for them) unused for
    STALE_VIEW_FRAMES go."""
    from engine.components import Camera, DirectionalLight, WaterSurface
    from engine.extraction import default_extraction
    from engine.frame.builder import STALE_VIEW_FRAMES
    from engine.resources import ActiveCamera
    from engine.systems.batches import BatchSystem
    from engine.systems.transform import TransformSystem
    from tests.gl_scene import add_boxes

    world = make_world((640, 480))
    crate = add_boxes(world, 1)
    for i in range(300):  # a field of crates wider than the reflection sees
        world.create_entity(
            Transform(position=(i % 20 * 4.0 - 40, 0.5, 20 - i // 20 * 4.0)), MeshRenderer(crate)
        )
    camera = world.create_entity(Transform(position=(0, 3, 12)), Camera())
    world.resource(ActiveCamera).entity = camera
    world.create_entity(DirectionalLight(direction=(-0.4, -1.0, -0.3)))
    water = world.create_entity(Transform(), WaterSurface(size=30.0))
    tick(world, TransformSystem())
    schedule = default_extraction()
    render = schedule.get(BatchSystem)
    levels = []
    for frame in range(1, 2 * STALE_VIEW_FRAMES + 1):
        world.component(water, WaterSurface).height = -0.01 * frame
        extract(world, schedule)
        levels.append(len(render._mergers))  # its merged draws, one merger a view
    assert max(levels) > 20  # each height's reflection left its merged draws behind...
    assert levels[-1] <= levels[STALE_VIEW_FRAMES] <= STALE_VIEW_FRAMES + 10  # ...for a while
    assert len(schedule.view_ids) <= 4 * (STALE_VIEW_FRAMES + 2)


def test_soak_flags_off_its_cycles_are_usage_errors(capsys):
    from engine.bench.__main__ import main
    from engine.cli import run_cli

    for args in (["soak", "--warmup", "150"], ["soak", "--frames", "1000", "--warmup", "1000"]):
        assert run_cli(main, "bench", args) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("bench: error: argument --warmup") and "\n" not in err
