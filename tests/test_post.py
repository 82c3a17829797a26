"""The post stage's settings and the grading table, without GL: validation, what the post
section of a frame says for each knob, and the look through the day."""

from __future__ import annotations

import math

import pytest

from engine.frame.post import PostSettings
from engine.quality import QualitySettings
from engine.resources import TimeOfDay
from engine.sky.grading import GRADES, grade_at
from engine.systems.post import PostSystem
from engine.testing import extract, make_world


@pytest.mark.parametrize(
    "knob",
    [
        {"exposure": 0.0},
        {"exposure": math.nan},
        {"bloom_strength": -0.1},
        {"bloom_strength": 5.0},
        {"bloom_threshold": 1.5},
        {"contrast": 0.0},
        {"blur": -1.0},
        {"blur": 100.0},
        {"blur": "wide"},
        {"bloom": 1},
        {"tone_mapping": "yes"},
        {"color_grading": None},
    ],
)
def test_a_post_knob_out_of_range_is_refused_by_name(knob):
    name = next(iter(knob))
    with pytest.raises(ValueError, match=name):
        QualitySettings(**knob)


def test_a_post_knob_set_later_is_checked_by_validate():
    settings = QualitySettings()
    settings.bloom_strength = -1.0
    with pytest.raises(ValueError, match="bloom_strength"):
        settings.validate()


def test_the_defaults_switch_every_effect_off():
    post = PostSettings.of(QualitySettings(), 12.0)
    assert not post.active and not post.colour
    assert post == PostSettings(bloom_threshold=post.bloom_threshold)


@pytest.mark.parametrize(
    ("knob", "colour"),
    [
        ({"bloom": True}, True),
        ({"tone_mapping": True}, True),
        ({"color_grading": True}, True),
        ({"contrast": 1.2}, True),
        ({"blur": 4.0}, False),
    ],
)
def test_each_knob_switches_its_effect_on(knob, colour):
    post = PostSettings.of(QualitySettings(**knob), 12.0)
    assert post.active and post.colour is colour


def test_the_grading_table_is_blended_between_its_hours_and_wraps():
    hour, tint, saturation, _ = GRADES[0]
    assert grade_at(hour).tint == pytest.approx(tint)
    assert grade_at(hour + 24.0).saturation == pytest.approx(saturation)
    between = grade_at((GRADES[3][0] + GRADES[4][0]) / 2)
    assert between.saturation == pytest.approx((GRADES[3][2] + GRADES[4][2]) / 2)
    late = grade_at(23.0)  # between the last row and midnight
    assert min(GRADES[-1][1][2], tint[2]) <= late.tint[2] <= max(GRADES[-1][1][2], tint[2])
    assert grade_at(18.0).tint[0] > grade_at(12.0).tint[0]  # sunset warmer than noon
    assert grade_at(0.0).tint[2] > grade_at(0.0).tint[0]  # night bluer


def test_the_post_system_follows_the_settings_and_the_hour():
    world = make_world()
    assert not extract(world, [PostSystem()]).post.active  # no settings: the defaults
    world.set_resource(QualitySettings(color_grading=True))
    noon = extract(world, [PostSystem()]).post.grade
    assert noon == grade_at(12.0)  # no TimeOfDay: graded as at noon
    world.set_resource(TimeOfDay(hours=18.0))
    assert extract(world, [PostSystem()]).post.grade == grade_at(18.0)
