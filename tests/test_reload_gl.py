"""Hot reload on a headless context: a changed shader draws with its new program, a broken
one keeps the last good program and shows its error, a changed texture is uploaded again,
and the App polls (DevSettings) and reloads on F5."""

from __future__ import annotations

import logging
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import engine as ng
from engine.assets import registry
from engine.assets.image import load_image
from engine.assets.shapes import plane
from engine.components.gui import TextLabel
from engine.data_dirs import SHADER_DIR
from engine.math.matrices import quat_from_yaw_pitch
from engine.reload import DevSettings, HotReload
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.shaders import ShaderLibrary
from engine.testing import make_world

pytestmark = pytest.mark.gl


@pytest.fixture(autouse=True)
def _own_registry(monkeypatch):
    """Only this test's assets: others' (the font fuzzer's, say) may still be alive, and
    their files change under their own tests."""
    monkeypatch.setattr(registry, "_entries", {})


VERT = (
    "#version 330 core\n"
    "void main() {\n"
    "    vec2 corners[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));\n"
    "    gl_Position = vec4(corners[gl_VertexID], 0.0, 1.0);\n"
    "}\n"
)
FRAG = (
    '#version 330 core\n#include "colour.glsl"\nout vec4 out_color;\n'
    "void main() { out_color = vec4(COLOUR, 1.0); }\n"
)


def _later(path: Path) -> None:
    stat = os.stat(path)
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000_000))


def _write(path: Path, text: str) -> None:
    path.write_text(text)
    _later(path)


def _draw(ctx, library: ShaderLibrary) -> tuple[int, ...]:
    target = RenderTarget(ctx, (4, 4))
    vao = ctx.vertex_array(library.get("flat"), [])
    try:
        target.fbo.use()
        target.fbo.clear()
        vao.render(vertices=3)
        return tuple(read_pixels(target.fbo)[0, 0].tolist())
    finally:
        vao.release()
        target.release()


def test_a_changed_shader_file_draws_with_its_new_program(ctx, tmp_path, caplog):
    (tmp_path / "flat.vert").write_text(VERT)
    (tmp_path / "flat.frag").write_text(FRAG)
    include = tmp_path / "colour.glsl"
    include.write_text("#define COLOUR vec3(1.0, 0.0, 0.0)\n")
    library = ShaderLibrary(ctx, tmp_path)
    world = make_world()
    reload = HotReload(world, library)
    try:
        assert _draw(ctx, library) == (255, 0, 0)
        _write(include, "#define COLOUR vec3(0.0, 1.0, 0.0)\n")  # an included file
        assert reload.reload().reloaded == [include]
        assert _draw(ctx, library) == (0, 255, 0)
        with caplog.at_level(logging.ERROR, logger="engine"):
            for _ in range(2):  # saved broken twice: reported once
                _write(include, "#define COLOUR vec3(0.0, 0.0\n")
                assert reload.reload().errors
        assert _draw(ctx, library) == (0, 255, 0)  # the last good program
        assert len([r for r in caplog.records if "flat.frag" in r.getMessage()]) == 1
        text = world.component(reload.label, TextLabel).text
        assert "flat.frag" in text and "last good program" in text
        _write(include, "#define COLOUR vec3(0.0, 0.0, 1.0)\n")
        assert reload.reload().errors == {}
        assert _draw(ctx, library) == (0, 0, 255)
        assert reload.label is None and library.errors == {}
    finally:
        library.release()


def _png(path: Path, colour: tuple[int, int, int]) -> None:
    Image.new("RGBA", (8, 8), (*colour, 255)).save(path)
    _later(path)


def _textured_scene(world, texture) -> None:
    """A plane filling the view from above, drawn unlit with ``texture``."""
    material = ng.Material(texture=texture, unlit=True)
    world.create_entity(ng.Transform(), ng.MeshRenderer(ng.Model.single(plane(40, 40), material)))
    camera = world.create_entity(
        ng.Transform(position=(0, 3, 0), rotation=quat_from_yaw_pitch(0, -90)), ng.Camera()
    )
    world.resource(ng.ActiveCamera).entity = camera


def _centre(pixels: np.ndarray) -> np.ndarray:
    """A pixel of the plane below the top half, where an error label would be."""
    height, width = pixels.shape[:2]
    return pixels[height * 7 // 8, width // 2, :3].astype(int)


def test_a_changed_texture_file_is_uploaded_again(frames, tmp_path):
    path = tmp_path / "ground.png"
    _png(path, (255, 0, 0))
    world = make_world((64, 64))
    _textured_scene(world, load_image(path))
    frame = frames(world)
    reload = HotReload(world, frame.renderer.shaders)
    red = _centre(frame.render())
    assert red[0] > red[2] + 100
    _png(path, (0, 0, 255))
    assert reload.reload().reloaded == [Path(os.path.abspath(path))]
    blue = _centre(frame.render())
    assert blue[2] > blue[0] + 100


def _app(tmp_path: Path, dev: DevSettings, size=(96, 96)) -> tuple[ng.App, Path]:
    shaders = tmp_path / "shaders"
    shutil.copytree(SHADER_DIR, shaders)
    app = ng.App(size=size, headless=True)
    app.renderer.shaders.shader_dir = shaders
    app.world.set_resource(dev)
    return app, shaders


def _frame(app: ng.App, tmp_path: Path) -> np.ndarray:
    app.run(1)
    return np.asarray(Image.open(app.screenshot(tmp_path / "frame.png")).convert("RGB"))


def test_the_app_polls_a_changed_shader_and_shows_a_broken_ones_error(tmp_path):
    # Wide enough that the error's lines leave the bottom rows to the scene.
    app, shaders = _app(tmp_path, DevSettings(hot_reload=True, poll_interval=0.0), (384, 216))
    try:
        texture = tmp_path / "ground.png"
        _png(texture, (0, 200, 0))
        _textured_scene(app.world, load_image(texture))
        before = _frame(app, tmp_path)
        assert _centre(before)[1] > 150
        entity = shaders / "entity.frag"
        source = entity.read_text()
        end = "out_color = encode_output(color, 1.0);"
        assert end in source
        _write(entity, source.replace(end, "out_color = vec4(1.0, 0.0, 1.0, 1.0);"))
        magenta = _frame(app, tmp_path).astype(int)
        assert (magenta[..., 0] > 200).all() and (magenta[..., 1] < 60).all()
        _write(entity, source.replace(end, "out_color = vec4(1.0, 0.0"))
        broken = _frame(app, tmp_path).astype(int)
        assert (broken[-40:] == magenta[-40:]).all()  # the last good program draws on
        assert "entity.frag" in app.world.component(app.hot_reload.label, TextLabel).text
        assert np.abs(broken[:24] - magenta[:24]).max() > 100  # the label, at the top
        _write(entity, source)
        assert (np.abs(_frame(app, tmp_path).astype(int) - before).max()) <= 2
        assert app.hot_reload.label is None
    finally:
        app.close()


def test_f5_reloads_what_changed_when_polling_is_slow(tmp_path):
    app, _ = _app(tmp_path, DevSettings(hot_reload=True, poll_interval=1e9))
    try:
        texture = tmp_path / "ground.png"
        _png(texture, (255, 0, 0))
        _textured_scene(app.world, load_image(texture))
        assert _centre(_frame(app, tmp_path))[0] > 200
        _png(texture, (0, 0, 255))
        assert _centre(_frame(app, tmp_path))[0] > 200  # not polled again yet
        app.input.keys_pressed.add("f5")
        assert _centre(_frame(app, tmp_path))[2] > 200
    finally:
        app.close()


def test_without_dev_settings_nothing_is_polled_but_reload_works(tmp_path):
    app = ng.App(size=(96, 96), headless=True)
    try:
        texture = tmp_path / "ground.png"
        _png(texture, (255, 0, 0))
        _textured_scene(app.world, load_image(texture))
        _frame(app, tmp_path)
        _png(texture, (0, 0, 255))
        app.input.keys_pressed.add("f5")
        assert _centre(_frame(app, tmp_path))[0] > 200
        assert Path(os.path.abspath(texture)) in app.reload().reloaded
        assert _centre(_frame(app, tmp_path))[2] > 200
    finally:
        app.close()
