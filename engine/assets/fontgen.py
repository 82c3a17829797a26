"""Make a font atlas from a TrueType/OpenType file: signed distance field or plain bitmap.

    python -m engine.assets.fontgen FONT.ttf --size 48 --out DIR [--no-sdf] [--spread 6]
        [--chars TEXT] [--name NAME] [--oversample 8]

writes ``DIR/NAME.fnt`` (BMFont text format) and ``DIR/NAME.png`` (white, the glyphs in
alpha), which :func:`engine.assets.bmfont.load_font` reads back. :func:`generate_font` makes
the same :class:`Font` in memory, through the asset cache.

SDF glyphs are drawn by Pillow's FreeType ``oversample`` times larger than ``size``, the
exact Euclidean distance from every pixel to the glyph's edge is computed there (out to the
spread), averaged down to ``size`` and stored as ``alpha = 0.5 - distance / (2 * spread)``:
0.5 on the edge, 1 at ``spread`` pixels inside, 0 at ``spread`` outside; the font's
``distance_range`` is therefore ``2 * spread``. Each glyph's cut has ``spread`` pixels of
margin (BMFont's ``padding``), and cuts lie 1 pixel apart in a power-of-two atlas packed in
shelves. Kerning comes from the font's GPOS/kern tables when Pillow has Raqm, else none.

The engine's default font (``assets/fonts/dejavu_sans_sdf.*``) was made with

    python -m engine.assets.fontgen /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf \
        --size 48 --spread 6 --out assets/fonts --name dejavu_sans_sdf
"""

from __future__ import annotations

import argparse
import hashlib
import math
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont, features

from engine.assets import registry
from engine.assets.bmfont import format_bmfont
from engine.assets.cache import cached_arrays
from engine.assets.font import Font, Glyph
from engine.assets.mesh import ImageData
from engine.cli import CliParser, positive_int, run_cli
from engine.errors import AssetError

PRINTABLE_ASCII = "".join(map(chr, range(32, 127)))
LATIN1_LETTERS = "ÀÄÇÈÉÑÖÜßàäçèéñöü"  # a few: German, French, Spanish
DEFAULT_CHARS = PRINTABLE_ASCII + LATIN1_LETTERS
DEFAULT_OVERSAMPLE = 8
MAX_ATLAS = 4096
GAP = 1  # atlas pixels between cuts


def default_spread(size: int) -> int:
    """The SDF margin for glyphs of ``size`` pixels: an eighth of it, at least 2."""
    return max(2, round(size / 8))


# -- distance fields ------------------------------------------------------------------------


def _distance_to(features_: np.ndarray, reach: int) -> np.ndarray:
    """Euclidean distance from each pixel centre to the nearest ``True`` pixel centre: exact
    up to ``reach``, and ``reach + 1`` or more beyond (the pixels a spread never needs).

    The squared distance is separable: first the vertical distance to the nearest feature in
    each column, then along each row the minimum over columns within ``reach`` of
    ``dx**2 + dy(column)**2`` (every nearest feature closer than ``reach`` lies in one)."""
    height, width = features_.shape
    far = float(reach + 1)
    rows = np.arange(height, dtype=np.float32)[:, None]
    above = np.where(features_, rows, -np.inf)
    above = np.maximum.accumulate(above, axis=0)
    below = np.where(features_, rows, np.inf)
    below = np.flip(np.minimum.accumulate(np.flip(below, 0), axis=0), 0)
    vertical = np.minimum(np.minimum(rows - above, below - rows), far)
    column = (vertical * vertical).astype(np.float32)  # whole numbers: float32 is exact
    best = column.copy()
    for dx in range(1, min(reach, width - 1) + 1):
        step = np.float32(dx * dx)
        np.minimum(best[:, dx:], column[:, :-dx] + step, out=best[:, dx:])
        np.minimum(best[:, :-dx], column[:, dx:] + step, out=best[:, :-dx])
    return np.sqrt(np.minimum(best, far * far))


def signed_distance(inside: np.ndarray, limit: float) -> np.ndarray:
    """Signed distance in pixels from each pixel's centre to the edge of the shape ``inside``
    (a boolean image): negative inside, positive outside, clamped to ``+-limit``. The edge is
    taken halfway between an inside and an outside pixel."""
    inside = np.asarray(inside, dtype=bool)
    reach = math.ceil(limit) + 1
    to_outside = _distance_to(~inside, reach)
    to_inside = _distance_to(inside, reach)
    distance = np.where(inside, 0.5 - to_outside, to_inside - 0.5)
    return np.clip(distance, -limit, limit)


def distance_alpha(coverage: np.ndarray, oversample: int, spread: float) -> np.ndarray:
    """An SDF glyph of ``coverage`` (a greyscale image drawn ``oversample`` times larger,
    both sides multiples of it) as uint8 alpha at the final size: 0.5 on the edge, 1 at
    ``spread`` final pixels inside, 0 at ``spread`` outside."""
    height, width = coverage.shape
    if height % oversample or width % oversample:
        raise ValueError(f"a {width}x{height} drawing is not a multiple of {oversample}")
    field = signed_distance(np.asarray(coverage) >= 128, spread * oversample) / oversample
    small = field.reshape(height // oversample, oversample, width // oversample, oversample)
    small = small.mean(axis=(1, 3))
    alpha = np.clip(0.5 - small / (2.0 * spread), 0.0, 1.0)
    return np.round(alpha * 255.0).astype(np.uint8)


# -- glyphs ---------------------------------------------------------------------------------


@dataclass(slots=True)
class _Cut:
    char: int
    alpha: np.ndarray | None  # None: nothing to draw (a space)
    x_offset: int
    y_offset: int
    x_advance: int


def _open(ttf_path: Path, pixels: int, raqm: bool) -> ImageFont.FreeTypeFont:
    layout = ImageFont.Layout.RAQM if raqm else ImageFont.Layout.BASIC
    try:
        return ImageFont.truetype(str(ttf_path), pixels, layout_engine=layout)
    except OSError as exc:
        raise AssetError(ttf_path, f"cannot open as a TrueType/OpenType font ({exc})") from None


def _cut(font: ImageFont.FreeTypeFont, char: str, base: int, k: int, pad: int, sdf: bool):
    left, top, right, bottom = font.getbbox(char, anchor="ls")
    advance = round(font.getlength(char) / k)
    if right <= left or bottom <= top:
        return _Cut(ord(char), None, 0, base, advance)
    x0, x1 = math.floor(left / k) - pad, math.ceil(right / k) + pad
    y0, y1 = math.floor(top / k) - pad, math.ceil(bottom / k) + pad
    drawing = Image.new("L", ((x1 - x0) * k, (y1 - y0) * k), 0)
    ImageDraw.Draw(drawing).text((-x0 * k, -y0 * k), char, font=font, fill=255, anchor="ls")
    coverage = np.asarray(drawing)
    if not coverage.any():
        return _Cut(ord(char), None, 0, base, advance)
    alpha = distance_alpha(coverage, k, pad) if sdf else coverage
    return _Cut(ord(char), alpha, x0, base + y0, advance)


def _has_glyph(font: ImageFont.FreeTypeFont, char: str, notdef: bytes) -> bool:
    if char.isspace():
        return True
    return bytes(font.getmask(char)) != notdef


def _pack(sizes: Sequence[tuple[int, int]]) -> tuple[int, int, list[tuple[int, int]]]:
    """Shelf packing (tallest first) into the smallest power-of-two atlas that holds all."""
    order = sorted(range(len(sizes)), key=lambda i: (-sizes[i][1], -sizes[i][0], i))
    candidates = sorted(
        ((1 << a, 1 << b) for a in range(5, 13) for b in range(5, 13) if abs(a - b) <= 1),
        key=lambda wh: (wh[0] * wh[1], wh[1]),
    )
    for width, height in candidates:
        places: list[tuple[int, int]] = [(0, 0)] * len(sizes)
        x = y = GAP
        shelf = 0
        for i in order:
            w, h = sizes[i]
            if x + w + GAP > width:
                x, y, shelf = GAP, y + shelf + GAP, 0
            if x + w + GAP > width or y + h + GAP > height:
                break
            places[i] = (x, y)
            x += w + GAP
            shelf = max(shelf, h)
        else:
            return width, height, places
    raise ValueError(f"the glyphs do not fit a {MAX_ATLAS}x{MAX_ATLAS} atlas")


def _kerning(font: ImageFont.FreeTypeFont, chars: Iterable[str], k: int) -> dict:
    """Pair adjustments from the font's layout (GPOS or kern), rounded to whole pixels."""
    no_ligatures = ["-liga", "-clig", "-dlig", "-calt"]
    chars = [c for c in chars if c.isprintable()]
    single = {c: font.getlength(c, features=no_ligatures) for c in chars}
    kerning = {}
    for first in chars:
        for second in chars:
            pair = font.getlength(first + second, features=no_ligatures)
            amount = round((pair - single[first] - single[second]) / k)
            if amount:
                kerning[(ord(first), ord(second))] = amount
    return kerning


def build_font(
    ttf_path: str | Path,
    size: int,
    sdf: bool = True,
    spread: int | None = None,
    chars: str = DEFAULT_CHARS,
    oversample: int = DEFAULT_OVERSAMPLE,
) -> tuple[Font, list[str]]:
    """:func:`generate_font` without the cache; also returns the characters the font lacks
    (left out of the result)."""
    ttf_path = Path(ttf_path)
    if not ttf_path.is_file():
        raise AssetError(ttf_path, "font file not found")
    if size < 1 or oversample < 1:
        raise ValueError(f"size and oversample must be >= 1, got {size} and {oversample}")
    pad = (default_spread(size) if sdf else 1) if spread is None else spread
    if pad < (1 if sdf else 0):
        raise ValueError(f"spread must be >= {1 if sdf else 0}, got {pad}")
    k = oversample if sdf else 1
    raqm = features.check("raqm")
    font = _open(ttf_path, size * k, raqm)
    ascent, descent = font.getmetrics()
    base = round(ascent / k)
    notdef = bytes(font.getmask("\U0010fffd"))
    wanted = list(dict.fromkeys(" " + chars))  # a space always, each character once
    missing = [c for c in wanted if not _has_glyph(font, c, notdef)]
    present = [c for c in wanted if c not in missing]
    cuts = [_cut(font, c, base, k, pad, sdf) for c in present]
    drawn = [cut for cut in cuts if cut.alpha is not None]
    width, height, places = _pack([(c.alpha.shape[1], c.alpha.shape[0]) for c in drawn])
    alpha = np.zeros((height, width), np.uint8)
    glyphs: dict[int, Glyph] = {}
    for cut, (x, y) in zip(drawn, places, strict=True):
        h, w = cut.alpha.shape
        alpha[y : y + h, x : x + w] = cut.alpha
        glyphs[cut.char] = Glyph(cut.char, x, y, w, h, cut.x_offset, cut.y_offset, cut.x_advance)
    for cut in cuts:
        if cut.alpha is None:
            glyphs[cut.char] = Glyph(cut.char, 0, 0, 0, 0, 0, cut.y_offset, cut.x_advance)
    pixels = np.empty((height, width, 4), np.uint8)
    pixels[..., :3] = 255
    pixels[..., 3] = alpha
    face = " ".join(part for part in font.getname() if part and part != "Book")
    result = Font(
        face=face or ttf_path.stem,
        size=size,
        line_height=round((ascent + descent) / k),
        base=base,
        pages=[ImageData(pixels, f"<{ttf_path.name} {size}px atlas>")],
        glyphs=dict(sorted(glyphs.items())),
        kerning=_kerning(font, present, k) if raqm else {},
        padding=(pad, pad, pad, pad),
        spacing=(GAP, GAP),
        distance_range=2.0 * pad if sdf else 0.0,
        source=f"<generated from {ttf_path}>",
    )
    return result, missing


def generate_font(
    ttf_path: str | Path,
    size: int,
    sdf: bool = True,
    spread: int | None = None,
    chars: str = DEFAULT_CHARS,
    oversample: int = DEFAULT_OVERSAMPLE,
    cache: bool = True,
) -> Font:
    """A font atlas of ``ttf_path`` with glyphs of ``size`` pixels (the em), as SDF with
    ``spread`` pixels each side of the edge (default :func:`default_spread`) or as a plain
    antialiased bitmap; read from the asset cache when the same file and settings were
    generated before."""
    ttf_path = Path(ttf_path)
    font = _generated(ttf_path, size, sdf, spread, chars, oversample, cache)
    registry.track(
        ttf_path,
        font,
        lambda: generate_font(ttf_path, size, sdf, spread, chars, oversample, cache),
    )
    return font


def _generated(
    ttf_path: Path, size: int, sdf: bool, spread: int | None, chars: str, oversample: int, cache
) -> Font:
    if not cache:
        return build_font(ttf_path, size, sdf, spread, chars, oversample)[0]
    if not ttf_path.is_file():
        raise AssetError(ttf_path, "font file not found")
    digest = hashlib.sha1(ttf_path.read_bytes()).hexdigest()
    params = (digest, size, sdf, spread, chars, oversample, features.check("raqm"))
    arrays = cached_arrays(
        f"font-{ttf_path.stem.lower()}-{size}",
        params,
        lambda: _to_arrays(build_font(ttf_path, size, sdf, spread, chars, oversample)[0]),
        sources=[sys.modules[__name__]],
        valid=lambda entry: {"pixels", "glyphs", "kerning", "metrics", "face"} <= set(entry),
    )
    return _from_arrays(arrays, f"<generated from {ttf_path}>")


def _to_arrays(font: Font) -> dict[str, np.ndarray]:
    glyphs = [
        (g.id, g.x, g.y, g.width, g.height, g.x_offset, g.y_offset, g.x_advance, g.page)
        for g in font.glyphs.values()
    ]
    kerning = [(a, b, amount) for (a, b), amount in font.kerning.items()]
    return {
        "pixels": font.pages[0].pixels,
        "glyphs": np.array(glyphs, np.int64).reshape(-1, 9),
        "kerning": np.array(kerning, np.int64).reshape(-1, 3),
        "metrics": np.array(
            [font.size, font.line_height, font.base, *font.padding, *font.spacing], np.int64
        ),
        "distance_range": np.array(font.distance_range, np.float64),
        "face": np.array(font.face),
    }


def _from_arrays(arrays: dict[str, np.ndarray], source: str) -> Font:
    size, line_height, base, *rest = (int(v) for v in arrays["metrics"])
    pixels = np.ascontiguousarray(arrays["pixels"], np.uint8)
    return Font(
        face=str(arrays["face"]),
        size=size,
        line_height=line_height,
        base=base,
        pages=[ImageData(pixels, source)],
        glyphs={int(row[0]): Glyph(*(int(v) for v in row)) for row in arrays["glyphs"]},
        kerning={(int(a), int(b)): int(n) for a, b, n in arrays["kerning"]},
        padding=tuple(rest[0:4]),  # type: ignore[arg-type]
        spacing=tuple(rest[4:6]),  # type: ignore[arg-type]
        distance_range=float(arrays["distance_range"]),
        source=source,
    )


def write_font(font: Font, out_dir: str | Path, name: str) -> Path:
    """Write ``font`` as ``out_dir/name.fnt`` and its page(s) ``name.png`` (``name_N.png``
    when there are several); returns the .fnt's path."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    many = len(font.pages) > 1
    page_files = [f"{name}_{i}.png" if many else f"{name}.png" for i in range(len(font.pages))]
    for page, file_name in zip(font.pages, page_files, strict=True):
        Image.fromarray(page.pixels, "RGBA").save(out_dir / file_name, optimize=True)
    fnt = out_dir / f"{name}.fnt"
    fnt.write_text(format_bmfont(font, page_files), encoding="utf-8", newline="\n")
    return fnt


def build_parser() -> CliParser:
    parser = CliParser(
        prog="python -m engine.assets.fontgen",
        description="Make a BMFont (.fnt + .png) atlas, SDF by default, from a TTF/OTF font.",
    )
    parser.add_argument("font", type=Path, help="the TrueType/OpenType file")
    parser.add_argument("--size", type=positive_int, required=True, help="glyph size (px)")
    parser.add_argument("--out", type=Path, required=True, help="folder to write into")
    parser.add_argument(
        "--sdf",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="signed distance field (default) or, with --no-sdf, a plain bitmap",
    )
    parser.add_argument(
        "--spread", type=positive_int, help="SDF distance each side of the edge (px)"
    )
    parser.add_argument(
        "--chars",
        default=DEFAULT_CHARS,
        help="the characters (default: ASCII 32-126 and a few Latin-1 letters)",
    )
    parser.add_argument("--name", help="file name without extension (default: from the font)")
    parser.add_argument(
        "--oversample",
        type=positive_int,
        default=DEFAULT_OVERSAMPLE,
        help="how much larger SDF glyphs are drawn before their distances are taken",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    font, missing = build_font(
        args.font, args.size, args.sdf, args.spread, args.chars, args.oversample
    )
    name = args.name or args.font.stem.lower() + ("_sdf" if args.sdf else "")
    fnt = write_font(font, args.out, name)
    page = font.pages[0]
    kind = f"SDF, distance range {font.distance_range:g} px" if font.sdf else "bitmap"
    print(
        f"wrote {fnt} and {name}.png: {len(font.glyphs)} glyphs of {font.size} px ({kind}), "
        f"atlas {page.width}x{page.height}, {len(font.kerning)} kerning pairs"
    )
    if missing:
        print(f"the font has no glyph for {''.join(missing)!r}; left out")
    return 0


if __name__ == "__main__":
    sys.exit(run_cli(main, "fontgen"))
