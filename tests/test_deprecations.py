"""Names renamed or moved this release still work for one more, each warning once."""

import subprocess
import sys
import warnings
from pathlib import Path

import pytest

import engine
from engine import deprecation
from engine.data_dirs import SHADER_DIR
from engine.extraction import ExtractionSchedule
from engine.simulation import SimulationSchedule
from engine.systems.base import FRAME_STAGES, ExtractionSystem
from engine.systems.batches import BatchSystem
from engine.systems.flicker import FlickerSystem
from engine.systems.terrain_follow import TerrainFollowSystem

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _fresh_warnings(monkeypatch):
    monkeypatch.setattr(deprecation, "_warned", set())


def _old(get):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        first, second = get(), get()
    assert first is second
    deprecated = [w for w in caught if issubclass(w.category, DeprecationWarning)]
    assert len(deprecated) == 1, [str(w.message) for w in caught]  # once, not every use
    return first, str(deprecated[0].message)


@pytest.mark.parametrize(
    ("get", "new", "says"),
    [
        (lambda: engine.RenderSystem, BatchSystem, "engine.systems.batches.BatchSystem"),
        (lambda: __import__("engine.systems.render").systems.render.RenderSystem, BatchSystem, ""),
        (
            lambda: __import__("engine.systems.terrain").systems.terrain.TerrainFollowSystem,
            TerrainFollowSystem,
            "terrain_follow",
        ),
        (
            lambda: __import__("engine.particles.flicker").particles.flicker.FlickerSystem,
            FlickerSystem,
            "engine.systems.flicker",
        ),
        (lambda: __import__("engine.paths").paths.SHADER_DIR, SHADER_DIR, "engine.data_dirs"),
    ],
)
def test_an_old_name_is_the_new_object_and_warns_once(get, new, says):
    found, message = _old(get)
    assert found is new
    assert says in message and "deprecated" in message


def test_an_unknown_name_is_still_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'Nope'"):
        _ = engine.Nope
    with pytest.raises(AttributeError, match="no attribute 'Nope'"):
        _ = __import__("engine.systems.render").systems.render.Nope


def test_the_old_scheduler_works_and_warns():
    from engine.simulation import Scheduler

    with pytest.warns(DeprecationWarning, match="SimulationSchedule"):
        scheduler = Scheduler()
    assert isinstance(scheduler, SimulationSchedule)


class _OldParticleDraws(ExtractionSystem):
    stage = "particles"

    def extract(self, world, frame):
        pass


def test_the_old_particles_stage_is_taken_as_particle_draws():
    schedule, old = ExtractionSchedule([]), _OldParticleDraws()
    with pytest.warns(DeprecationWarning, match="particle_draws"):
        schedule.add(old)
    late = schedule.add(type("Late", (ExtractionSystem,), {"stage": "water"})())
    early = schedule.add(type("Early", (ExtractionSystem,), {"stage": "sky"})())
    assert schedule.systems == [early, old, late]  # between the sky and the water
    assert "particles" not in FRAME_STAGES and "particle_draws" in FRAME_STAGES


def test_python_m_engine_view_still_runs_the_viewer():
    result = subprocess.run(
        [sys.executable, "-m", "engine.view", "--help"],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
        env={"PYTHONPATH": str(ROOT), "PATH": ""},
    )
    assert result.returncode == 0, result.stderr
    assert "usage: python -m engine.viewer" in result.stdout
    assert "engine.viewer" in result.stderr
