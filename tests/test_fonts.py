"""BMFont files in all three formats, their refusals, the SDF generator and the default font
(no GL: fonts are data until the GUI pass uploads their pages)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageDraw

from engine.assets.bmfont import (
    DEFAULT_FONT,
    default_font,
    format_bmfont,
    load_font,
    parse_bmfont,
    parse_bmfont_bytes,
)
from engine.assets.font import Glyph
from engine.assets.fontgen import (
    PRINTABLE_ASCII,
    distance_alpha,
    generate_font,
    main,
    signed_distance,
)
from engine.cli import run_cli
from engine.errors import AssetError
from tests.conftest import require_testdata
from tests.helpers import dejavu_font


def _medium(ext: str) -> Path:
    return require_testdata() / "fonts" / "bmfont_rs" / f"medium.{ext}"


# -- the three formats ----------------------------------------------------------------------


def test_text_xml_and_binary_files_of_one_font_parse_the_same():
    text, xml, binary = (parse_bmfont(_medium(ext)) for ext in ("txt", "xml", "bin"))
    assert (text.format, xml.format, binary.format) == ("text", "xml", "binary")
    assert len(text.glyphs) == 191
    assert len(text.kerning) == 91
    for other in (xml, binary):
        assert other.glyphs == text.glyphs
        assert other.kerning == text.kerning
        assert (other.face, other.size, other.line_height, other.base) == ("Arial", 32, 32, 26)
        assert (other.scale_w, other.scale_h) == (256, 256)
        assert other.page_files == ("sheet_0.png", "sheet_1.png")
        assert (other.padding, other.spacing) == ((0, 0, 0, 0), (1, 1))
    assert text.glyphs[32] == Glyph(32, 155, 75, 3, 1, -1, 31, 8, 0)
    assert text.glyphs[36] == Glyph(36, 124, 53, 15, 23, 0, 5, 15, 0)
    assert text.kerning[(32, 65)] == -2
    assert text.kerning[(89, 101)] == -3
    assert text.distance_range == 0.0


def test_a_font_whose_page_images_are_missing_is_refused_by_name():
    with pytest.raises(AssetError) as info:
        load_font(_medium("txt"))
    assert "medium.txt" in str(info.value)
    assert "page 0" in str(info.value) and "sheet_0.png" in str(info.value)


def test_candara_loads_with_its_page_and_windows_line_endings():
    path = require_testdata() / "fonts" / "thinmatrix" / "candara.fnt"
    assert b"\r\n" in path.read_bytes()
    font = load_font(path, distance_range=8)
    assert (font.face, font.size, font.line_height, font.base) == ("Candara", 63, 94, 53)
    assert font.padding == (8, 8, 8, 8)
    # The file says "chars count=95" and has 96 char lines (32..127): Hiero's count.
    assert len(font.glyphs) == 96
    assert set(font.glyphs) == set(range(32, 128))
    # Hiero counts the padding (8 + 8) in xadvance (30, 55, 48 in the file): taken out.
    assert font.glyphs[32] == Glyph(32, 0, 0, 0, 0, 0, 53, 14, 0)
    assert font.glyphs[65] == Glyph(65, 230, 325, 56, 58, -8, 4, 39, 0)
    assert font.glyphs[95] == Glyph(95, 74, 479, 50, 22, -8, 56, 32, 0)
    assert len(font.pages) == 1 and (font.pages[0].width, font.pages[0].height) == (512, 512)
    assert font.sdf and font.distance_range == 8
    assert font.source == str(path)
    assert not load_font(path).sdf  # Hiero's SDF fonts say nothing of it themselves


# -- writing and the distance-range marker --------------------------------------------------


def _page(folder: Path, name: str = "page.png", size: int = 64) -> None:
    Image.new("RGBA", (size, size), (255, 255, 255, 0)).save(folder / name)


GOOD = (
    'info face="Test Face" size=16 padding=1,2,3,4 spacing=1,1\r\n'
    "common lineHeight=20 base=15 scaleW=64 scaleH=64 pages=1\r\n"
    'page id=0 file="page.png"\r\n'
    "chars count=1\r\n"
    "char id=65 x=1 y=2 width=10 height=12 xoffset=0 yoffset=3 xadvance=11 page=0\r\n"
    "char id=66 x=12 y=2 width=9 height=12 xoffset=1 yoffset=3 xadvance=10\r\n"
    "kernings count=1\r\n"
    "kerning first=65 second=66 amount=-1\r\n"
)


def test_a_written_font_reads_back_the_same(tmp_path: Path):
    _page(tmp_path)
    (tmp_path / "a.fnt").write_text(GOOD, newline="")
    font = load_font(tmp_path / "a.fnt", distance_range=4)
    assert font.face == "Test Face" and font.padding == (1, 2, 3, 4)
    assert font.glyphs[66].page == 0 and font.kern("A", "B") == -1
    again = parse_bmfont_bytes(format_bmfont(font, ["page.png"]).encode(), "<written>")
    assert again.glyphs == font.glyphs and again.kerning == font.kerning
    assert (again.face, again.size, again.line_height, again.base) == ("Test Face", 16, 20, 15)
    assert again.distance_range == 4  # written as a distanceField record


@pytest.mark.parametrize(
    "record",
    ['distanceField fieldType="sdf" distanceRange=6', "common distanceRange=6"],
)
def test_the_file_can_say_it_is_a_distance_field(tmp_path: Path, record: str):
    _page(tmp_path)
    text = GOOD
    if record.startswith("common"):
        text = text.replace("pages=1", "pages=1 distanceRange=6")
    else:
        text = text.replace("page id=0", record + "\npage id=0")
    (tmp_path / "a.fnt").write_text(text)
    assert load_font(tmp_path / "a.fnt").distance_range == 6
    assert load_font(tmp_path / "a.fnt", distance_range=0).distance_range == 0


def test_an_sdf_page_with_its_distance_in_rgb_gets_it_in_alpha(tmp_path: Path):
    pixels = np.zeros((64, 64, 4), np.uint8)
    pixels[..., :3] = np.arange(64, dtype=np.uint8)[None, :, None] * 4
    pixels[..., 3] = 255
    Image.fromarray(pixels, "RGBA").save(tmp_path / "page.png")
    (tmp_path / "a.fnt").write_text(GOOD)
    assert (load_font(tmp_path / "a.fnt").pages[0].pixels[..., 3] == 255).all()
    moved = load_font(tmp_path / "a.fnt", distance_range=4).pages[0].pixels
    assert np.array_equal(moved[..., 3], pixels[..., 0])


# -- refusals -------------------------------------------------------------------------------


def _lines_without(text: str, old: str, new: str = "") -> str:
    assert old in text
    return text.replace(old, new, 1)


BAD_TEXT = {
    "no lineHeight": (_lines_without(GOOD, "lineHeight=20 "), ["lineHeight", "line 2"]),
    "char without id": (_lines_without(GOOD, "char id=66 ", "char "), ["'id'", "line 6"]),
    "no info": (_lines_without(GOOD, GOOD.splitlines(True)[0]), ["info"]),
    "not a number": (_lines_without(GOOD, "x=12", "x=twelve"), ["line 6", "x='twelve'"]),
    "malformed line": (_lines_without(GOOD, "xadvance=10", "xadvance=10 junk"), ["line 6"]),
    "unclosed quote": (_lines_without(GOOD, 'file="page.png"', 'file="page.png'), ["line 3"]),
    "bad padding": (_lines_without(GOOD, "padding=1,2,3,4", "padding=1,2"), ["padding"]),
    "kerning without amount": (_lines_without(GOOD, " amount=-1", ""), ["line 8", "amount"]),
    "char on a missing page": (
        _lines_without(GOOD, "page=0\r", "page=3\r"),
        ["line 5: char 65 is on page 3"],
    ),
    "gap in page ids": (_lines_without(GOOD, "page id=0", "page id=1"), ["page ids"]),
    "page without file": (_lines_without(GOOD, ' file="page.png"'), ["line 3", "file"]),
    "msdf": (
        _lines_without(GOOD, "page id", 'distanceField fieldType="msdf" distanceRange=4\npage id'),
        ["msdf", "line 3"],
    ),
    "unknown format": ("hello there\nthis is no font\n", ["not a BMFont"]),
    "empty": ("", ["empty"]),
}


@pytest.mark.parametrize("case", sorted(BAD_TEXT))
def test_broken_text_files_are_refused_naming_file_and_line(tmp_path: Path, case: str):
    text, expected = BAD_TEXT[case]
    _page(tmp_path)
    path = tmp_path / "broken.fnt"
    path.write_text(text, newline="")
    with pytest.raises(AssetError) as info:
        load_font(path)
    message = str(info.value)
    assert str(path) in message
    for part in expected:
        assert part in message, f"{part!r} not in {message!r}"


def test_a_missing_page_image_is_refused(tmp_path: Path):
    path = tmp_path / "a.fnt"
    path.write_text(GOOD)
    with pytest.raises(AssetError, match=r"a\.fnt: page 0: image 'page\.png' not found"):
        load_font(path)


def test_a_page_outside_the_font_folder_is_refused(tmp_path: Path):
    path = tmp_path / "a.fnt"
    path.write_text(GOOD.replace("page.png", "../page.png"))
    with pytest.raises(AssetError, match="refuses file reference"):
        load_font(path)


def test_a_glyph_beyond_its_page_is_refused(tmp_path: Path):
    _page(tmp_path, size=16)
    path = tmp_path / "a.fnt"
    path.write_text(GOOD)
    with pytest.raises(AssetError, match=r"char 66: .* outside page 0 \(16x16\)"):
        load_font(path)


XML = """<?xml version="1.0"?>
<font>
  <info face="X" size="16"/>
  <common lineHeight="20" base="15" scaleW="64" scaleH="64" pages="1"/>
  <pages><page id="0" file="page.png"/></pages>
  <chars count="1">
    <char id="65" x="1" y="2" width="10" height="12" xoffset="0" yoffset="3" xadvance="11"/>
  </chars>
</font>
"""


def test_xml_fonts_load_and_broken_ones_name_the_line(tmp_path: Path):
    _page(tmp_path)
    path = tmp_path / "a.xml"
    path.write_text(XML)
    assert load_font(path).glyphs[65] == Glyph(65, 1, 2, 10, 12, 0, 3, 11, 0)
    path.write_text(XML.replace('width="10" ', ""))
    with pytest.raises(AssetError, match=r"a\.xml: line 7: char has no 'width'"):
        load_font(path)
    path.write_text(XML.replace("</chars>", ""))
    with pytest.raises(AssetError, match=r"a\.xml: line \d+: malformed XML"):
        load_font(path)
    path.write_text(XML.replace("<font>", "<fnt>").replace("</font>", "</fnt>"))
    with pytest.raises(AssetError, match="line 2: the XML root is <fnt>"):
        load_font(path)


def _binary(chars: list[tuple[int, ...]], pages: tuple[str, ...] = ("page.png",)) -> bytes:
    def block(kind: int, body: bytes) -> bytes:
        return struct.pack("<BI", kind, len(body)) + body

    info = struct.pack("<hBBHB4B2BB", 16, 0xC0, 0, 100, 1, 1, 2, 3, 4, 1, 1, 0) + b"Bin\0"
    common = struct.pack("<5H5B", 20, 15, 64, 64, len(pages), 0, 0, 4, 4, 4)
    names = b"".join(name.encode() + b"\0" for name in pages)
    char_rows = b"".join(struct.pack("<I4H3hBB", *c) for c in chars)
    kerning = struct.pack("<IIh", 65, 66, -1)
    return b"BMF\x03" + b"".join(
        [block(1, info), block(2, common), block(3, names), block(4, char_rows), block(5, kerning)]
    )


def test_binary_fonts_load_and_truncated_ones_are_refused(tmp_path: Path):
    _page(tmp_path)
    chars = [(65, 1, 2, 10, 12, 0, 3, 11, 0, 15), (66, 12, 2, 9, 12, 1, 3, 10, 0, 15)]
    path = tmp_path / "a.fnt"
    data = _binary(chars)
    path.write_bytes(data)
    font = load_font(path)
    assert (font.face, font.size, font.padding, font.spacing) == ("Bin", 16, (1, 2, 3, 4), (1, 1))
    assert font.glyphs[66] == Glyph(66, 12, 2, 9, 12, 1, 3, 10, 0)
    assert font.kerning == {(65, 66): -1}
    for cut in (3, 9, 30, len(data) - 4):
        path.write_bytes(data[:cut])
        with pytest.raises(AssetError, match=r"a\.fnt: .*(truncated|version)") as info:
            load_font(path)
        assert "byte" in str(info.value) or "version" in str(info.value)
    path.write_bytes(b"BMF\x02" + data[4:])
    with pytest.raises(AssetError, match="version 2 is not supported"):
        load_font(path)
    path.write_bytes(data + struct.pack("<BI", 9, 0))
    with pytest.raises(AssetError, match="block type 9"):
        load_font(path)


def test_truncated_real_binary_is_refused():
    data = _medium("bin").read_bytes()
    with pytest.raises(AssetError, match=r"medium\.bin: truncated binary BMFont: block 4"):
        parse_bmfont_bytes(data[:1000], "medium.bin")


def test_an_image_is_not_a_font(tmp_path: Path):
    _page(tmp_path)
    with pytest.raises(AssetError, match=r"page\.png: not a BMFont"):
        load_font(tmp_path / "page.png")
    with pytest.raises(AssetError, match="font file not found"):
        load_font(tmp_path / "none.fnt")


# -- the distance field ---------------------------------------------------------------------


def test_the_signed_distance_of_a_disc_matches_the_analytic_one():
    size, radius, centre = 96, 20.0, (47.3, 48.6)
    ys, xs = np.mgrid[0:size, 0:size] + 0.5
    exact = np.hypot(xs - centre[0], ys - centre[1]) - radius
    field = signed_distance(exact <= 0, limit=12)
    near = np.abs(exact) < 11
    assert np.abs(field - exact)[near].max() < 1.0
    assert field[np.abs(exact) > 14].min() >= -12 and np.abs(field).max() == 12
    assert field[48, 47] == -12  # the centre is deep inside: clamped


def test_the_signed_distance_of_a_square_matches_the_analytic_one():
    ys, xs = np.mgrid[0:64, 0:64] + 0.5
    dx, dy = np.abs(xs - 32) - 10, np.abs(ys - 32) - 10
    outside = np.hypot(np.maximum(dx, 0), np.maximum(dy, 0))
    exact = outside + np.minimum(np.maximum(dx, dy), 0)
    field = signed_distance(exact <= 0, limit=16)
    assert np.abs(field - exact)[np.abs(exact) < 15].max() < 1.0


def test_an_oversampled_disc_becomes_alpha_that_decodes_to_its_distance():
    k, spread, size = 8, 6, 40  # final pixels
    drawing = Image.new("L", (size * k, size * k), 0)
    cx, cy, r = 20.0, 19.5, 11.0  # final pixels
    box = [(cx - r) * k, (cy - r) * k, (cx + r) * k - 1, (cy + r) * k - 1]
    ImageDraw.Draw(drawing).ellipse(box, fill=255)
    alpha = distance_alpha(np.asarray(drawing), k, spread)
    assert alpha.shape == (size, size) and alpha.dtype == np.uint8
    decoded = (0.5 - alpha / 255.0) * 2 * spread
    ys, xs = np.mgrid[0:size, 0:size] + 0.5
    exact = np.hypot(xs - cx, ys - cy) - r
    near = np.abs(exact) < spread - 1
    assert np.abs(decoded - exact)[near].max() < 1.0
    assert np.abs(decoded - exact)[near].mean() < 0.25


# -- the generator --------------------------------------------------------------------------


def test_fontgen_writes_a_pair_that_load_font_reads_back(tmp_path: Path, capsys):
    chars = "AVTo?gé"
    code = run_cli(
        main,
        "fontgen",
        [str(dejavu_font()), "--size", "24", "--out", str(tmp_path), "--chars", chars],
    )
    assert code == 0, capsys.readouterr().err
    assert "dejavusans_sdf.fnt" in capsys.readouterr().out
    font = load_font(tmp_path / "dejavusans_sdf.fnt")
    made = generate_font(dejavu_font(), 24, chars=chars, cache=False)
    assert font.glyphs == made.glyphs and font.kerning == made.kerning
    assert set(font.glyphs) == set(map(ord, " " + chars))
    assert font.sdf and font.distance_range == made.distance_range == 6  # 2 * spread 3
    assert np.array_equal(font.pages[0].pixels, made.pages[0].pixels)
    assert (font.face, font.size, font.line_height) == ("DejaVu Sans", 24, made.line_height)
    assert font.kern("A", "V") < 0
    a = font.glyphs[ord("A")]
    cut = font.pages[0].pixels[a.y : a.y + a.height, a.x : a.x + a.width, 3]
    # The margin's outer pixels lie a spread from the ink, less half a pixel at most.
    edges = np.concatenate([cut[0], cut[-1], cut[:, 0], cut[:, -1]])
    assert edges.max() <= 255 * 0.5 / 6 + 1
    assert cut.max() > 128  # inside the stems, past the edge's 0.5
    assert (font.pages[0].pixels[..., :3] == 255).all()


def test_fontgen_makes_bitmap_fonts_and_refuses_what_is_no_font(tmp_path: Path, capsys):
    code = run_cli(
        main,
        "fontgen",
        [str(dejavu_font()), "--size", "12", "--out", str(tmp_path), "--no-sdf", "--chars", "ab"],
    )
    assert code == 0
    font = load_font(tmp_path / "dejavusans.fnt")
    assert not font.sdf and set(font.glyphs) == {32, 97, 98}
    capsys.readouterr()
    bogus = tmp_path / "bogus.ttf"
    bogus.write_bytes(b"not a font")
    assert run_cli(main, "fontgen", [str(bogus), "--size", "12", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("fontgen: error: ") and "bogus.ttf" in err and err.count("\n") == 1
    assert run_cli(main, "fontgen", [str(bogus), "--out", str(tmp_path)]) == 2


def test_generated_fonts_come_back_from_the_cache(tmp_path: Path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    first = generate_font(dejavu_font(), 16, chars="AV")
    assert list(tmp_path.glob("font-dejavusans-16-*.arrays"))
    second = generate_font(dejavu_font(), 16, chars="AV")
    assert second.glyphs == first.glyphs and second.kerning == first.kerning
    assert np.array_equal(second.pages[0].pixels, first.pages[0].pixels)
    assert (second.face, second.distance_range, second.padding) == (
        first.face,
        first.distance_range,
        first.padding,
    )


def test_the_default_font_has_every_printable_ascii_glyph():
    font = default_font()
    assert default_font() is font
    assert font.source == str(DEFAULT_FONT)
    assert set(map(ord, PRINTABLE_ASCII)) <= set(font.glyphs)
    assert {ord(c) for c in "éüßÑ"} <= set(font.glyphs)
    assert font.sdf and font.distance_range == 12
    assert (font.face, font.size) == ("DejaVu Sans", 48)
    page = font.pages[0]
    assert page.width <= 512 and page.height <= 512
    assert font.glyph("\u4e2d") == font.glyphs[ord("?")]  # what the font lacks falls back
    assert font.kern("A", "V") < 0
    assert (DEFAULT_FONT.parent / "DejaVu-LICENSE.txt").is_file()


@pytest.mark.parametrize("size", [0, -16])
def test_a_font_of_size_zero_or_negative_is_shown_by_the_viewer(tmp_path: Path, size: int):
    """BMFont allows size=0 (an empty font) and negative sizes (point sizes in some tools):
    the viewer's labels take their height from the font's scale, not a division by it."""
    from engine.components import TextLabel
    from engine.font_viewer import build_font_scene
    from engine.gui.text_layout import layout_text
    from engine.testing import make_world

    _page(tmp_path)
    (tmp_path / "z.fnt").write_text(GOOD.replace("size=16", f"size={size}"), newline="")
    font = load_font(tmp_path / "z.fnt")

    class Scene:
        world = make_world()

    build_font_scene(Scene, font, "AB")
    assert Scene.world.get_component(TextLabel)
    assert layout_text(font, "AB", 20.0)[3].width > 0


def test_a_negative_line_height_is_refused_by_name(tmp_path: Path):
    """Found by the semantic fuzz profile: the viewer's rows then had negative heights."""
    _page(tmp_path)
    (tmp_path / "n.fnt").write_text(GOOD.replace("lineHeight=20", "lineHeight=-1"), newline="")
    with pytest.raises(AssetError, match="lineHeight is negative"):
        load_font(tmp_path / "n.fnt")
