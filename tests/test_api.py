"""The scripting API as a new user meets it (#21): names that do what they say, help() that
answers, every built-in system importable from ``engine``, and timing that is written down."""

import importlib
import inspect
import pkgutil
import pydoc

import pytest

import engine
import engine as ng
import game
from engine.resources import Clock
from engine.systems.base import FRAME_STAGES, SIMULATION_STAGES
from engine.testing import make_world, tick


def _packages(root):
    yield root
    for info in pkgutil.walk_packages(root.__path__, root.__name__ + "."):
        if info.ispkg:
            yield importlib.import_module(info.name)


@pytest.mark.parametrize("root", [engine, game], ids=lambda m: m.__name__)
def test_no_package_attribute_shadows_one_of_its_modules(root):
    """``import engine.terrain.scattering`` must give the module: a function of the same
    name in the package's ``__init__`` would hide it (``scatter`` and ``stitch`` did)."""
    shadowed = []
    for package in _packages(root):
        for info in pkgutil.iter_modules(package.__path__):
            value = package.__dict__.get(info.name)
            if value is not None and not inspect.ismodule(value):
                shadowed.append(f"{package.__name__}.{info.name}")
    assert not shadowed


def test_the_terrain_modules_import_as_modules():
    import engine.terrain.scattering as scattering
    import engine.terrain.stitching as stitching

    assert inspect.ismodule(scattering) and inspect.ismodule(stitching)
    assert engine.terrain.scatter is scattering.scatter


def test_every_built_in_system_is_exported_from_engine():
    from engine.systems.base import ExtractionSystem, System

    found = set()
    for module in [*_modules("engine.systems"), importlib.import_module("engine.particles")]:
        for value in vars(module).values():
            if (
                inspect.isclass(value)
                and issubclass(value, (System, ExtractionSystem))
                and value not in (System, ExtractionSystem)
                and value.__module__.startswith(("engine.systems", "engine.particles"))
            ):
                found.add(value)
    assert len(found) >= 15
    missing = [cls.__name__ for cls in found if getattr(ng, cls.__name__, None) is not cls]
    assert not missing
    assert all(name in ng.__all__ for name in ("DayNightSystem", "ShadowSystem", "ViewSystem"))


def _modules(package_name):
    package = importlib.import_module(package_name)
    for info in pkgutil.iter_modules(package.__path__):
        yield importlib.import_module(f"{package_name}.{info.name}")
    import engine.particles.flicker

    yield engine.particles.flicker


def test_help_on_a_system_lists_every_stage():
    for stages, cls in ((SIMULATION_STAGES, ng.System), (FRAME_STAGES, ng.ExtractionSystem)):
        text = pydoc.render_doc(cls)
        assert all(f'"{stage}"' in text for stage in stages), cls


def test_help_on_a_stage_explains_stages_not_str():
    text = pydoc.render_doc(ng.System.stage)
    assert "SIMULATION_STAGES" in text and "FRAME_STAGES" in text
    assert str.__doc__.splitlines()[0] not in text
    for stage in (*SIMULATION_STAGES, *FRAME_STAGES):
        assert f'"{stage}"' in pydoc.render_doc(ng.Stage)

    class Late(ng.System):
        stage = "transform"

    assert "'transform'" in pydoc.render_doc(Late.stage)
    assert Late().stage == "transform" and type(Late().stage) is str
    assert Late.stage == "transform"


def test_a_system_can_be_given_its_own_stage():
    system = ng.System()
    system.stage = "particle"
    assert system.stage == "particle" and ng.System().stage == "game"


def test_clock_time_inside_update_is_the_start_of_the_step():
    seen = []

    class Note(ng.System):
        def update(self, world, dt):
            seen.append(world.resource(Clock).time)

    world = make_world()
    tick(world, Note(), dt=0.5, steps=3)
    assert seen == [0.0, 0.5, 1.0]
    assert world.resource(Clock).time == 1.5
    doc = inspect.getdoc(Clock)
    assert "start" in doc and "0.0" in doc
