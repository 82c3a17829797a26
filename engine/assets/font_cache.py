"""Fonts read back from the asset cache: parsing the default font's 540 text records and
decoding its page costs about 50 ms of a start-up, for the same glyphs every time.

The entry is keyed by the font file's bytes and the source of the modules that parse it;
it records its pages' file names and content hashes, and is rebuilt when a page changed.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

import numpy as np

from engine.assets import bmfont, bmfont_formats, image, registry
from engine.assets import font as font_module
from engine.assets.cache import Arrays, cached_arrays
from engine.assets.font import Font, Glyph
from engine.assets.mesh import ImageData
from engine.assets.paths import resolve_inside

_GLYPH_FIELDS = ("id", "x", "y", "width", "height", "x_offset", "y_offset", "x_advance", "page")
_SOURCES = (bmfont, bmfont_formats, font_module, image, sys.modules[__name__])


def cached_font(path: Path) -> Font:
    """``bmfont.load_font(path)``, from the cache when the same file was loaded before."""
    made: list[Font] = []

    def build() -> Arrays:
        made.append(bmfont.load_font(path))
        return _to_arrays(made[-1], path)

    key = hashlib.sha1(path.read_bytes()).hexdigest()
    arrays = cached_arrays(
        f"bmfont-{path.stem}", key, build, _SOURCES, lambda entry: _pages_unchanged(entry, path)
    )
    font = made[0] if made else _from_arrays(arrays, path)
    registry.track(path, font, lambda: cached_font(path))
    return font


def _digest(path: Path) -> str:
    return hashlib.sha1(path.read_bytes()).hexdigest() if path.is_file() else ""


def _to_arrays(font: Font, path: Path) -> Arrays:
    files = bmfont.parse_bmfont(path).page_files
    arrays: Arrays = {
        "face": np.array(font.face),
        "metrics": np.array([font.size, font.line_height, font.base], np.int64),
        "padding": np.array(font.padding, np.int64),
        "spacing": np.array(font.spacing, np.int64),
        "distance_range": np.array(font.distance_range, np.float64),
        "glyphs": np.array(
            [[getattr(g, f) for f in _GLYPH_FIELDS] for g in font.glyphs.values()], np.int64
        ).reshape(-1, len(_GLYPH_FIELDS)),
        "kerning": np.array(
            [(a, b, amount) for (a, b), amount in font.kerning.items()], np.int64
        ).reshape(-1, 3),
        "page_files": np.array(files),
        "page_digests": np.array([_digest(resolve_inside(path.parent, f, path)) for f in files]),
        "page_sources": np.array([page.source for page in font.pages]),
    }
    for number, page in enumerate(font.pages):
        arrays[f"page{number}"] = page.pixels
    return arrays


def _pages_unchanged(arrays: Arrays, path: Path) -> bool:
    """The entry is whole and every page file still holds what it was made from."""
    names = ("face", "metrics", "padding", "spacing", "distance_range", "glyphs", "kerning")
    if not all(name in arrays for name in (*names, "page_files", "page_digests")):
        return False
    files, digests = arrays["page_files"], arrays["page_digests"]
    if len(files) != len(digests) or any(f"page{n}" not in arrays for n in range(len(files))):
        return False
    return all(
        _digest(resolve_inside(path.parent, str(name), path)) == str(digest)
        for name, digest in zip(files, digests, strict=True)
    )


def _from_arrays(arrays: Arrays, path: Path) -> Font:
    size, line_height, base = (int(v) for v in arrays["metrics"])
    glyphs = {row[0]: Glyph(*row) for row in arrays["glyphs"].tolist()}
    kerning = {(a, b): amount for a, b, amount in arrays["kerning"].tolist()}
    sources = arrays["page_sources"]
    pages = [
        ImageData(np.ascontiguousarray(arrays[f"page{n}"]), str(sources[n]))
        for n in range(len(sources))
    ]
    return Font(
        face=str(arrays["face"]),
        size=size,
        line_height=line_height,
        base=base,
        pages=pages,
        glyphs=glyphs,
        kerning=kerning,
        padding=tuple(int(v) for v in arrays["padding"]),  # type: ignore[arg-type]
        spacing=tuple(int(v) for v in arrays["spacing"]),  # type: ignore[arg-type]
        distance_range=float(arrays["distance_range"]),
        source=str(path),
    )
