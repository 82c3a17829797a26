"""Text laid out in a font: glyph rectangles and texture cuts from a string, in pixels.

A cursor starts at the top left of the first line; each glyph's cut is placed at the cursor
plus its ``x_offset, y_offset``, then the cursor moves on by its ``x_advance`` plus the
kerning with the next glyph, everything scaled by ``size_px / font.size``. Lines are
``line_height * line_spacing`` apart. ``max_width`` wraps lines at spaces (the spaces at a
break are dropped; a word wider than the line keeps a line of its own); ``"\\n"`` always
breaks. Each line is aligned on its own, within the widest line. A character the font lacks
takes ``font.glyph``'s fallback; with no fallback at all it is left out. Glyphs with no
area (a space) move the cursor but get no rectangle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.assets.font import Font, Glyph

ALIGNS = ("left", "centre", "right")
_ALIGN_ALIASES = {"center": "centre", "middle": "centre"}


def normal_align(align: str) -> str:
    name = _ALIGN_ALIASES.get(align, align)
    if name not in ALIGNS:
        raise ValueError(f"unknown text align {align!r}; expected one of {ALIGNS}")
    return name


def font_scale(font: Font, size_px: float) -> float:
    """Window pixels per font pixel at ``size_px`` (BMFont's negative sizes count as their
    magnitude)."""
    return float(size_px) / abs(font.size) if font.size else 1.0


@dataclass(frozen=True, slots=True)
class TextBounds:
    """The laid-out block: ``width`` of its widest line (to the advance of its last visible
    glyph; spaces at a line's end do not count), ``height`` of all its lines, and how many
    lines there are."""

    width: float
    height: float
    lines: int


def _glyphs(font: Font, text: str) -> list[Glyph]:
    out = []
    for char in text:
        glyph = font.glyph(char)
        if glyph is not None:
            out.append(glyph)
    return out


def _advances(font: Font, glyphs: list[Glyph]) -> list[float]:
    """Font-pixel advance of each glyph: its x_advance plus the kerning with the next."""
    kerning = font.kerning
    out = [float(g.x_advance) for g in glyphs]
    if kerning:
        for i in range(len(glyphs) - 1):
            out[i] += kerning.get((glyphs[i].id, glyphs[i + 1].id), 0)
    return out


def _width(font: Font, glyphs: list[Glyph]) -> float:
    """Advance width of a run in font pixels, to its last glyph that is not a space."""
    end = len(glyphs)
    while end and glyphs[end - 1].id == 32:
        end -= 1
    if not end:
        return 0.0
    return float(sum(_advances(font, glyphs[:end])))


def _wrap(font: Font, paragraph: str, limit: float | None) -> list[list[Glyph]]:
    """A paragraph's lines (each a glyph run) when no line may pass ``limit`` font pixels."""
    if limit is None:
        return [_glyphs(font, paragraph)]
    lines: list[list[Glyph]] = []
    line: list[Glyph] = []
    spaces: list[Glyph] = []
    word: list[Glyph] = []

    def place_word() -> None:
        nonlocal line, spaces
        if line and _width(font, line + spaces + word) > limit:
            lines.append(line)
            line = list(word)
        else:
            line = line + spaces + word
        spaces = []

    for char in paragraph:
        glyph = font.glyph(char)
        if glyph is None:
            continue
        if char == " ":
            if word:
                place_word()
                word = []
            spaces.append(glyph)
        else:
            word.append(glyph)
    if word:
        place_word()
    lines.append(line + spaces)
    return lines


def layout_text(
    font: Font,
    text: str,
    size_px: float,
    max_width: float | None = None,
    align: str = "left",
    line_spacing: float = 1.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, TextBounds]:
    """``text`` in ``font`` at ``size_px``: glyph ``rects`` (N, 4: left, top, right,
    bottom, pixels from the block's top left, y down), their ``uvs`` (N, 4: u0, v0, u1, v1,
    v down the page) and ``pages`` (N,), and the block's :class:`TextBounds`."""
    align = normal_align(align)
    scale = font_scale(font, size_px)
    limit = None if max_width is None else float(max_width) / scale
    lines: list[list[Glyph]] = []
    if text:
        for paragraph in text.replace("\r\n", "\n").replace("\r", "\n").split("\n"):
            lines.extend(_wrap(font, paragraph, limit))
    line_step = font.line_height * line_spacing
    widths = [_width(font, line) for line in lines]
    block = max(widths, default=0.0)
    xs: list[float] = []
    ys: list[float] = []
    cut: list[Glyph] = []
    for number, (line, width) in enumerate(zip(lines, widths, strict=True)):
        x = {"left": 0.0, "centre": (block - width) / 2, "right": block - width}[align]
        for glyph, advance in zip(line, _advances(font, line), strict=True):
            if glyph.width > 0 and glyph.height > 0:
                xs.append(x)
                ys.append(number * line_step)
                cut.append(glyph)
            x += advance
    bounds = TextBounds(block * scale, len(lines) * line_step * scale, len(lines))
    if not cut:
        empty = np.zeros((0, 4), dtype=np.float32)
        return empty, empty.copy(), np.zeros(0, dtype=np.int32), bounds
    g = np.array(
        [(c.x, c.y, c.width, c.height, c.x_offset, c.y_offset, c.page) for c in cut],
        dtype=np.float64,
    )
    left = (np.asarray(xs) + g[:, 4]) * scale
    top = (np.asarray(ys) + g[:, 5]) * scale
    rects = np.column_stack([left, top, left + g[:, 2] * scale, top + g[:, 3] * scale])
    pages = g[:, 6].astype(np.int32)
    sizes = np.array([(p.width, p.height) for p in font.pages], dtype=np.float64).reshape(-1, 2)
    size = sizes[np.clip(pages, 0, max(len(sizes) - 1, 0))] if len(sizes) else np.ones((1, 2))
    uvs = np.column_stack(
        [
            g[:, 0] / size[:, 0],
            g[:, 1] / size[:, 1],
            (g[:, 0] + g[:, 2]) / size[:, 0],
            (g[:, 1] + g[:, 3]) / size[:, 1],
        ]
    )
    return rects.astype(np.float32), uvs.astype(np.float32), pages, bounds


def caret_positions(font: Font, text: str, size_px: float) -> np.ndarray:
    """x of the caret before each character of one line of ``text`` and after the last
    ((len + 1,) pixels from the line's start): advances with kerning, characters the font
    cannot show at all taking no room."""
    scale = font_scale(font, size_px)
    glyphs = [font.glyph(char) for char in text]
    advances = iter(_advances(font, [g for g in glyphs if g is not None]))
    steps = [next(advances) if g is not None else 0.0 for g in glyphs]
    return np.concatenate([[0.0], np.cumsum(steps)]) * scale


def caret_at(positions: np.ndarray, x: float) -> int:
    """The caret index nearest ``x`` (pixels from the line's start) among ``positions``."""
    return int(np.argmin(np.abs(np.asarray(positions) - x)))
