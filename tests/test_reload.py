"""Hot reload without GL: the file watcher, and images, models and fonts loaded again into
the objects the game holds when their files change."""

from __future__ import annotations

import logging
import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.assets import registry
from engine.assets.bmfont import load_font
from engine.assets.image import load_image
from engine.assets.loader import load_model
from engine.components import MeshRenderer, Transform
from engine.components.gui import TextLabel
from engine.reload import FileWatcher, HotReload
from engine.testing import extract, make_world


@pytest.fixture(autouse=True)
def _own_registry(monkeypatch):
    """Only this test's assets: others' (the font fuzzer's, say) may still be alive, and
    their files change under their own tests."""
    monkeypatch.setattr(registry, "_entries", {})


TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
SQUARE = "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nf 1 2 3\nf 1 3 4\n"


def _later(path: Path) -> None:
    """Move the file's time a second on, as an editor's save does (whatever the clock's
    resolution, the watcher must see a new stamp)."""
    stat = os.stat(path)
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000_000))


def _png(path: Path, colour: tuple[int, int, int]) -> None:
    Image.new("RGBA", (4, 4), (*colour, 255)).save(path)
    _later(path)


class _Files:
    """Stamps the test sets by hand (None: the file is not there)."""

    def __init__(self) -> None:
        self.stamps: dict[Path, tuple[int, int] | None] = {}

    def __call__(self, path: Path):
        return self.stamps.get(path)


def test_the_watcher_sees_a_new_time_or_size_and_nothing_else():
    files, a, b = _Files(), Path("a.png"), Path("b.png")
    files.stamps = {a: (1, 10), b: (1, 10)}
    watcher = FileWatcher(stamp=files)
    watcher.watch(a)
    watcher.watch(b)
    assert watcher.changes() == []
    files.stamps[a] = (2, 10)
    files.stamps[b] = (1, 11)
    assert sorted(watcher.changes()) == [a, b]
    assert watcher.changes() == []  # seen once


def test_a_file_removed_is_a_change_once_and_again_when_it_is_back():
    files, a = _Files(), Path("a.png")
    files.stamps = {a: (1, 10)}
    watcher = FileWatcher(stamp=files)
    watcher.watch(a)
    del files.stamps[a]
    assert watcher.changes() == [a]
    assert watcher.changes() == []
    files.stamps[a] = (5, 10)
    assert watcher.changes() == [a]


def test_a_change_since_the_file_was_read_is_seen_at_the_first_look():
    files, a = _Files(), Path("a.png")
    files.stamps = {a: (2, 10)}
    watcher = FileWatcher(stamp=files)
    watcher.watch(a, (1, 10))  # its stamp when the game read it
    assert watcher.changes() == [a]


def test_polls_are_throttled_to_the_interval():
    files, a = _Files(), Path("a.png")
    files.stamps = {a: (1, 10)}
    watcher = FileWatcher(interval=0.25, stamp=files)
    watcher.watch(a)
    assert watcher.poll(0.0) == []
    files.stamps[a] = (2, 10)
    assert watcher.poll(0.1) == []  # too soon: not even looked at
    assert watcher.poll(0.26) == [a]
    files.stamps[a] = (3, 10)
    assert watcher.poll(0.3) == []
    assert watcher.poll(0.52) == [a]


def test_a_changed_image_file_gives_the_loaded_image_its_new_pixels(tmp_path):
    path = tmp_path / "bark.png"
    _png(path, (255, 0, 0))
    image = load_image(path)
    reload = HotReload(make_world())
    reload.reload()  # nothing changed yet
    assert tuple(image.pixels[0, 0]) == (255, 0, 0, 255)
    _png(path, (0, 0, 255))
    report = reload.reload()
    assert report.reloaded == [Path(os.path.abspath(path))]
    assert tuple(image.pixels[0, 0]) == (0, 0, 255, 255)
    assert reload.reload().reloaded == []


def test_assets_nothing_holds_are_not_watched(tmp_path):
    path = tmp_path / "gone.png"
    _png(path, (255, 0, 0))
    load_image(path)  # dropped at once
    assert Path(os.path.abspath(path)) not in registry.tracked_files()


def test_an_entitys_mesh_changes_with_its_model_file(tmp_path):
    path = tmp_path / "rock.obj"
    path.write_text(TRIANGLE)
    rock = load_model(path)
    world = make_world()
    entity = world.create_entity(Transform(), MeshRenderer(rock))
    assert extract(world).batches[0].mesh.triangle_count == 1
    reload = HotReload(world)
    path.write_text(SQUARE)
    _later(path)
    assert reload.reload().errors == {}
    assert world.component(entity, MeshRenderer).model is rock  # the same object, new parts
    batch = extract(world).batches[0]
    assert batch.mesh.triangle_count == 2
    assert np.allclose(batch.mesh.positions.max(axis=0), (2, 2, 0))


def test_a_broken_file_keeps_the_last_version_and_says_so_until_mended(tmp_path, caplog):
    path = tmp_path / "rock.obj"
    path.write_text(TRIANGLE)
    rock = load_model(path)
    world = make_world()
    world.create_entity(Transform(), MeshRenderer(rock))
    reload = HotReload(world)
    for _ in range(2):  # saved broken twice: reported once
        path.write_text("v 0 0 0\nf 1 2 3\n")
        _later(path)
        with caplog.at_level(logging.ERROR, logger="engine"):
            assert reload.reload().errors
    errors = [r for r in caplog.records if r.levelno >= logging.ERROR]
    assert len([r for r in errors if "rock.obj" in r.getMessage()]) == 1
    assert rock.parts[0].mesh.triangle_count == 1  # the last good one
    label = world.component(reload.label, TextLabel)
    assert "rock.obj" in label.text and "last version" in label.text
    path.write_text(SQUARE)
    _later(path)
    assert reload.reload().errors == {}
    assert rock.parts[0].mesh.triangle_count == 2
    assert reload.label is None and not world.get_component(TextLabel)


FONT = (
    'info face="Test" size=16\n'
    "common lineHeight=20 base=15 scaleW=8 scaleH=8 pages=1\n"
    'page id=0 file="page.png"\n'
    "char id=65 x=0 y=0 width=4 height=4 xoffset=0 yoffset=0 xadvance=5 page=0\n"
)


def test_a_changed_font_file_reloads_into_the_font_labels_hold(tmp_path):
    Image.new("RGBA", (8, 8), (255, 255, 255, 255)).save(tmp_path / "page.png")
    path = tmp_path / "ui.fnt"
    path.write_text(FONT)
    font = load_font(path)
    world = make_world()
    world.create_entity(TextLabel("A", font=font))
    path.write_text(FONT.replace("lineHeight=20", "lineHeight=30").replace("=5", "=7"))
    _later(path)
    assert HotReload(world).reload().errors == {}
    assert font.line_height == 30 and font.glyph("A").x_advance == 7


def test_a_reloaded_skinned_model_gives_its_entities_the_new_skeleton_and_clips(tmp_path):
    from engine.assets.gltf_write import save_glb
    from engine.components import Animator, Skeleton
    from tests.helpers import arm_model

    path = save_glb(arm_model(), tmp_path / "arm.glb")
    arm = load_model(path)
    world = make_world()
    entity = world.create_entity(
        Transform(),
        MeshRenderer(arm),
        Skeleton(arm.skeleton),
        Animator(arm.animations, "mixed", time=0.25, speed=2.0),
    )
    old_skeleton, heard = arm.skeleton, []
    reload = HotReload(world)
    reload.listeners.append(heard.append)
    reload.reload()
    assert heard == []  # nothing changed: nobody told
    _later(path)
    assert reload.reload().errors == {}
    assert arm.skeleton is not old_skeleton
    assert world.component(entity, Skeleton).data is arm.skeleton
    animator = world.component(entity, Animator)
    assert animator.clips == tuple(arm.animations) and animator.current.name == "mixed"
    assert (animator.time, animator.speed) == (0.25, 2.0)
    assert len(heard) == 1 and heard[0].reloaded == [Path(os.path.abspath(path))]


def test_text_is_laid_out_again_with_a_reloaded_fonts_glyphs(tmp_path):
    from engine.gui.draw import GuiDrawer

    Image.new("RGBA", (8, 8), (255, 255, 255, 255)).save(tmp_path / "page.png")
    path = tmp_path / "ui.fnt"
    path.write_text(FONT)
    font, drawer = load_font(path), GuiDrawer()
    before = drawer.layout(font, "AA", 16.0)[0]
    path.write_text(FONT.replace("xadvance=5", "xadvance=8"))
    _later(path)
    HotReload(make_world()).reload()
    after = drawer.layout(font, "AA", 16.0)[0]
    assert after.width > before.width
