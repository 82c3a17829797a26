"""The nature demo's interface without GL: a fake app with the demo's scene, the GUI's input
system and the interface's, clicks and keys through the Input as the window would give them.
The buttons switch shadows, reflections, particles and the hour; the seed box regenerates
the land and its forest (and refuses what is not a seed); F3, H and F1 show and hide; F12
saves a screenshot; a small window keeps only the buttons."""

from __future__ import annotations

import numpy as np
import pytest

from engine.components import CharacterController, MeshRenderer, Transform
from engine.components.gui import GuiButton, GuiNode, PreviewWindow, TextBox, TextLabel
from engine.components.particles import Emitter
from engine.components.terrain import Terrain
from engine.components.water import WaterSurface
from engine.extraction import ExtractionSchedule
from engine.gui.state import GuiState
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Clock, Input, TimeOfDay, Viewport
from engine.stats import FrameStats
from engine.systems.base import ExtractionSystem
from engine.systems.gui import GuiSystem
from engine.systems.shadow import ShadowSettings
from engine.testing import FakeApp, click, mouse_down, mouse_up
from game.interface import Interface, add_interface, parse_seed
from game.player import CameraRig
from game.scene import Population, build_scene

SMALL = Population(pines=12, broadleaves=6, rocks=4, bushes=4, ferns=8, variants=1)
TERRAIN = 65
HELP_SECONDS = 5.0


class Demo:
    """The demo's scene and interface in a fake app (1280x720, frame stats); ``frame`` runs
    the input stage as the App does and ends the frame's Input as a fixed step would."""

    def __init__(self, size=(1280, 720), tmp_path=None) -> None:
        self.app = FakeApp(size)
        self.app.stats = FrameStats()
        self.shots = []
        if tmp_path is not None:
            self.app.screenshot = self._shoot
        self.world = self.app.world
        build_scene(self.app, seed=0, population=SMALL, terrain_size=TERRAIN)
        self.ui = add_interface(
            self.app,
            seed=0,
            terrain_size=TERRAIN,
            population=SMALL,
            help_seconds=HELP_SECONDS,
            out_dir=tmp_path or "out",
        )
        frame_systems = [s for s in self.app.systems if isinstance(s, ExtractionSystem)]
        self.schedule = ExtractionSchedule([GuiSystem(), *frame_systems])
        self.input = self.world.resource(Input)
        self.frame()

    def _shoot(self, path):
        self.shots.append(path)
        return path

    def frame(self, seconds: float = 1.0 / 60.0) -> None:
        self.app.events.apply(self.input)  # what engine.testing's helpers queued
        self.schedule.run_input(self.world)
        self.input.end_frame()
        self.world.resource(Clock).time += seconds

    def rect(self, entity):
        return self.world.resource(GuiState).rect(entity)

    def click(self, entity) -> None:
        click(self.app, *self.rect(entity).centre)  # a quick one, inside one frame
        self.frame()

    def press(self, *keys: str, text: str = "") -> None:
        self.input.keys_pressed.update(keys)
        self.input.text += text
        self.frame()

    def button(self, name: str) -> GuiButton:
        return self.world.component(self.ui.widgets.buttons[name], GuiButton)

    def shown(self, entity: int) -> bool:
        return self.world.component(entity, GuiNode).visible

    def text(self, entity: int) -> str:
        return self.world.component(entity, TextLabel).text


@pytest.fixture
def demo(tmp_path):
    return Demo(tmp_path=tmp_path)


def test_the_interface_is_a_resource_and_its_system_runs_in_the_input_stage(demo):
    assert demo.world.resource(Interface) is demo.ui
    (system,) = [s for s in demo.app.systems if type(s).__name__ == "InterfaceSystem"]
    assert system.stage == "input"
    for name in ("stats_panel", "help_panel", "column", "seed_box", "preview_panel"):
        assert demo.shown(getattr(demo.ui.widgets, name)), name


def test_the_shadows_button_switches_the_shadow_settings(demo):
    assert demo.button("shadows").label == "Shadows: on"
    demo.click(demo.ui.widgets.buttons["shadows"])
    assert demo.world.resource(ShadowSettings).enabled is False
    assert demo.button("shadows").label == "Shadows: off"
    demo.click(demo.ui.widgets.buttons["shadows"])
    assert demo.world.resource(ShadowSettings).enabled is True
    assert demo.button("shadows").label == "Shadows: on"


def test_the_reflections_button_switches_the_quality_setting(demo):
    demo.click(demo.ui.widgets.buttons["reflections"])
    assert demo.world.resource(QualitySettings).water_reflections is False
    assert demo.button("reflections").label == "Reflections: off"
    demo.click(demo.ui.widgets.buttons["reflections"])
    assert demo.world.resource(QualitySettings).water_reflections is True
    assert demo.button("reflections").label.endswith("on")


def test_without_water_the_reflections_button_is_disabled(demo):
    for entity, _ in demo.world.get_component(WaterSurface):
        demo.world.remove_component(entity, WaterSurface)
    demo.frame()
    button = demo.button("reflections")
    assert not button.enabled and button.label == "Reflections: n/a"
    demo.click(demo.ui.widgets.buttons["reflections"])
    assert button.clicks == 0


def test_the_particles_button_takes_the_emitters_away_and_back(demo):
    emitters = dict(demo.world.get_component(Emitter))
    assert len(emitters) >= 3  # fire, sparks, smoke, falling leaves
    demo.click(demo.ui.widgets.buttons["particles"])
    assert demo.world.get_component(Emitter) == []
    assert demo.button("particles").label == "Particles: off"
    demo.click(demo.ui.widgets.buttons["particles"])
    back = dict(demo.world.get_component(Emitter))
    assert back.keys() == emitters.keys() and all(back[e] is emitters[e] for e in back)
    assert all(e.count == 0 for e in back.values())  # they start again, none alive
    assert demo.button("particles").label == "Particles: on"


def test_the_hour_buttons_step_the_time_of_day(demo):
    time = demo.world.resource(TimeOfDay)
    start = time.hours
    demo.click(demo.ui.widgets.buttons["later"])
    assert time.hours == pytest.approx((start + 1.0) % 24.0, abs=0.01)
    demo.click(demo.ui.widgets.buttons["earlier"])
    demo.click(demo.ui.widgets.buttons["earlier"])
    assert time.hours == pytest.approx((start - 1.0) % 24.0, abs=0.01)
    hours = int(time.hours)
    assert demo.text(demo.ui.widgets.time_label).startswith(f"Time {hours:02d}:")


def _type_seed(demo: Demo, text: str) -> None:
    box = demo.world.component(demo.ui.widgets.seed_box, TextBox)
    demo.click(demo.ui.widgets.seed_box)
    assert box.focused
    demo.press("end")
    for _ in box.text:
        demo.press("backspace")
    demo.press("enter", text=text)  # the text goes in before enter is read


def _trees(world) -> np.ndarray:
    return np.array(
        sorted(
            tuple(float(v) for v in t.position)
            for _, (t, r) in world.get_components(Transform, MeshRenderer)
            if "tree" in r.model.source
        )
    )


def test_the_seed_box_regenerates_the_land_and_its_forest(demo):
    world = demo.world
    heights = world.get_component(Terrain)[0][1].heights.copy()
    trees = _trees(world)
    systems = [type(s) for s in demo.app.systems]
    gui = {e for e, _ in world.get_component(GuiNode)}
    hours = world.resource(TimeOfDay).hours
    _type_seed(demo, "42")
    assert demo.ui.seed == 42 and demo.ui.regenerations == 1
    (terrain,) = [t for _, t in world.get_component(Terrain)]
    assert not np.allclose(terrain.heights, heights)
    again = _trees(world)
    assert len(again) > 0 and (again.shape != trees.shape or not np.allclose(again, trees))
    # The interface stays, the systems are not added twice, the time of day is kept.
    assert {e for e, _ in world.get_component(GuiNode)} == gui
    assert [type(s) for s in demo.app.systems] == systems
    assert world.resource(TimeOfDay).hours == pytest.approx(hours, abs=0.01)
    # The camera follows the new player, whom the preview shows.
    ((player, _),) = world.get_component(CharacterController)
    camera = world.resource(ActiveCamera).entity
    assert world.entity_exists(camera) and camera == world.resource(CameraRig).follow
    assert world.component(demo.ui.widgets.preview, PreviewWindow).entity == player
    box = world.component(demo.ui.widgets.seed_box, TextBox)
    assert box.text == "42" and not box.focused  # the keys go back to the game
    assert "42" in demo.text(demo.ui.widgets.message_label)
    assert demo.shown(demo.ui.widgets.message_panel)


def test_regenerating_while_particles_are_off_keeps_them_off(demo):
    demo.click(demo.ui.widgets.buttons["particles"])
    _type_seed(demo, "3")
    assert demo.ui.seed == 3 and demo.world.get_component(Emitter) == []
    demo.click(demo.ui.widgets.buttons["particles"])
    assert len(demo.world.get_component(Emitter)) >= 3


@pytest.mark.parametrize("text", ["abc", "4.5", "-3", "", "1e9"])
def test_a_bad_seed_says_so_and_changes_nothing(demo, text):
    world = demo.world
    heights = world.get_component(Terrain)[0][1].heights.copy()
    _type_seed(demo, text)
    assert demo.ui.regenerations == 0 and demo.ui.seed == 0
    np.testing.assert_array_equal(world.get_component(Terrain)[0][1].heights, heights)
    hint = world.component(demo.ui.widgets.seed_hint, TextLabel)
    assert hint.text != "Enter: a new world" and hint.style.color[0] > hint.style.color[2]
    assert demo.shown(demo.ui.widgets.message_panel)
    assert "whole number" in demo.text(demo.ui.widgets.message_label)
    demo.frame(seconds=10.0)
    demo.frame()
    assert not demo.shown(demo.ui.widgets.message_panel)  # gone after a few seconds


def test_parse_seed():
    assert parse_seed(" 17 ") == 17 and parse_seed("0") == 0
    for bad in ("", "x", "-1", "2.0", "1000000000"):
        with pytest.raises(ValueError):
            parse_seed(bad)


def test_f3_toggles_the_stats_and_h_and_f1_the_help(demo):
    w = demo.ui.widgets
    demo.press("f3")
    assert not demo.shown(w.stats_panel)
    help_top = demo.rect(w.help_panel).top
    demo.frame()
    assert demo.rect(w.help_panel).top < help_top  # up into the stats' place
    demo.press("f3")
    assert demo.shown(w.stats_panel)
    demo.press("h")
    assert not demo.shown(w.help_panel)
    demo.press("f1")
    assert demo.shown(w.help_panel)
    demo.press("f1")
    assert not demo.shown(w.help_panel)
    demo.frame()  # a frame with no key: nothing changes
    assert not demo.shown(w.help_panel) and demo.shown(w.stats_panel)


def test_the_help_hides_itself_after_its_seconds_unless_asked_for(demo):
    w = demo.ui.widgets
    assert demo.shown(w.help_panel)
    demo.frame(seconds=HELP_SECONDS)
    demo.frame()
    assert not demo.shown(w.help_panel)
    demo.press("h")
    demo.frame(seconds=2 * HELP_SECONDS)
    demo.frame()
    assert demo.shown(w.help_panel)  # asked for: it stays


def test_typing_h_into_the_seed_box_does_not_toggle_the_help(demo):
    w = demo.ui.widgets
    demo.click(w.seed_box)
    demo.press("h", text="h")
    assert demo.shown(w.help_panel)
    assert demo.world.component(w.seed_box, TextBox).text.endswith("h")
    demo.press("f3")  # function keys still reach the interface
    assert not demo.shown(w.stats_panel)


def test_the_stats_wait_for_a_frame_counted_whole_before_they_show(demo):
    """A frame's draws reach the stats with the next frame: after one frame the readout
    says nothing rather than "0 draw calls" (a one-frame screenshot showed that)."""
    (system,) = [s for s in demo.app.systems if type(s).__name__ == "InterfaceSystem"]
    system.wall = lambda: 100.0
    stats = demo.app.stats
    stats.frame_ms.append(480.0)  # the first frame: its draws not counted yet
    demo.press("f3")
    demo.press("f3")  # shown again: it would update at once
    assert demo.text(demo.ui.widgets.stats_label) == ""
    stats.frame_ms.append(60.0)
    stats.draw_calls = 7
    demo.press("f3")
    demo.press("f3")
    assert "7 draw calls" in demo.text(demo.ui.widgets.stats_label)


def test_the_stats_show_the_frames_numbers_a_few_times_a_second(demo):
    (system,) = [s for s in demo.app.systems if type(s).__name__ == "InterfaceSystem"]
    wall = [100.0]
    system.wall = lambda: wall[0]
    stats = demo.app.stats
    stats.frame_ms.extend([20.0] * 10)
    stats.draw_calls, stats.triangles = 123, 45678
    demo.press("f3")
    demo.press("f3")  # shown again: numbers at once
    text = demo.text(demo.ui.widgets.stats_label)
    assert "20.0 ms" in text and "123 draw calls" in text and "45,678 triangles" in text
    stats.frame_ms.extend([10.0] * 30)
    stats.draw_calls = 99
    wall[0] += 0.1
    demo.frame()
    assert "123 draw calls" in demo.text(demo.ui.widgets.stats_label)  # not yet
    wall[0] += 0.2
    demo.frame()
    text = demo.text(demo.ui.widgets.stats_label)
    assert text.startswith("100 fps") and "10.0 ms" in text and "99 draw calls" in text


def test_f12_saves_a_numbered_screenshot_and_says_so(demo, tmp_path):
    (tmp_path / "screenshot-1.png").write_bytes(b"")  # taken: the next number is used
    demo.press("f12")
    demo.press("f12")
    assert demo.shots == [tmp_path / "screenshot-2.png", tmp_path / "screenshot-3.png"]
    assert demo.text(demo.ui.widgets.message_label).endswith("screenshot-3.png")
    assert demo.shown(demo.ui.widgets.message_panel)


def test_a_small_window_keeps_only_the_buttons(tmp_path):
    demo = Demo(size=(320, 240), tmp_path=tmp_path)
    w = demo.ui.widgets
    assert demo.shown(w.column)
    assert not demo.shown(w.stats_panel) and not demo.shown(w.help_panel)
    assert not demo.shown(w.preview_panel)
    demo.world.resource(Viewport).width, demo.world.resource(Viewport).height = 1280, 720
    demo.frame()
    assert demo.shown(w.stats_panel) and demo.shown(w.help_panel) and demo.shown(w.preview_panel)


def test_the_help_stays_hidden_where_the_window_is_too_short_for_it(tmp_path):
    demo = Demo(size=(640, 360), tmp_path=tmp_path)
    w = demo.ui.widgets
    assert demo.ui.show_help and not demo.shown(w.help_panel)  # it would hide the game
    assert demo.shown(w.stats_panel) and demo.shown(w.column)
    demo.world.resource(Viewport).height = 720
    demo.frame()
    assert demo.shown(w.help_panel)


def _aim(demo, eye, target):
    camera = demo.world.resource(ActiveCamera).entity
    t = demo.world.component(camera, Transform)
    t.position = eye
    t.look_at(target)


def _click_centre(demo, drag=0.0):
    viewport = demo.world.resource(Viewport)
    x, y = viewport.width / 2, viewport.height / 2
    mouse_down(demo.app, x, y)
    demo.frame()
    mouse_up(demo.app, x + drag, y)
    demo.frame()


def test_clicking_a_tree_names_it_and_clicking_the_ground_marks_it(demo):
    from engine.terrain import height_at
    from game.interface.picking import ClickPicker

    terrain = demo.world.get_component(Terrain)[0][1]
    trees = [
        (e, r) for e, r in demo.world.get_component(MeshRenderer) if "pine_tree" in r.model.source
    ]
    tree, _ = trees[0]
    x, _, z = demo.world.component(tree, Transform).position
    ground = height_at(terrain, x, z)
    _aim(demo, (x + 8.0, ground + 2.0, z), (x, ground + 2.0, z))
    _click_centre(demo)
    assert demo.text(demo.ui.widgets.message_label).startswith("A pine tree, ")
    picker = next(s for s in demo.schedule.systems if isinstance(s, ClickPicker))
    assert picker.last.entity == tree
    # A drag to look around is not a click.
    demo.world.component(demo.ui.widgets.message_label, TextLabel).text = ""
    _click_centre(demo, drag=40.0)
    assert demo.text(demo.ui.widgets.message_label) == ""
    # The lake bed: no trees there; the marker stands where the click met the ground.
    lake_x, lake_z = -17.0, -36.0
    _aim(demo, (lake_x + 0.5, 40.0, lake_z), (lake_x, 0.0, lake_z))
    _click_centre(demo)
    assert demo.text(demo.ui.widgets.message_label).startswith("Ground at x ")
    marker = demo.world.component(picker.marker, Transform).position
    assert abs(marker[0] - lake_x) < 1.0 and abs(marker[2] - lake_z) < 1.0
    assert marker[1] > height_at(terrain, marker[0], marker[2])
