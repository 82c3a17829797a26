"""QualitySettings reach the queue: each knob the extraction reads, changed on a fake world
(no GL), changes what the frame's queue holds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.components import Camera, Transform
from engine.components.water import WaterSurface
from engine.extraction import ExtractionSchedule
from engine.frame.detail import DetailSettings
from engine.quality import QualitySettings
from engine.resources import ActiveCamera
from engine.systems.batches import BatchSystem
from engine.systems.transform import TransformSystem
from engine.systems.view import ViewSystem
from engine.systems.water import WaterSystem
from engine.testing import extract, make_world, tick
from tests.helpers import row_of_trees

DEFAULTS = QualitySettings()


def _row(depths, quality: QualitySettings | None = None):
    """A camera at the origin looking down -Z at trees with a stand-in at ``depths``, with
    ``quality`` (none: the defaults)."""
    return row_of_trees(depths, quality, far=1000.0)


def _queue(world):
    return extract(world, ExtractionSchedule([ViewSystem(), BatchSystem(cell_size=1000.0)]))


def _counts(queue) -> tuple[int, int, int]:
    """Instances drawn in full, as stand-ins and as impostors."""
    near = sum(b.instance_count for b in queue.batches if not b.far)
    far = sum(b.instance_count for b in queue.batches if b.far)
    return near, far, sum(d.instance_count for d in queue.impostors)


DEPTHS = [10.0, 30.0, 60.0, 75.0, 120.0, 150.0]  # none near a default edge


def test_the_view_writes_the_detail_section_from_the_settings():
    assert _queue(_row(DEPTHS)).detail == DetailSettings()
    quality = QualitySettings(lod_distance=20.0, lod_fade_fraction=0.1, ground_sharpness=0.5)
    detail = _queue(_row(DEPTHS, quality)).detail
    assert detail == DetailSettings(20.0, 0.1, 0.5)
    assert not _queue(_row(DEPTHS, QualitySettings(lod_distance=math.inf))).detail.stand_ins


def test_the_lod_and_impostor_distances_move_instances_between_levels():
    assert _counts(_queue(_row(DEPTHS))) == (2, 2, 2)
    assert _counts(_queue(_row(DEPTHS, QualitySettings(lod_distance=100.0)))) == (4, 0, 2)
    far = QualitySettings(impostor_distance=200.0)
    assert _counts(_queue(_row(DEPTHS, far))) == (2, 4, 0)
    naive = QualitySettings(lod_distance=math.inf, impostor_distance=math.inf)
    assert _counts(_queue(_row(DEPTHS, naive))) == (6, 0, 0)


def test_a_setting_changed_between_frames_changes_the_next_frame():
    world = _row(DEPTHS)
    schedule = ExtractionSchedule([ViewSystem(), BatchSystem(cell_size=1000.0)])
    assert _counts(extract(world, schedule)) == (2, 2, 2)
    world.set_resource(QualitySettings(lod_distance=100.0, impostor_distance=200.0))
    assert _counts(extract(world, schedule)) == (4, 2, 0)


def test_the_fade_fraction_sets_how_wide_the_cross_fade_band_is():
    edge = [DEFAULTS.lod_distance + 2.0]  # inside the default band, outside a narrow one
    fading = [b for b in _queue(_row(edge)).batches if b.fade is not None]
    assert len(fading) == 2  # drawn at both levels
    narrow = _queue(_row(edge, QualitySettings(lod_fade_fraction=0.01))).batches
    assert [b.fade for b in narrow] == [None] and narrow[0].far


@pytest.mark.parametrize(
    ("roomy", "tight", "level"),
    [
        ({}, {"full_detail_budget": 10}, 0),
        ({"full_detail_budget": 20}, {"full_detail_budget": 20, "stand_in_budget": 10}, 1),
    ],
)
def test_the_detail_budgets_bring_the_edges_nearer_in_a_dense_view(roomy, tight, level):
    depths = np.linspace(5.0, 85.0, 60).tolist()  # all within the default impostor distance
    wide = _counts(_queue(_row(depths, QualitySettings(**roomy))))
    narrow = _counts(_queue(_row(depths, QualitySettings(**tight))))
    assert narrow[level] < wide[level]
    assert narrow[:level] == wide[:level]  # the nearer levels as they were


def _lake(quality: QualitySettings | None = None):
    world = make_world()
    if quality is not None:
        world.set_resource(quality)
    camera = world.create_entity(Transform(position=(0.0, 3.0, 0.0)), Camera())
    world.resource(ActiveCamera).entity = camera
    world.create_entity(WaterSurface(size=10.0, height=0.0, centre=(0.0, -15.0)))
    tick(world, TransformSystem())
    return world


def test_water_reflections_off_leaves_the_water_with_no_reflection():
    [level] = extract(_lake(), [ViewSystem(), WaterSystem()]).water.levels
    assert level.reflection is not None
    off = extract(_lake(QualitySettings(water_reflections=False)), [ViewSystem(), WaterSystem()])
    [level] = off.water.levels
    assert level.reflection is None and len(level.tiles) == 1  # the water stays
