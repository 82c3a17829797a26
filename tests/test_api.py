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


def test_every_public_component_is_exported_from_engine():
    import engine.components

    missing = [
        name
        for name in engine.components.__all__
        if name not in ng.__all__ or getattr(ng, name) is not getattr(engine.components, name)
    ]
    assert not missing
    assert ng.FlickerLight.__module__.startswith("engine.")  # a component beside its system


def test_every_public_class_has_a_docstring_of_its_own():
    """help() on a class shows its own docstring, not the base class's or the signature a
    dataclass writes when there is none."""
    bare = []
    for name in ng.__all__:
        value = getattr(ng, name)
        if not inspect.isclass(value):
            continue
        doc = vars(value).get("__doc__")
        if not doc or doc.startswith(f"{value.__name__}("):
            bare.append(name)
    assert not bare


def _modules(package_name):
    package = importlib.import_module(package_name)
    for info in pkgutil.iter_modules(package.__path__):
        yield importlib.import_module(f"{package_name}.{info.name}")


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


def test_clock_time_inside_update_is_the_start_of_the_step_for_every_system_in_it():
    seen = []

    class Note(ng.System):
        def __init__(self, stage):
            self.stage = stage

        def update(self, world, dt):
            seen.append((self.stage, world.resource(Clock).time))

    world = make_world()
    tick(world, [Note("transform"), Note("game")], dt=0.5, steps=3)
    # the first and the last stage of a step read the same time; dt is added after the step
    assert seen == [(stage, t) for t in (0.0, 0.5, 1.0) for stage in ("game", "transform")]
    assert world.resource(Clock).time == 1.5


def test_a_mesh_renderer_wraps_a_mesh_and_refuses_what_it_cannot_draw():
    from engine.assets.shapes import box

    mesh = box(1, 1, 1)
    renderer = ng.MeshRenderer(mesh)
    assert isinstance(renderer.model, ng.Model) and renderer.model.parts[0].mesh is mesh
    model = ng.Model.single(mesh)
    assert ng.MeshRenderer(model).model is model
    with pytest.raises(TypeError, match=r"load it first: ng.load_model\('tree.obj'\)"):
        ng.MeshRenderer("tree.obj")
    with pytest.raises(TypeError, match="MeshRenderer draws a Model, got int"):
        ng.MeshRenderer(3)
    with pytest.raises(ValueError, match="atlas_index"):  # as place_instances(atlas_index=1.5)
        ng.MeshRenderer(model, atlas_index=1.5)
    with pytest.raises(ValueError, match="atlas_index"):  # as create_entities(True) is
        ng.MeshRenderer(model, atlas_index=True)
    with pytest.raises(TypeError, match="atlas_index must be an integer"):
        ng.MeshRenderer(model, atlas_index="2")
    with pytest.raises(ValueError, match="atlas_index"):
        ng.MeshRenderer(model, atlas_index=-1)
    import numpy as np

    assert ng.MeshRenderer(model, atlas_index=np.int64(2)).atlas_index == 2
    assert type(ng.MeshRenderer(model, atlas_index=3.0).atlas_index) is int


def test_a_mesh_renderer_of_a_mesh_is_drawn():
    from engine.assets.shapes import box
    from engine.testing import extract

    world = make_world()
    world.create_entity(ng.Transform(position=(0, 0, -5)), ng.MeshRenderer(box(1, 1, 1)))
    tick(world, ng.TransformSystem())
    assert extract(world).batches[0].instance_count == 1


def test_no_camera_is_one_warning_not_a_silent_fog_coloured_frame(caplog):
    from engine.testing import extract

    world = make_world()
    views = [ng.ViewSystem()]
    with caplog.at_level("WARNING", logger="engine"):
        for _ in range(3):
            extract(world, views)
    warned = [r for r in caplog.records if "no camera is active" in r.getMessage()]
    assert len(warned) == 1 and "app.set_camera" in warned[0].getMessage()
    caplog.clear()
    cam = world.create_entity(ng.Transform(position=(0, 2, 8)), ng.Camera())
    with caplog.at_level("WARNING", logger="engine"):
        extract(world, views)  # the only camera: used, no warning
    assert not caplog.records
    world.resource(ng.ActiveCamera).entity = cam
    world.delete_entity(cam)
    with caplog.at_level("WARNING", logger="engine"):
        extract(world, views)
        extract(world, views)
    lost = [r for r in caplog.records if f"entity {cam}" in r.getMessage()]
    assert len(lost) == 1
