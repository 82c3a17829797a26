"""engine.viewer: a headless screenshot of a model file, its framing, and one-line errors."""

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.cli import run_cli
from engine.viewer import FIT_MARGIN, framing_distance, main

ROOT = Path(__file__).resolve().parents[1]
CUBE_OBJ = """\
v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 1 5 8 4
f 2 3 7 6
"""


def view(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "engine.viewer", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=cwd, env=env)


@pytest.fixture
def cube(tmp_path) -> Path:
    path = tmp_path / "cube.obj"
    path.write_text(CUBE_OBJ)
    return path


def assert_one_line_error(code: int, stderr: str) -> str:
    assert code != 0
    assert "Traceback" not in stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("view: error: "), stderr
    return lines[0]


@pytest.mark.gl
def test_headless_screenshot_shows_the_model(tmp_path, cube, gl_context):
    shot = tmp_path / "out" / "cube.png"
    result = view(str(cube), "--headless", "--size", "96x64", "--screenshot", str(shot))
    assert result.returncode == 0, result.stderr
    pixels = np.asarray(Image.open(shot).convert("RGB"), dtype=np.int16)
    assert pixels.shape == (64, 96, 3)
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 10
    centre, corner = pixels[32, 48], pixels[0, 0]
    assert np.abs(centre - corner).max() > 10  # the model is in the middle of the frame


@pytest.mark.gl
def test_headless_default_screenshot_is_view_png(tmp_path, cube, gl_context):
    result = view(str(cube), "--headless", "--size", "32x32", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "view.png").is_file()


def test_framing_fits_the_narrower_field_of_view():
    wide = framing_distance(2.0, 60.0, aspect=2.0)
    assert wide == pytest.approx(2.0 / math.sin(math.radians(30)) * FIT_MARGIN)
    assert framing_distance(2.0, 60.0, aspect=0.5) > wide


def test_missing_model_in_a_subprocess_names_the_file(tmp_path):
    missing = tmp_path / "nope.obj"
    result = view(str(missing), "--headless")
    line = assert_one_line_error(result.returncode, result.stderr)
    assert str(missing) in line and "not found" in line


def test_broken_model_is_an_error(tmp_path, capsys):
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nf 1 2 3\n")
    assert run_cli(main, "view", [str(broken), "--headless"]) == 1
    assert str(broken) in assert_one_line_error(1, capsys.readouterr().err)


@pytest.mark.parametrize(
    "args",
    [["MODEL", "--size", "12x"], ["MODEL", "--frames", "0"], ["MODEL", "--bogus"], ["--headless"]],
)
def test_bad_flags_are_one_line_and_nonzero(cube, args, capsys):
    code = run_cli(main, "view", [str(cube) if a == "MODEL" else a for a in args])
    assert_one_line_error(code, capsys.readouterr().err)


def test_texture_flag_paints_untextured_parts(tmp_path, cube, gl_context, capsys):
    texture = tmp_path / "red.png"
    Image.new("RGBA", (4, 4), (255, 0, 0, 255)).save(texture)
    shot = tmp_path / "red_cube.png"
    args = [str(cube), "--headless", "--size", "64x64", "--texture", str(texture)]
    assert run_cli(main, "view", [*args, "--screenshot", str(shot)]) == 0
    r, g, b = np.asarray(Image.open(shot).convert("RGB"), dtype=np.int16)[32, 32]
    assert r > g + 40 and r > b + 40  # the cube is painted red
    assert run_cli(main, "view", [str(cube), "--texture", str(tmp_path / "no.png")]) == 1
    assert "no.png" in capsys.readouterr().err


@pytest.mark.gl
@pytest.mark.parametrize("corners", ["1 2 3", "1 3 2"])
def test_a_single_triangle_shows_whichever_way_it_is_wound(tmp_path, corners, gl_context):
    """Both sides are drawn: a triangle facing away from the camera is not culled away."""
    path = tmp_path / "tri.obj"
    path.write_text(f"v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf {corners}\n")
    shot = tmp_path / "tri.png"
    result = view(str(path), "--headless", "--size", "64x64", "--screenshot", str(shot))
    assert result.returncode == 0, result.stderr
    pixels = np.asarray(Image.open(shot).convert("RGB"), dtype=np.int16)
    drawn = np.abs(pixels - pixels[0, 0]).max(axis=2) > 3  # the background is one colour
    assert drawn.mean() > 0.05, "the triangle is not drawn"


def test_an_empty_file_says_it_holds_nothing_and_exits_0(tmp_path, capsys):
    path = tmp_path / "empty.obj"
    path.write_text("# nothing here\n")
    assert run_cli(main, "view", [str(path), "--headless"]) == 0
    assert "holds no triangles; there is nothing to show" in capsys.readouterr().out
    assert not (tmp_path / "view.png").exists()


def test_help_says_both_sides_are_drawn(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "Both sides of every face are drawn" in capsys.readouterr().out


def test_list_animations_and_dump_joints_of_a_skinned_file(tmp_path, capsys, gl_context):
    import json

    from engine.animation.posing import pose_at
    from engine.assets.loader import load_model
    from tests.conftest import require_testdata

    fox = require_testdata() / "gltf" / "skinned" / "Fox.glb"
    assert run_cli(main, "view", [str(fox), "--list-animations"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(" (")[0] for line in lines] == ["0: Survey", "1: Walk", "2: Run"]
    dump, shot = tmp_path / "joints.json", tmp_path / "walk.png"
    args = [str(fox), "--animation", "Walk", "--time", "0.3", "--headless", "--size", "64x48"]
    assert (
        run_cli(main, "view", [*args, "--dump-joints", str(dump), "--screenshot", str(shot)]) == 0
    )
    joints = json.loads(dump.read_text())
    model = load_model(fox)
    world, _ = pose_at(model.skeleton, model.animations, "Walk", 0.3)
    assert len(joints) == 24
    hip = model.skeleton.index("b_Hip_01")
    np.testing.assert_allclose(joints["b_Hip_01"], world[hip, :3, 3], atol=1e-5)
    rest = model.skeleton.translations[hip]
    assert not np.allclose(joints["b_Hip_01"], rest)  # posed, not the rest pose
    assert shot.is_file()


def test_animation_flags_refuse_what_the_model_lacks(tmp_path, cube, capsys):
    assert run_cli(main, "view", [str(cube), "--animation", "walk", "--headless"]) == 1
    assert "no animations" in capsys.readouterr().err
    dump = tmp_path / "j.json"
    assert run_cli(main, "view", [str(cube), "--dump-joints", str(dump), "--headless"]) == 1
    assert "no skeleton" in capsys.readouterr().err
    assert not dump.exists()


def test_font_preview_renders_the_testdata_fonts(tmp_path, capsys, gl_context):
    from tests.conftest import require_testdata

    fonts = require_testdata() / "fonts"
    candara, shot = fonts / "thinmatrix" / "candara.fnt", tmp_path / "candara.png"
    args = ["--font", str(candara), "--distance-range", "8", "--text", "Natura", "--headless"]
    assert run_cli(main, "view", [*args, "--size", "320x240", "--screenshot", str(shot)]) == 0
    pixels = np.asarray(Image.open(shot).convert("L"), dtype=float)
    assert (pixels > 200).mean() > 0.01  # white letters on the dark background
    for name in ("medium.txt", "medium.xml", "medium.bin"):
        out = tmp_path / f"{name}.png"
        font = fonts / "bmfont_rs" / name
        flags = ["--font", str(font), "--blank-pages", "--headless", "--size", "160x120"]
        assert run_cli(main, "view", [*flags, "--screenshot", str(out)]) == 0
        assert np.asarray(Image.open(out).convert("L")).max() > 200
    missing = ["--font", str(fonts / "bmfont_rs" / "medium.txt"), "--headless"]
    assert run_cli(main, "view", missing) == 1
    assert "sheet_0.png" in capsys.readouterr().err


def test_the_viewer_wants_a_model_or_a_font(capsys):
    assert run_cli(main, "view", ["--headless"]) == 2
    assert "--font" in capsys.readouterr().err


def test_the_viewer_frames_the_whole_clip_not_the_rest_pose():
    """A box that rises 2 m over its clip: framed at rest it would leave the top of the
    view (assimp's box_nested_animation.dae walked out of it); over the clip it stays in."""
    import numpy as np

    from engine.assets.mesh import Material, Model, ModelPart
    from engine.assets.shapes import box
    from engine.viewer import clip_bounds
    from tests.helpers import chain, lift_clip

    mesh = box(1.0, 1.0, 1.0)
    count = len(mesh.positions)
    mesh.joints = np.zeros((count, 4), np.uint16)
    mesh.weights = np.tile(np.array([1.0, 0, 0, 0], np.float32), (count, 1))
    model = Model([ModelPart(mesh, Material())], "lifted", skeleton=chain(1))
    model.animations = [lift_clip()]
    rest_centre, rest_radius = model.bounds()
    centre, radius = clip_bounds(model, 0)
    up = np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(centre, rest_centre + up, atol=1e-6)  # halfway up
    for lift in (0.0, 2.0):  # every corner at the clip's start and end is inside
        corners = mesh.positions + lift * up
        assert np.linalg.norm(corners - centre, axis=1).max() <= radius + 1e-6
    raised = mesh.positions + 2.0 * up  # which the rest pose's sphere would cut off
    assert np.linalg.norm(raised - rest_centre, axis=1).max() > rest_radius
