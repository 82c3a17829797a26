"""A font read back from the asset cache is the font parsed from its file; a changed page
or font file is read anew."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from PIL import Image

from engine.assets import bmfont
from engine.assets.font_cache import cached_font

FIELDS = ("face", "size", "line_height", "base", "glyphs", "kerning", "padding", "spacing")


@pytest.fixture
def font_copy(tmp_path, monkeypatch):
    """The default font's files in a folder of the test's own, and a cache there too."""
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path / "cache"))
    folder = tmp_path / "font"
    folder.mkdir()
    for suffix in (".fnt", ".png"):
        source = bmfont.DEFAULT_FONT.with_suffix(suffix)
        shutil.copy(source, folder / source.name)
    return folder / bmfont.DEFAULT_FONT.name


def _same(a, b) -> None:
    for name in (*FIELDS, "distance_range", "source"):
        assert getattr(a, name) == getattr(b, name), name
        assert type(getattr(a, name)) is type(getattr(b, name)), name
    assert list(a.glyphs) == list(b.glyphs)
    assert [p.source for p in a.pages] == [p.source for p in b.pages]
    for one, two in zip(a.pages, b.pages, strict=True):
        assert one.pixels.dtype == two.pixels.dtype and np.array_equal(one.pixels, two.pixels)


def test_a_warm_load_reads_the_same_font_back(font_copy):
    first = cached_font(font_copy)
    _same(first, bmfont.load_font(font_copy))
    assert list((font_copy.parent.parent / "cache").glob("bmfont-*.arrays"))
    _same(cached_font(font_copy), first)


def test_a_changed_page_is_loaded_anew(font_copy):
    cached_font(font_copy)
    page = font_copy.with_suffix(".png")
    pixels = bmfont.load_image(page).pixels.copy()
    pixels[:8, :8] = 255
    Image.fromarray(pixels).save(page)
    _same(cached_font(font_copy), bmfont.load_font(font_copy))


def test_a_changed_font_file_is_parsed_anew(font_copy):
    before = cached_font(font_copy).line_height
    text = font_copy.read_text().replace("lineHeight=", "lineHeight=1", 1)
    font_copy.write_text(text)
    font = cached_font(font_copy)
    assert font.line_height != before
    _same(font, bmfont.load_font(font_copy))
