"""AngelCode BMFont files (text, XML and binary version 3) into :class:`Font`.

The format is told by content, not by extension: binary files start with ``BMF`` and a
version byte (only 3 is read), XML ones with ``<?xml`` or ``<font``, and anything else must
be the text format, whose first line is ``info`` or ``common``. The text format is what
BMFont, Hiero and most tools write: one ``tag key=value ...`` record a line, strings quoted,
Windows or Unix line endings. Counts (``chars count``, ``kernings count``) are not checked,
since Hiero writes ``chars count`` one less than the char lines that follow.

Required: ``info size``, ``common lineHeight`` and ``base``, every ``page``'s ``id`` and
``file``, every ``char``'s ``id x y width height xoffset yoffset xadvance`` (``page``
defaults to 0) and every ``kerning``'s ``first second amount``. Every defect is an
AssetError naming the file and the line (text, XML) or block (binary) and field.

Signed distance fields: BMFont itself has no SDF flag. A font is SDF when

* ``load_font(path, distance_range=N)`` says so (it overrides the file; 0 forces a bitmap
  font). Hiero/ThinMatrix SDF fonts such as ``candara.fnt`` carry no marker and need this:
  their distance range is the spread they were made with (often the ``padding``);
* the file has a ``distanceField fieldType="sdf" distanceRange=N`` record, as
  msdf-bmfont-xml writes and :mod:`engine.assets.fontgen` writes (text or XML);
* or the ``common`` record has ``distanceRange=N``.

Distance is read from the page's alpha channel, 0.5 at the glyph's edge (an SDF page whose
alpha is constant gets its red channel moved there, as some tools store single-channel
fields in RGB); multi-channel (``msdf``) fields are refused, since one channel cannot hold
them.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from engine.assets import registry
from engine.assets.bmfont_formats import Record, binary_records, text_records, xml_records
from engine.assets.font import Font, Glyph
from engine.assets.image import load_image, read_asset_bytes
from engine.assets.limits import check_image_size
from engine.assets.mesh import ImageData
from engine.assets.paths import resolve_inside
from engine.data_dirs import ASSET_DIR
from engine.errors import AssetError

DEFAULT_FONT = ASSET_DIR / "fonts" / "dejavu_sans_sdf.fnt"
_SINGLE_CHANNEL_FIELDS = {"sdf", "psdf", "mtsdf"}


@dataclass(frozen=True, slots=True)
class FontFile:
    """What a BMFont file says: a Font's fields without its images, plus the page files
    (relative to the font file, by page id) and the atlas size the glyphs were cut from."""

    face: str
    size: int
    line_height: int
    base: int
    scale_w: int
    scale_h: int
    page_files: tuple[str, ...]
    glyphs: dict[int, Glyph]
    kerning: dict[tuple[int, int], int]
    padding: tuple[int, int, int, int] = (0, 0, 0, 0)
    spacing: tuple[int, int] = (0, 0)
    distance_range: float = 0.0
    source: str = ""
    format: str = "text"  # "text", "xml" or "binary"


def load_font(
    path: str | Path, distance_range: float | None = None, blank_pages: bool = False
) -> Font:
    """Parse a BMFont file and load its page images (beside it); ``distance_range`` makes it
    an SDF font with that range in atlas pixels (see the module's notes). A page image that
    is not there is an error, unless ``blank_pages``: then it is a white page of the size
    the file gives, so the text's layout can still be looked at (each glyph its box)."""
    path = Path(path)
    parsed = parse_bmfont(path)
    if distance_range is not None and not (math.isfinite(distance_range) and distance_range >= 0):
        raise ValueError(f"distance_range must be a number >= 0, got {distance_range!r}")
    sdf_range = parsed.distance_range if distance_range is None else float(distance_range)
    pages = []
    for page_id, name in enumerate(parsed.page_files):
        target = resolve_inside(path.parent, name, path)
        if not target.is_file():
            if blank_pages and parsed.scale_w > 0 and parsed.scale_h > 0:
                check_image_size(parsed.scale_w, parsed.scale_h, f"{path} (page {page_id})")
                white = np.full((parsed.scale_h, parsed.scale_w, 4), 255, np.uint8)
                pages.append(ImageData(white, f"{path} (page {page_id}, blank)"))
                continue
            raise AssetError(path, f"page {page_id}: image {name!r} not found at {target}")
        image = load_image(target)
        pages.append(_distance_in_alpha(image) if sdf_range else image)
    for glyph in parsed.glyphs.values():
        page = pages[glyph.page]
        if glyph.x + glyph.width > page.width or glyph.y + glyph.height > page.height:
            raise AssetError(
                path,
                f"char {glyph.id}: its cut (x={glyph.x}, y={glyph.y}, {glyph.width}x"
                f"{glyph.height}) lies outside page {glyph.page} ({page.width}x{page.height})",
            )
    font = Font(
        face=parsed.face,
        size=parsed.size,
        line_height=parsed.line_height,
        base=parsed.base,
        pages=pages,
        glyphs=parsed.glyphs,
        kerning=parsed.kerning,
        padding=parsed.padding,
        spacing=parsed.spacing,
        distance_range=sdf_range,
        source=str(path),
    )
    registry.track(path, font, lambda: load_font(path, distance_range, blank_pages))
    return font


def _distance_in_alpha(image: ImageData) -> ImageData:
    """An SDF page whose alpha is all one value keeps its distance in red (as some tools
    write single-channel fields): copy it to alpha, where the GUI pass reads it."""
    pixels = image.pixels
    alpha, red = pixels[..., 3], pixels[..., 0]
    if alpha.min() != alpha.max() or red.min() == red.max():
        return image
    moved = pixels.copy()
    moved[..., 3] = red
    return ImageData(moved, image.source)


@functools.lru_cache(maxsize=1)
def default_font() -> Font:
    """The engine's own font: DejaVu Sans as a signed distance field (printable ASCII and
    some Latin-1), made by :mod:`engine.assets.fontgen`. One shared object: don't modify.
    Read back from the asset cache on a warm start (:mod:`engine.assets.font_cache`)."""
    from engine.assets.font_cache import cached_font  # it builds on this module

    return cached_font(DEFAULT_FONT)


def parse_bmfont(path: str | Path) -> FontFile:
    """Read a BMFont file of any of the three formats, without its page images."""
    return parse_bmfont_bytes(read_asset_bytes(path, "font file"), str(path))


def parse_bmfont_bytes(data: bytes, source: str) -> FontFile:
    """:func:`parse_bmfont` of bytes already read; ``source`` names them in errors."""
    if not data.strip():
        raise AssetError(source, "font file is empty")
    if data.startswith(b"BMF"):
        return _build(binary_records(data, source), source, "binary")
    head = data.removeprefix(b"\xef\xbb\xbf").lstrip()
    if head.startswith((b"<?xml", b"<font")):
        return _build(xml_records(data, source), source, "xml")
    if b"\0" in data[:4096]:
        raise AssetError(source, "not a BMFont file (neither text, XML nor binary 'BMF')")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = data.decode("latin-1")  # old BMFont files write face names in a code page
    return _build(text_records(text, source), source, "text")


# -- records into a FontFile ----------------------------------------------------------------


def _int(record: Record, key: str, source: str, default: int | None = None) -> int:
    value = record.fields.get(key)
    if value is None:
        if default is not None:
            return default
        raise AssetError(source, f"{record.where}: {record.tag} has no {key!r}")
    if isinstance(value, int):
        return value
    try:
        return int(str(value).strip())
    except ValueError:
        raise AssetError(
            source, f"{record.where}: {record.tag} {key}={value!r} is not an integer"
        ) from None


def _ints(record: Record, key: str, count: int, source: str) -> tuple[int, ...]:
    value = record.fields.get(key)
    if value is None:
        return (0,) * count
    if isinstance(value, tuple):
        return value
    parts = str(value).split(",")
    try:
        numbers = tuple(int(part) for part in parts)
    except ValueError:
        numbers = ()
    if len(numbers) != count:
        raise AssetError(
            source,
            f"{record.where}: {record.tag} {key}={value!r} is not {count} comma-separated integers",
        )
    return numbers


def _number(record: Record, key: str, source: str) -> float:
    value = record.fields[key]
    try:
        number = float(value) if not isinstance(value, tuple) else math.nan
    except ValueError:
        number = math.nan
    if not (math.isfinite(number) and number >= 0):
        raise AssetError(
            source, f"{record.where}: {record.tag} {key}={value!r} is not a number >= 0"
        )
    return number


def _build(records: Iterator[Record] | Sequence[Record], source: str, form: str) -> FontFile:
    single: dict[str, Record] = {}
    pages: dict[int, tuple[str, Record]] = {}
    glyphs: dict[int, Glyph] = {}
    kerning: dict[tuple[int, int], int] = {}
    glyph_where: dict[int, str] = {}
    for record in records:
        tag = record.tag
        if tag in ("info", "common", "distanceField"):
            if tag in single:
                raise AssetError(
                    source,
                    f"{record.where}: a second {tag} (the first is at {single[tag].where})",
                )
            single[tag] = record
        elif tag == "page":
            page_id = _int(record, "id", source)
            name = record.fields.get("file")
            if not isinstance(name, str) or not name.strip():
                raise AssetError(source, f"{record.where}: page has no 'file'")
            if page_id in pages:
                raise AssetError(source, f"{record.where}: page id {page_id} given twice")
            pages[page_id] = (name, record)
        elif tag == "char":
            glyph = Glyph(
                id=_int(record, "id", source),
                x=_int(record, "x", source),
                y=_int(record, "y", source),
                width=_int(record, "width", source),
                height=_int(record, "height", source),
                x_offset=_int(record, "xoffset", source),
                y_offset=_int(record, "yoffset", source),
                x_advance=_int(record, "xadvance", source),
                page=_int(record, "page", source, default=0),
            )
            if min(glyph.x, glyph.y, glyph.width, glyph.height, glyph.page) < 0:
                raise AssetError(source, f"{record.where}: char {glyph.id} has a negative cut")
            glyphs[glyph.id] = glyph
            glyph_where[glyph.id] = record.where
        elif tag == "kerning":
            pair = (_int(record, "first", source), _int(record, "second", source))
            kerning[pair] = _int(record, "amount", source)
        # chars, kernings (counts), pages (the XML wrapper) and unknown tags say nothing needed

    if "info" not in single:
        raise AssetError(source, "no 'info' record (the font's face and size)")
    if "common" not in single:
        raise AssetError(source, "no 'common' record (lineHeight, base, scaleW, scaleH)")
    info, common = single["info"], single["common"]
    if sorted(pages) != list(range(len(pages))):
        raise AssetError(source, f"page ids {sorted(pages)} are not 0..{len(pages) - 1}")
    for glyph in glyphs.values():
        if glyph.page >= len(pages):
            raise AssetError(
                source,
                f"{glyph_where[glyph.id]}: char {glyph.id} is on page {glyph.page}, but the "
                f"font has {len(pages)} page(s)",
            )
    face = info.fields.get("face", "")
    line_height = _int(common, "lineHeight", source)
    if line_height < 0:  # lines would climb up the page over each other
        raise AssetError(source, f"common lineHeight is negative ({line_height})")
    padding = _ints(info, "padding", 4, source)
    if form == "text" and "outline" not in info.fields and any(padding):
        glyphs = _without_padded_advances(glyphs, padding)
    return FontFile(
        face=face if isinstance(face, str) else "",
        size=abs(_int(info, "size", source)),  # negative: BMFont's "match char height"
        line_height=line_height,
        base=_int(common, "base", source),
        scale_w=_int(common, "scaleW", source, default=0),
        scale_h=_int(common, "scaleH", source, default=0),
        page_files=tuple(pages[i][0] for i in range(len(pages))),
        glyphs=glyphs,
        kerning=kerning,
        padding=padding,  # type: ignore[arg-type]
        spacing=_ints(info, "spacing", 2, source),  # type: ignore[arg-type]
        distance_range=_distance_range(single, source),
        source=source,
        format=form,
    )


def _without_padded_advances(glyphs: dict[int, Glyph], padding) -> dict[int, Glyph]:
    """Hiero (whose info line has no ``outline`` field, as BMFont's and ours do) counts a
    glyph's padding in its ``xadvance``: taken back out, as ThinMatrix's loader does, or
    its padded fonts set text far too loose."""
    extra = padding[1] + padding[3]
    return {i: dataclasses.replace(g, x_advance=g.x_advance - extra) for i, g in glyphs.items()}


def _distance_range(single: dict[str, Record], source: str) -> float:
    field = single.get("distanceField")
    if field is not None:
        kind = str(field.fields.get("fieldType", "sdf")).lower()
        if kind not in _SINGLE_CHANNEL_FIELDS:
            raise AssetError(
                source,
                f"{field.where}: distanceField fieldType={kind!r} is not supported "
                f"(only {', '.join(sorted(_SINGLE_CHANNEL_FIELDS))}: distance in alpha)",
            )
        if "distanceRange" not in field.fields:
            raise AssetError(source, f"{field.where}: distanceField has no 'distanceRange'")
        return _number(field, "distanceRange", source)
    common = single["common"]
    if "distanceRange" in common.fields:
        return _number(common, "distanceRange", source)
    return 0.0


# -- writing --------------------------------------------------------------------------------


def format_bmfont(font: Font, page_files: Sequence[str]) -> str:
    """``font`` as a BMFont text file whose pages are ``page_files`` (one per page, beside
    it); an SDF font gets a ``distanceField`` record so :func:`load_font` knows its range."""
    if len(page_files) != len(font.pages):
        raise ValueError(f"{len(font.pages)} page(s) but {len(page_files)} file name(s)")
    width = font.pages[0].width if font.pages else 0
    height = font.pages[0].height if font.pages else 0
    padding = ",".join(map(str, font.padding))
    spacing = ",".join(map(str, font.spacing))
    lines = [
        f'info face="{font.face}" size={font.size} bold=0 italic=0 charset="" unicode=1 '
        f"stretchH=100 smooth=1 aa=1 padding={padding} spacing={spacing} outline=0",
        f"common lineHeight={font.line_height} base={font.base} scaleW={width} "
        f"scaleH={height} pages={len(font.pages)} packed=0 alphaChnl=0 redChnl=4 "
        "greenChnl=4 blueChnl=4",
    ]
    if font.sdf:
        lines.append(f'distanceField fieldType="sdf" distanceRange={font.distance_range:g}')
    lines += [f'page id={i} file="{name}"' for i, name in enumerate(page_files)]
    lines.append(f"chars count={len(font.glyphs)}")
    for g in sorted(font.glyphs.values(), key=lambda glyph: glyph.id):
        lines.append(
            f"char id={g.id} x={g.x} y={g.y} width={g.width} height={g.height} "
            f"xoffset={g.x_offset} yoffset={g.y_offset} xadvance={g.x_advance} "
            f"page={g.page} chnl=15"
        )
    if font.kerning:
        lines.append(f"kernings count={len(font.kerning)}")
        for (first, second), amount in sorted(font.kerning.items()):
            lines.append(f"kerning first={first} second={second} amount={amount}")
    return "\n".join(lines) + "\n"
