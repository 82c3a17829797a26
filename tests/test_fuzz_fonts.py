"""Fuzzing the BMFont loader in its three encodings: a small two-glyph SDF font written as
text (by format_bmfont), as XML and as binary version 3, mutated as text, as XML structure
and as bytes (odd 32-bit values land on block sizes and fields). Each case loads into a
valid font or is an AssetError (see tests/fuzzing.py)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from engine.assets.bmfont import format_bmfont, load_font
from engine.assets.font import Font, Glyph
from engine.assets.mesh import ImageData
from tests.fuzz_checks import check_font, check_font_in_use
from tests.fuzzing import FUZZ, mutated_bytes, mutated_text, mutated_xml, outcome, semantic_text

GLYPHS = {
    65: Glyph(65, 1, 2, 6, 8, 0, 3, 7, 0),
    66: Glyph(66, 8, 2, 5, 8, 1, 3, 6, 0),
}
PAGE = 16


def _font() -> Font:
    page = ImageData(np.full((PAGE, PAGE, 4), 255, np.uint8), "page")
    return Font("Fuzz", 12, 14, 11, [page], GLYPHS, {(65, 66): -1}, distance_range=2.0)


def _xml() -> str:
    chars = "".join(
        f'<char id="{g.id}" x="{g.x}" y="{g.y}" width="{g.width}" height="{g.height}" '
        f'xoffset="{g.x_offset}" yoffset="{g.y_offset}" xadvance="{g.x_advance}" page="0"/>'
        for g in GLYPHS.values()
    )
    return (
        '<?xml version="1.0"?><font><info face="Fuzz" size="12" padding="0,0,0,0"/>'
        f'<common lineHeight="14" base="11" scaleW="{PAGE}" scaleH="{PAGE}" pages="1"/>'
        '<distanceField fieldType="sdf" distanceRange="2"/>'
        f'<pages><page id="0" file="page.png"/></pages><chars count="2">{chars}</chars>'
        '<kernings count="1"><kerning first="65" second="66" amount="-1"/></kernings></font>'
    )


def _binary() -> bytes:
    def block(kind: int, body: bytes) -> bytes:
        return struct.pack("<BI", kind, len(body)) + body

    info = struct.pack("<hBBHB4B2BB", 12, 0, 0, 100, 1, 0, 0, 0, 0, 0, 0, 0) + b"Fuzz\0"
    common = struct.pack("<5H5B", 14, 11, PAGE, PAGE, 1, 0, 0, 4, 4, 4)
    rows = [
        (g.id, g.x, g.y, g.width, g.height, g.x_offset, g.y_offset, g.x_advance, g.page, 15)
        for g in GLYPHS.values()
    ]
    chars = b"".join(struct.pack("<I4H3hBB", *row) for row in rows)
    kerning = struct.pack("<IIh", 65, 66, -1)
    blocks = [block(1, info), block(2, common), block(3, b"page.png\0"), block(4, chars)]
    return b"BMF\x03" + b"".join([*blocks, block(5, kerning)])


def _folder(tmp_path_factory) -> Path:
    folder = tmp_path_factory.getbasetemp() / "fuzz-fnt"
    if not folder.is_dir():
        folder.mkdir()
        Image.new("RGBA", (PAGE, PAGE), (255, 255, 255, 128)).save(folder / "page.png")
    return folder


def _load(folder: Path, data: bytes, blank_pages: bool, check=check_font) -> None:
    path = folder / "case.fnt"
    path.write_bytes(data)
    outcome(lambda: load_font(path, blank_pages=blank_pages), check)


def test_the_seeds_load(tmp_path_factory) -> None:
    folder = _folder(tmp_path_factory)
    seeds = [format_bmfont(_font(), ["page.png"]).encode(), _xml().encode(), _binary()]
    for data in seeds:
        (folder / "seed.fnt").write_bytes(data)
        font = load_font(folder / "seed.fnt")
        check_font(font)
        assert set(font.glyphs) == {65, 66} and font.kern("A", "B") == -1


@FUZZ
@given(data=st.data())
def test_mutated_text_fonts(tmp_path_factory, data: st.DataObject) -> None:
    text = format_bmfont(_font(), ["page.png"])
    _load(_folder(tmp_path_factory), data.draw(mutated_text(text)), data.draw(st.booleans()))


@FUZZ
@given(data=st.data())
def test_mutated_xml_fonts(tmp_path_factory, data: st.DataObject) -> None:
    _load(_folder(tmp_path_factory), data.draw(mutated_xml(_xml())), data.draw(st.booleans()))


@FUZZ
@given(data=st.data())
def test_mutated_binary_fonts(tmp_path_factory, data: st.DataObject) -> None:
    mutated = data.draw(mutated_bytes(_binary()))
    _load(_folder(tmp_path_factory), mutated, data.draw(st.booleans()))


@FUZZ
@given(data=st.data())
def test_semantic_values_in_text_and_xml_fonts(tmp_path_factory, data: st.DataObject) -> None:
    """Numbers set to 0, 1, -1, huge or NaN, and the font then laid out and shown."""
    seed = data.draw(st.sampled_from([format_bmfont(_font(), ["page.png"]), _xml()]))
    mutated = data.draw(semantic_text(seed))
    _load(_folder(tmp_path_factory), mutated, data.draw(st.booleans()), check_font_in_use)
