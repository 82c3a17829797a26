"""Bitmap and signed-distance-field fonts as plain data: what every font loader produces and
the text layout and the GUI pass read.

Units are the font's pixels as its atlas was made (BMFont's): a glyph's ``x, y, width,
height`` cut it from page ``page`` (y down from the image's top row), ``x_offset`` and
``y_offset`` place that cut relative to the cursor (y down from the line's top), and
``x_advance`` moves the cursor on. ``line_height`` is the distance between lines and
``base`` from a line's top to its baseline. ``distance_range`` is zero for plain bitmap
fonts; for SDF fonts it is how many atlas pixels the stored distance spans from 0 to 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from engine.assets.mesh import ImageData


@dataclass(frozen=True, slots=True)
class Glyph:
    id: int  # the Unicode code point
    x: int
    y: int
    width: int
    height: int
    x_offset: int
    y_offset: int
    x_advance: int
    page: int = 0


@dataclass(eq=False, slots=True, weakref_slot=True)
class Font:
    """A loaded font: its glyphs by code point, kerning by pair, and its page images."""

    face: str
    size: int
    line_height: int
    base: int
    pages: list[ImageData]
    glyphs: dict[int, Glyph]
    kerning: dict[tuple[int, int], int] = field(default_factory=dict)
    padding: tuple[int, int, int, int] = (0, 0, 0, 0)  # up, right, down, left
    spacing: tuple[int, int] = (0, 0)
    distance_range: float = 0.0
    source: str = "<generated>"

    @property
    def sdf(self) -> bool:
        return self.distance_range > 0.0

    def glyph(self, char: str) -> Glyph | None:
        """The glyph for ``char``, or the fallback (``?``, then a space) when the font lacks
        it; None only for a font with neither."""
        found = self.glyphs.get(ord(char))
        if found is None:
            found = self.glyphs.get(ord("?")) or self.glyphs.get(ord(" "))
        return found

    def kern(self, first: str, second: str) -> int:
        return self.kerning.get((ord(first), ord(second)), 0)
