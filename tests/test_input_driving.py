"""A real App, headless, driven through engine.testing's input helpers: the same event queue
the window feeds. W walks the demo's hiker; a quick click (press and release between two
frames) presses the demo's Shadows button; events wait for a frame that runs a step."""

from __future__ import annotations

import pytest

from engine.app import App
from engine.components import Animator, CharacterController, Transform
from engine.gui.state import GuiState
from engine.resources import Input
from engine.systems.base import System
from engine.systems.shadow import ShadowSettings
from engine.testing import click, hold_key, move_mouse, release_key, run_frames, tap_key
from game.interface import add_interface
from game.scene import Population, build_scene
from tests.conftest import require_gl

pytestmark = pytest.mark.gl

SMALL = Population(pines=8, broadleaves=4, rocks=2, bushes=2, ferns=4, variants=1)


@pytest.fixture(scope="module")
def demo():
    require_gl()
    app = App(size=(320, 200), headless=True, strict=True)
    build_scene(app, seed=0, terrain_size=65, population=SMALL)
    ui = add_interface(app, seed=0, terrain_size=65, population=SMALL, help_seconds=0)
    run_frames(app, 2)
    yield app, ui
    app.close()


def test_holding_w_walks_the_hiker_and_letting_go_stops_it(demo):
    app, _ = demo
    follows = [s for s in app.scheduler.systems if type(s).__name__ == "TerrainFollowSystem"]
    assert len(follows) == 1  # the App's own: the demo adds none of its own
    ((player, _),) = app.world.get_components(CharacterController, Animator)
    start = app.world.component(player, Transform).position.copy()
    hold_key(app, "w")
    run_frames(app, 20)
    assert app.world.component(player, Animator).current.name == "walk"
    walked = app.world.component(player, Transform).position.copy()
    assert ((walked - start) ** 2).sum() ** 0.5 > 0.2
    release_key(app, "w")
    run_frames(app, 2)
    assert "w" not in app.input.keys_down


def test_a_quick_click_on_the_shadows_button_switches_shadows(demo):
    app, ui = demo
    settings = app.world.try_resource(ShadowSettings)
    before = settings is None or settings.enabled
    x, y = app.world.resource(GuiState).rect(ui.widgets.buttons["shadows"]).centre
    click(app, x, y)  # both edges queued before the frame, as xdotool gives them
    run_frames(app)
    assert app.world.resource(ShadowSettings).enabled is not before
    click(app, x, y)
    run_frames(app)
    assert app.world.resource(ShadowSettings).enabled is before


class _Watch(System):
    """Records the key edges each fixed step sees."""

    def __init__(self) -> None:
        self.seen: list[set[str]] = []

    def update(self, world, dt: float) -> None:
        self.seen.append(set(world.resource(Input).keys_pressed))


def test_events_wait_for_a_frame_that_runs_a_step_and_each_step_sees_an_edge_once(demo):
    app, _ = demo
    watch = app.add_system(_Watch())
    try:
        tap_key(app, "k")
        move_mouse(app, 10, 20)
        app.frame(0.0)  # too short for a step: the events stay queued
        assert len(app.events) and watch.seen == [] and app.input.mouse_x != 10
        app.frame(3 * app.fixed.step)  # three steps: the first sees the tap, once
        assert watch.seen == [{"k"}, set(), set()]
        assert (app.input.mouse_x, app.input.mouse_y) == (10, 20)
    finally:
        app.remove_system(watch)
