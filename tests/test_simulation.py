import pytest

from engine.resources import Clock
from engine.simulation import FixedStep, SimulationSchedule
from engine.stats import FrameStats
from engine.systems.base import System
from engine.testing import make_world


class Recorder(System):
    def __init__(self, log, stage="game", name=None):
        self.log = log
        self._stage = stage
        self._name = name or stage

    @property
    def stage(self):  # type: ignore[override]
        return self._stage

    @property
    def name(self):
        return self._name

    def update(self, world, dt):
        self.log.append((self._name, dt))


class Broken(System):
    def update(self, world, dt):
        raise RuntimeError("boom")


def test_fixed_step_accumulates_and_caps():
    fixed = FixedStep(step=0.1, max_steps=3)
    assert fixed.advance(0.05) == 0
    assert fixed.advance(0.05) == 1
    assert fixed.advance(0.25) == 2
    assert fixed.advance(10.0) == 3  # capped; the backlog is dropped
    assert fixed.accumulator <= 0.1
    with pytest.raises(ValueError):
        FixedStep(step=0)


def test_systems_run_in_declared_stage_order():
    log = []
    scheduler = SimulationSchedule()
    for stage in ("transform", "camera", "game", "particle"):
        scheduler.add(Recorder(log, stage))
    scheduler.step(make_world(), 0.5)
    assert [name for name, _ in log] == ["game", "camera", "transform", "particle"]
    assert all(dt == 0.5 for _, dt in log)
    with pytest.raises(ValueError, match="unknown stage"):
        scheduler.add(Recorder(log, "nowhere"))


def test_clock_advances_by_dt():
    world = make_world()
    scheduler = SimulationSchedule()
    scheduler.step(world, 0.25)
    scheduler.step(world, 0.25)
    assert world.resource(Clock).time == pytest.approx(0.5)


def test_failing_system_is_reported_once_and_others_keep_running():
    log, stats = [], FrameStats()
    scheduler = SimulationSchedule()
    scheduler.add(Broken())
    scheduler.add(Recorder(log, "transform"))
    world = make_world()
    for _ in range(3):
        scheduler.step(world, 0.1, stats, catch=True)
    assert len(log) == 3
    assert stats.errors == ["Broken: RuntimeError: boom"]
    with pytest.raises(RuntimeError):
        scheduler.step(world, 0.1)
