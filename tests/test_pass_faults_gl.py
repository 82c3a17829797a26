"""A render pass that raises is reported once, with its traceback, and the frame goes on
without it; App(strict=True) raises instead."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from PIL import Image

from engine.app import App
from tests.gl_scene import app_scene

pytestmark = pytest.mark.gl


def _break(app: App, name: str) -> None:
    def draw(*_args) -> None:
        raise RuntimeError("a broken pass")

    app.renderer.pass_named(name).draw = draw


def test_a_failing_pass_is_reported_once_and_the_frame_goes_on(caplog, tmp_path):
    whole, broken = app_scene(App(size=(128, 96), headless=True)), None
    try:
        whole.run(2)
        full = np.asarray(Image.open(whole.screenshot(tmp_path / "a.png")))
        broken = app_scene(App(size=(128, 96), headless=True))
        _break(broken, "gui")
        with caplog.at_level(logging.ERROR, logger="engine"):
            broken.run(3)
        reports = [r for r in caplog.records if "render pass gui failed" in r.getMessage()]
        assert len(reports) == 1 and reports[0].exc_info is not None
        assert broken.stats.errors == ["pass gui: RuntimeError: a broken pass"]
        shot = np.asarray(Image.open(broken.screenshot(tmp_path / "b.png")))
        np.testing.assert_array_equal(shot[30:], full[30:])  # the scene drew, upscaled
        assert not np.array_equal(shot[:30], full[:30])  # but not the label
        assert broken.ctx.error == "GL_NO_ERROR"
    finally:
        whole.close()
        if broken is not None:
            broken.close()


def test_strict_raises_the_pass_error():
    app = app_scene(App(size=(64, 48), headless=True, strict=True))
    try:
        _break(app, "entities")
        with pytest.raises(RuntimeError, match="a broken pass"):
            app.run(1)
    finally:
        app.close()
