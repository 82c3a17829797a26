"""Render passes are added, found, removed and replaced through the App as systems are:
the bookkeeping without GL, and an added pass drawing on a headless context."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from engine.render.pass_stages import PassStages
from engine.render.passes import default_passes
from engine.render.passes.base import RenderPass
from engine.render.passes.sky import SkyPass


class Marker(RenderPass):
    """Clears a corner of the frame to one colour: what it drew is plain to see."""

    def __init__(self, name: str = "marker", color=(1.0, 0.0, 1.0)) -> None:
        self.name = name
        self.color = color
        self.draws = 0
        self.released = 0

    def draw(self, renderer, queue, target) -> None:
        target.clear(*self.color, 1.0, viewport=(0, 0, 8, 8))
        self.draws += 1

    def release(self) -> None:
        self.released += 1


def _names(passes: PassStages, stage: str) -> list[str]:
    return [p.name for p in passes[stage]]


def test_a_pass_goes_at_the_end_of_its_stage_or_before_the_one_named():
    passes = PassStages(default_passes())
    passes.add(Marker("last"), "scene")
    passes.add(Marker("under_sky"), "scene", before="sky")
    assert _names(passes, "scene")[-3:] == ["under_sky", "sky", "last"]
    assert passes.get("under_sky").name == "under_sky"
    assert isinstance(passes.get(SkyPass), SkyPass)
    assert passes.stage_of("last") == "scene"


def test_mistakes_are_typed_and_named():
    passes = PassStages(default_passes())
    with pytest.raises(ValueError, match=r"no render stage 'scenery'.*pre, scene"):
        passes.add(Marker(), "scenery")
    with pytest.raises(TypeError, match="is not a RenderPass"):
        passes.add(object(), "scene")
    with pytest.raises(ValueError, match="'shadow' is already in stage 'pre'"):
        passes.add(Marker("shadow"), "overlay")
    with pytest.raises(ValueError, match="no pass 'gui' in stage 'scene'"):
        passes.add(Marker(), "scene", before="gui")
    with pytest.raises(KeyError, match="no render pass 'missing' to remove"):
        passes.remove("missing")
    with pytest.raises(KeyError, match="no render pass 'missing' to replace"):
        passes.replace(Marker("missing"))
    assert passes.get("marker") is None  # nothing half-added


def test_remove_and_replace_keep_the_others_in_order():
    passes = PassStages(default_passes())
    before = _names(passes, "scene")
    removed = passes.remove(SkyPass)
    assert isinstance(removed, SkyPass) and _names(passes, "scene") == before[:-1]
    old = passes.replace(Marker("terrain"))
    assert old.name == "terrain" and isinstance(passes.get("terrain"), Marker)
    assert _names(passes, "scene") == before[:-1]
    passes.replace(Marker("flat"), "terrain")
    assert _names(passes, "scene") == ["flat" if n == "terrain" else n for n in before[:-1]]


@pytest.mark.gl
def test_an_added_pass_draws_and_a_removed_one_does_not(ctx, tmp_path):
    from engine.app import App

    marker = Marker()  # made before the App and its context: it holds no GPU object
    app = App(size=(32, 24), headless=True, strict=True)
    try:
        assert app.add_pass(marker, stage="overlay") is marker
        assert app.get_pass("marker") is marker
        app.run(2)
        shot = np.asarray(Image.open(app.screenshot(tmp_path / "with.png")).convert("RGB"))
        assert marker.draws == 2
        assert shot[-8:, :8].tolist() == [[[255, 0, 255]] * 8] * 8  # y up: the bottom rows
        app.replace_pass(Marker(color=(0.0, 1.0, 0.0)))
        assert marker.released == 1
        app.run(1)
        shot = np.asarray(Image.open(app.screenshot(tmp_path / "green.png")).convert("RGB"))
        assert shot[-1, 0].tolist() == [0, 255, 0]
        app.remove_pass("marker")
        app.run(1)
        shot = np.asarray(Image.open(app.screenshot(tmp_path / "without.png")).convert("RGB"))
        assert shot[-1, 0].tolist() != [0, 255, 0]
        assert app.get_pass("marker") is None
        assert app.ctx.error == "GL_NO_ERROR"
    finally:
        app.close()
