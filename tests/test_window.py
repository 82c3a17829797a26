"""The demo in a real pyglet window under Xvfb: it opens, runs a few frames, shows a scene."""

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from tests.conftest import skip_or_fail

pytestmark = pytest.mark.window


def _xvfb_run() -> str:
    path = shutil.which("xvfb-run")
    if path is None:
        skip_or_fail("xvfb-run is not installed (Debian package xvfb)")
    return path


def test_demo_runs_in_a_window_under_xvfb(tmp_path):
    xvfb = _xvfb_run()
    shot, stats = tmp_path / "window.png", tmp_path / "stats.json"
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    cmd = [
        xvfb,
        "-a",
        "-s",
        "-screen 0 1280x720x24",
        sys.executable,
        "-m",
        "game",
        "--frames",
        "5",
        "--size",
        "320x240",
        "--screenshot",
        str(shot),
        "--stats",
        str(stats),
    ]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
    assert result.returncode == 0, result.stderr[-2000:]
    summary = json.loads(stats.read_text())
    assert summary["display"] == "window"
    assert summary["frames"] == 5
    pixels = np.asarray(Image.open(shot).convert("RGB"), dtype=float)
    assert pixels.shape == (240, 320, 3)
    assert pixels.reshape(-1, 3).std(axis=0).mean() > 8, "screenshot is a single colour"
    # Sky above, ground below: the top rows are bluer than the bottom rows.
    top, bottom = pixels[:30].mean(axis=(0, 1)), pixels[-30:].mean(axis=(0, 1))
    assert top[2] > bottom[2]


PLAYER_SCRIPT = """
import json, sys
from pyglet.window import key
from engine.app import App
from engine.components import Animator, Transform
from engine.resources import ActiveCamera
from engine.components import CharacterController
from game.scene import build_scene

app = App(size=(160, 120), headless=False)
follow = build_scene(app, seed=0, terrain_size=129)
(player, _), = app.world.get_components(CharacterController, Animator)
start = app.world.component(player, Transform).position.copy()
app.window.dispatch_event("on_key_press", key.W, 0)
app.run(frames=20)
walked = app.world.component(player, Animator).current.name
app.window.dispatch_event("on_key_press", key.C, 0)
app.window.dispatch_event("on_key_release", key.W, 0)
app.run(frames=2)
moved = float(((app.world.component(player, Transform).position - start) ** 2).sum() ** 0.5)
free = app.world.resource(ActiveCamera).entity != follow
json.dump({"walked": walked, "moved": moved, "free": free}, open(sys.argv[1], "w"))
app.close()
"""


def test_keys_in_the_window_walk_the_player_and_c_frees_the_camera(tmp_path):
    xvfb = _xvfb_run()
    out = tmp_path / "player.json"
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    cmd = [xvfb, "-a", sys.executable, "-c", PLAYER_SCRIPT, str(out)]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
    assert result.returncode == 0, result.stderr[-2000:]
    seen = json.loads(out.read_text())
    assert seen["walked"] == "walk" and seen["moved"] > 0.2 and seen["free"]


INTERFACE_SCRIPT = """
import json, sys
import numpy as np
from pyglet.window import key, mouse
from engine.app import App
from engine.components.terrain import Terrain
from engine.gui.state import GuiState
from engine.resources import Viewport
from engine.systems.shadow import ShadowSettings
from game.interface import add_interface
from game.scene import build_scene

app = App(size=(960, 600), headless=False)
build_scene(app, seed=0, terrain_size=129)
ui = add_interface(app, seed=0, terrain_size=129)
app.run(frames=2)
window, world = app.window, app.world

def at(entity):
    x, y = world.resource(GuiState).rect(entity).centre
    return x, world.resource(Viewport).height - y  # pyglet's y is up

def click(entity):  # a quick click, press and release between two frames (xdotool's)
    x, y = at(entity)
    window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    window.dispatch_event("on_mouse_press", x, y, mouse.LEFT, 0)
    window.dispatch_event("on_mouse_release", x, y, mouse.LEFT, 0)
    app.run(frames=1)

click(ui.widgets.buttons["shadows"])
settings = world.try_resource(ShadowSettings)
shadows = settings is None or settings.enabled
heights = world.get_component(Terrain)[0][1].heights.copy()
click(ui.widgets.seed_box)
window.dispatch_event("on_key_press", key.BACKSPACE, 0)  # the "0" already there
app.run(frames=1)
for char in "1234":
    window.dispatch_event("on_text", char)
window.dispatch_event("on_key_press", key.ENTER, 0)
app.run(frames=1)
window.dispatch_event("on_key_release", key.ENTER, 0)
app.run(frames=2)
terrains = [t for _, t in world.get_component(Terrain)]
changed = len(terrains) == 1 and not np.allclose(terrains[0].heights, heights)
json.dump({"shadows": shadows, "seed": ui.seed, "changed": bool(changed),
           "errors": app.stats.errors}, open(sys.argv[1], "w"))
app.close()
"""


def test_in_a_window_the_shadows_button_clicks_and_the_seed_box_regenerates(tmp_path):
    xvfb = _xvfb_run()
    out = tmp_path / "interface.json"
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    cmd = [xvfb, "-a", "-s", "-screen 0 1280x720x24", sys.executable, "-c", INTERFACE_SCRIPT]
    result = subprocess.run([*cmd, str(out)], capture_output=True, text=True, timeout=180, env=env)
    assert result.returncode == 0, result.stderr[-2000:]
    seen = json.loads(out.read_text())
    assert seen["shadows"] is False, "the Shadows button did not switch shadows off"
    assert seen["seed"] == 1234 and seen["changed"], "the seed box did not regenerate the land"
    assert seen["errors"] == []
