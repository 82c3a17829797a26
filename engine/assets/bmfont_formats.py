"""The three BMFont encodings read into one list of records: the text format (one
``tag key=value ...`` line each), XML (one element each) and binary version 3 (blocks of
fixed-size entries). :mod:`engine.assets.bmfont` builds a font from the records, whichever
encoding they came from, so every check is written once."""

from __future__ import annotations

import re
import struct
import xml.parsers.expat
from collections.abc import Iterator
from dataclasses import dataclass

from engine.assets.xml_guard import parse
from engine.errors import AssetError

Value = str | int | tuple[int, ...]


@dataclass(slots=True)
class Record:
    tag: str
    fields: dict[str, Value]
    where: str  # "line 12", "block 4 (chars) entry 3"


# -- text -----------------------------------------------------------------------------------

_TAG = re.compile(r"\s*([A-Za-z_]\w*)")
_FIELD = re.compile(r'\s+([A-Za-z_]\w*)=("[^"\r\n]*"|[^\s"]*)')


def text_records(text: str, source: str) -> Iterator[Record]:
    first = True
    for lineno, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        tag = _TAG.match(line)
        if tag is None:
            raise AssetError(source, f"line {lineno}: malformed line {line.strip()[:40]!r}")
        if first and tag.group(1) not in ("info", "common"):
            raise AssetError(
                source,
                "not a BMFont file: the text format starts with an 'info' or 'common' line, "
                f"line {lineno} starts with {tag.group(1)[:20]!r} (nor is it XML or binary)",
            )
        first = False
        fields: dict[str, Value] = {}
        pos = tag.end()
        rest = line.rstrip()
        while pos < len(rest):
            field = _FIELD.match(rest, pos)
            if field is None:
                bad = rest[pos:].split()[0]
                raise AssetError(
                    source,
                    f"line {lineno}: malformed {tag.group(1)} line: expected key=value, "
                    f"found {bad[:40]!r}",
                )
            key, value = field.groups()
            fields[key] = value[1:-1] if value.startswith('"') else value
            pos = field.end()
        yield Record(tag.group(1), fields, f"line {lineno}")


# -- XML ------------------------------------------------------------------------------------


def xml_records(data: bytes, source: str) -> list[Record]:
    records: list[Record] = []
    depth = [0]
    parser = xml.parsers.expat.ParserCreate()

    def start(tag: str, attrs: dict[str, str]) -> None:
        depth[0] += 1
        if depth[0] == 1 and tag != "font":
            raise AssetError(
                source, f"line {parser.CurrentLineNumber}: the XML root is <{tag}>, not <font>"
            )
        records.append(Record(tag, dict(attrs), f"line {parser.CurrentLineNumber}"))

    def end(tag: str) -> None:
        depth[0] -= 1

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parse(parser, data, source)
    return records[1:]  # the <font> element itself says nothing


# -- binary (version 3) ---------------------------------------------------------------------

_INFO = struct.Struct("<hBBHB4B2BB")  # then the face name, NUL-terminated
_COMMON = struct.Struct("<5H5B")
_CHAR = struct.Struct("<I4H3hBB")
_KERNING = struct.Struct("<IIh")
_CHAR_KEYS = ("id", "x", "y", "width", "height", "xoffset", "yoffset", "xadvance", "page", "chnl")
_KERNING_KEYS = ("first", "second", "amount")
_BLOCKS = {1: "info", 2: "common", 3: "pages", 4: "chars", 5: "kerning pairs"}


def binary_records(data: bytes, source: str) -> Iterator[Record]:
    if len(data) < 4:
        raise AssetError(source, "truncated binary BMFont: no version byte after 'BMF'")
    if data[3] != 3:
        raise AssetError(source, f"binary BMFont version {data[3]} is not supported (only 3)")
    pos = 4
    page_count = 0
    while pos < len(data):
        if pos + 5 > len(data):
            raise AssetError(source, f"truncated binary BMFont: a block header at byte {pos}")
        kind, size = struct.unpack_from("<BI", data, pos)
        name = _BLOCKS.get(kind)
        where = f"block {kind} ({name}) at byte {pos}"
        if name is None:
            raise AssetError(source, f"block type {kind} at byte {pos} is not a BMFont block")
        body = data[pos + 5 : pos + 5 + size]
        if len(body) < size:
            raise AssetError(
                source,
                f"truncated binary BMFont: {where} says {size} bytes, {len(body)} remain",
            )
        pos += 5 + size
        if kind == 1:
            yield _binary_info(body, source, where)
        elif kind == 2:
            record = _fixed(_COMMON, body, source, where)
            line_height, base, scale_w, scale_h, page_count, _bits, *_channels = record
            fields: dict[str, Value] = {"lineHeight": line_height, "base": base}
            fields.update(scaleW=scale_w, scaleH=scale_h, pages=page_count)
            yield Record("common", fields, where)
        elif kind == 3:
            yield from _binary_pages(body, page_count, source, where)
        else:
            layout = _CHAR if kind == 4 else _KERNING
            if size % layout.size:
                raise AssetError(
                    source,
                    f"{where}: {size} bytes is not a whole number of {layout.size}-byte "
                    "entries (truncated?)",
                )
            for index, values in enumerate(layout.iter_unpack(body)):
                entry = f"{where} entry {index}"
                keys = _CHAR_KEYS if kind == 4 else _KERNING_KEYS
                yield Record(
                    "char" if kind == 4 else "kerning", dict(zip(keys, values, strict=True)), entry
                )


def _fixed(layout: struct.Struct, body: bytes, source: str, where: str) -> tuple[int, ...]:
    if len(body) < layout.size:
        raise AssetError(source, f"{where}: {len(body)} bytes, needs at least {layout.size}")
    return layout.unpack_from(body)


def _binary_info(body: bytes, source: str, where: str) -> Record:
    size, _bits, _charset, _stretch, _aa, *rest = _fixed(_INFO, body, source, where)
    padding, spacing = tuple(rest[0:4]), tuple(rest[4:6])
    name = body[_INFO.size :]
    if b"\0" not in name:
        raise AssetError(source, f"{where}: the face name has no terminating NUL (truncated?)")
    face = name.split(b"\0", 1)[0].decode("utf-8", errors="replace")
    return Record(
        "info", {"face": face, "size": size, "padding": padding, "spacing": spacing}, where
    )


def _binary_pages(body: bytes, count: int, source: str, where: str) -> Iterator[Record]:
    if not body.endswith(b"\0"):
        raise AssetError(source, f"{where}: page names are not NUL-terminated (truncated?)")
    names = body[:-1].split(b"\0")
    if count and len(names) != count:
        raise AssetError(source, f"{where}: {len(names)} page names, common says {count}")
    for index, name in enumerate(names):
        fields: dict[str, Value] = {"id": index, "file": name.decode("utf-8", errors="replace")}
        yield Record("page", fields, f"{where} name {index}")
