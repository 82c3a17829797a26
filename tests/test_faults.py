"""Faults at run time (#20, #21.12): a failing system reported once with its traceback while
the game goes on, or raised with App(strict=True); no window falls back to headless; no GL is
a ContextError saying what to install; what is saved is written atomically."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

import engine as ng
from engine.atomic import write_atomically, write_text_atomically
from engine.errors import ContextError
from engine.testing import make_world, tick
from tests.conftest import require_gl


class Boom(ng.System):
    def __init__(self):
        self.calls = 0

    def update(self, world, dt):
        self.calls += 1
        raise RuntimeError(f"boom {self.calls}")


class BadExtraction(ng.ExtractionSystem):
    stage = "sky"

    def extract(self, world, frame):
        raise KeyError("no such sky")


@pytest.fixture
def app_maker():
    require_gl()
    from engine.app import App

    made = []

    def make(**kwargs):
        made.append(App(size=(32, 32), headless=True, **kwargs))
        return made[-1]

    yield make
    for app in made:
        app.close()


@pytest.mark.gl
def test_a_failing_system_is_reported_once_with_its_traceback_and_the_game_goes_on(
    app_maker, caplog
):
    app = app_maker()
    boom = app.add_system(Boom())
    app.add_system(BadExtraction())
    with caplog.at_level("ERROR", logger="engine"):
        app.run(frames=4)
    assert boom.calls == 4 and app.frames_done == 4  # still run, the game still going
    records = [r for r in caplog.records if "failed" in r.getMessage()]
    assert [r.getMessage().split()[1] for r in records] == ["Boom", "BadExtraction"]
    first = records[0]
    assert "RuntimeError: boom 1" in first.getMessage() and "strict=True" in first.getMessage()
    assert first.exc_info is not None  # the whole traceback, not only the message
    assert "in update" in caplog.text and 'raise RuntimeError(f"boom' in caplog.text
    assert app.stats.errors == [
        "Boom: RuntimeError: boom 1",
        "BadExtraction: KeyError: 'no such sky'",
    ]


@pytest.mark.gl
def test_a_strict_app_raises_where_the_fault_is(app_maker):
    app = app_maker(strict=True)
    app.add_system(Boom())
    with pytest.raises(RuntimeError, match="boom 1"):
        app.run(frames=3)
    other = app_maker(strict=True)
    other.add_system(BadExtraction())
    with pytest.raises(KeyError, match="no such sky"):
        other.run(frames=1)


def test_testing_tick_raises_too():
    with pytest.raises(RuntimeError, match="boom 1"):
        tick(make_world(), Boom())


@pytest.mark.gl
def test_a_window_that_cannot_open_falls_back_to_headless_with_a_message():
    require_gl()
    env = {**os.environ, "DISPLAY": ":424242"}
    env.pop("WAYLAND_DISPLAY", None)
    code = (
        "from engine.app import App\n"
        "app = App(size=(32, 32), headless=False)\n"
        "app.run(frames=2)\n"
        "print('headless', app.headless, app.window is None, app.frames_done)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "headless True True 2" in done.stdout
    assert "cannot open a window" in done.stderr and "running headless instead" in done.stderr


def test_no_gl_at_all_is_a_context_error_saying_what_to_install(monkeypatch):
    import moderngl

    from engine.render import context

    def no_egl(**kwargs):
        raise RuntimeError("libEGL.so.1: cannot open shared object file")

    monkeypatch.setattr(moderngl, "create_standalone_context", no_egl)
    with pytest.raises(ContextError) as info:
        context.create_headless_context()
    message = str(info.value)
    assert "libEGL.so.1" in message
    assert "apt install libegl1 libegl-mesa0 libgl1-mesa-dri" in message


def test_an_interrupted_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "out" / "stats.json"
    write_text_atomically(path, json.dumps({"frames": 1}))
    assert json.loads(path.read_text()) == {"frames": 1}

    def half_then_fail(out):
        out.write(b'{"frames": ')
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        write_atomically(path, half_then_fail)
    assert json.loads(path.read_text()) == {"frames": 1}
    assert sorted(p.name for p in path.parent.iterdir()) == ["stats.json"]


def test_a_png_is_saved_atomically(tmp_path, monkeypatch):
    from engine.render import framebuffer

    pixels = np.zeros((4, 6, 3), np.uint8)
    pixels[1, 2] = (255, 0, 0)
    path = tmp_path / "shots" / "a.png"
    framebuffer.save_png(pixels, path)
    np.testing.assert_array_equal(np.asarray(Image.open(path)), pixels)
    replaced = []
    real = os.replace
    monkeypatch.setattr(os, "replace", lambda a, b: (replaced.append(b), real(a, b)))
    framebuffer.save_png(pixels[::-1].copy(), path)
    assert replaced == [path]  # written beside it, then renamed over it
    np.testing.assert_array_equal(np.asarray(Image.open(path)), pixels[::-1])
