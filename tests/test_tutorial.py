"""The tutorial (docs/tutorial.md): its test of a system of our own, its script run headless,
and its code the script's own, so the page cannot drift from what runs."""

import importlib.util
import re
import sys
from pathlib import Path

import pytest

import engine as ng
from engine.testing import make_world, tick
from tests.conftest import require_gl
from tests.helpers import run_example_headless

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "examples" / "tutorial.py"
PAGE = ROOT / "docs" / "tutorial.md"


def _tutorial():
    spec = importlib.util.spec_from_file_location("tutorial", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("tutorial", module)  # dataclasses look their module up there
    spec.loader.exec_module(sys.modules["tutorial"])
    module = sys.modules["tutorial"]
    return module


# The test the tutorial shows (a system tested on a fake world, no window, no GL):
def test_bobbing_floats_about_its_rest_height():
    tutorial = _tutorial()
    world = make_world()
    buoy = world.create_entity(ng.Transform(position=(1.0, 5.0, 2.0)), tutorial.Bobbing(rest=5.0))
    heights = []
    for _ in range(180):  # three seconds of 1/60 s steps: one period
        tick(world, tutorial.BobbingSystem())
        heights.append(world.component(buoy, ng.Transform).position[1])
    assert max(heights) == pytest.approx(5.3, abs=0.01)
    assert min(heights) == pytest.approx(4.7, abs=0.01)
    assert tuple(world.component(buoy, ng.Transform).position[[0, 2]]) == (1.0, 2.0)


def test_every_code_block_of_the_page_is_in_the_script_or_this_test():
    blocks = re.findall(r"```python\n(.*?)```", PAGE.read_text(), re.S)
    assert len(blocks) >= 4
    sources = SCRIPT.read_text() + Path(__file__).read_text()
    for block in blocks:
        assert block.strip() in sources, block[:200]


@pytest.mark.gl
def test_the_tutorial_scene_renders(tmp_path):
    require_gl()
    run_example_headless(SCRIPT, "--out", tmp_path)
