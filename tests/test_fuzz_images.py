"""Fuzzing the image decoders: textures (PNG, JPEG, BMP, GIF, TGA), heightmaps (8- and 16-bit
greyscale and colour PNG) and cube-map faces, mutated as bytes and, for PNG, with a header
whose width, height, depth or colour type is changed under a correct checksum (so the decoder
gets past the CRC to the sizes). Each case decodes into a valid result or is an AssetError
(see tests/fuzzing.py)."""

from __future__ import annotations

import functools
import io
import struct
import zlib
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from engine.assets.cubemap import FACE_NAMES, load_cubemap
from engine.assets.heightmap import load_heightmap
from engine.assets.image import load_image
from tests.fuzz_checks import check_cubemap, check_heights, check_image
from tests.fuzzing import FUZZ, INTERESTING, mutated_bytes, outcome


def _encoded(image: Image.Image, form: str) -> bytes:
    out = io.BytesIO()
    image.save(out, form)
    return out.getvalue()


@functools.cache
def _textures() -> dict[str, bytes]:
    gradient = np.arange(6 * 5 * 4, dtype=np.uint8).reshape(6, 5, 4) * 2
    rgba = Image.fromarray(gradient, "RGBA")
    return {
        "png": _encoded(rgba, "PNG"),
        "palette": _encoded(rgba.convert("P"), "PNG"),
        "jpeg": _encoded(rgba.convert("RGB"), "JPEG"),
        "bmp": _encoded(rgba.convert("RGB"), "BMP"),
        "gif": _encoded(rgba.convert("P"), "GIF"),
        "tga": _encoded(rgba, "TGA"),
    }


@functools.cache
def _heightmaps() -> dict[str, bytes]:
    ramp = np.linspace(0, 65535, 8 * 8).reshape(8, 8).astype(np.uint16)
    return {
        "grey16": _encoded(Image.fromarray(ramp), "PNG"),
        "grey8": _encoded(Image.fromarray((ramp >> 8).astype(np.uint8)), "PNG"),
        "rgb": _encoded(Image.fromarray((ramp >> 8).astype(np.uint8)).convert("RGB"), "PNG"),
    }


@st.composite
def _png_header_edit(draw: st.DrawFn, png: bytes) -> bytes:
    """``png`` with one IHDR field (width, height, bit depth, colour type, interlace) set to
    an odd value and the chunk's CRC fixed, so the edit reaches the decoder."""
    width, height, depth, colour, compression, filtering, interlace = struct.unpack(
        ">IIBBBBB", png[16:29]
    )
    field = draw(st.sampled_from(["width", "height", "depth", "colour", "interlace"]))
    if field in ("width", "height"):
        value = draw(st.sampled_from([v for v in INTERESTING if 0 <= v < 2**32] + [4000, 9000]))
        width, height = (value, height) if field == "width" else (width, value)
    elif field == "depth":
        depth = draw(st.sampled_from([0, 1, 2, 4, 8, 16, 3, 255]))
    elif field == "colour":
        colour = draw(st.sampled_from([0, 2, 3, 4, 6, 1, 7, 255]))
    else:
        interlace = draw(st.sampled_from([0, 1, 2]))
    body = b"IHDR" + struct.pack(
        ">IIBBBBB", width, height, depth, colour, compression, filtering, interlace
    )
    return png[:12] + body + struct.pack(">I", zlib.crc32(body)) + png[33:]


def _folder(tmp_path_factory, name: str) -> Path:
    folder = tmp_path_factory.getbasetemp() / name
    folder.mkdir(exist_ok=True)
    return folder


def test_the_seeds_decode() -> None:
    for name, data in {**_textures(), **_heightmaps()}.items():
        image = Image.open(io.BytesIO(data))
        assert image.size in ((5, 6), (8, 8)), name


@FUZZ
@given(data=st.data())
def test_mutated_textures(tmp_path_factory, data: st.DataObject) -> None:
    seeds = _textures()
    kind = data.draw(st.sampled_from(sorted(seeds)))
    seed = seeds[kind]
    if kind == "png" and data.draw(st.booleans()):
        mutated = data.draw(_png_header_edit(seed))
    else:
        mutated = data.draw(mutated_bytes(seed))
    path = _folder(tmp_path_factory, "fuzz-images") / f"case.{kind}"
    path.write_bytes(mutated)
    outcome(lambda: load_image(path), check_image)


@FUZZ
@given(data=st.data())
def test_mutated_heightmaps(tmp_path_factory, data: st.DataObject) -> None:
    seeds = _heightmaps()
    seed = seeds[data.draw(st.sampled_from(sorted(seeds)))]
    if data.draw(st.booleans()):
        mutated = data.draw(_png_header_edit(seed))
    else:
        mutated = data.draw(mutated_bytes(seed))
    resolution = data.draw(st.sampled_from([None, 2, 5, 8, 33]))
    path = _folder(tmp_path_factory, "fuzz-heightmaps") / "case.png"
    path.write_bytes(mutated)
    outcome(
        lambda: load_heightmap(path, -2.0, 10.0, resolution), lambda h: check_heights(h, -2, 10)
    )


@FUZZ
@given(data=st.data())
def test_a_mutated_cube_map_face(tmp_path_factory, data: st.DataObject) -> None:
    folder = _folder(tmp_path_factory, "fuzz-cubemap")
    face = _encoded(Image.new("RGB", (4, 4), (40, 90, 200)), "PNG")
    for name in FACE_NAMES:
        (folder / f"{name}.png").write_bytes(face)
    broken = data.draw(st.sampled_from(FACE_NAMES))
    if data.draw(st.booleans()):
        mutated = data.draw(_png_header_edit(face))
    else:
        mutated = data.draw(mutated_bytes(face))
    (folder / f"{broken}.png").write_bytes(mutated)
    outcome(lambda: load_cubemap(folder), check_cubemap)
