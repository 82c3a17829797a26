"""``App.stop`` ends ``run`` after the frame in progress (a Quit button's on_click), and the
App stays usable."""

from __future__ import annotations

import pytest

import engine as ng

pytestmark = pytest.mark.gl


class StopAt(ng.System):
    """Asks the App to stop in the fixed step of frame ``frame`` (counted from 1)."""

    def __init__(self, app: ng.App, frame: int) -> None:
        self.app, self.frame, self.steps = app, frame, 0

    def update(self, world, dt) -> None:
        self.steps += 1
        if self.steps == self.frame:
            self.app.stop()


def test_stop_ends_run_after_the_frame_in_progress(ctx):
    app = ng.App(size=(32, 24), headless=True, strict=True)
    try:
        app.add_system(StopAt(app, 3))
        app.run(10)
        assert app.frames_done == 3
        app.run(2)  # a later run is not stopped by the last one's request
        assert app.frames_done == 5
    finally:
        app.close()
