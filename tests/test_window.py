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
from game.player import PlayerController
from game.scene import build_scene

app = App(size=(160, 120), headless=False)
follow = build_scene(app, seed=0, terrain_size=129)
(player, _), = app.world.get_components(PlayerController, Animator)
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
