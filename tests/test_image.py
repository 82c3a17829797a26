"""Image decoding and the folder-confinement rule every loader relies on."""

from __future__ import annotations

import io
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.assets.image import image_from_bytes, load_image
from engine.assets.paths import resolve_inside
from engine.errors import AssetError
from tests.conftest import require_testdata


def _png_bytes(image: Image.Image) -> bytes:
    out = io.BytesIO()
    image.save(out, "PNG")
    return out.getvalue()


def _zero_width_png() -> bytes:
    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = struct.pack(">I", zlib.crc32(kind + body))
        return struct.pack(">I", len(body)) + kind + body + crc

    header = struct.pack(">IIBBBBB", 0, 4, 8, 6, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(b""))
        + chunk(b"IEND", b"")
    )


def test_rgb_png_becomes_rgba_with_rows_top_to_bottom(tmp_path: Path) -> None:
    pixels = np.zeros((2, 3, 3), np.uint8)
    pixels[0] = (255, 0, 0)  # top row red
    pixels[1] = (0, 0, 255)  # bottom row blue
    path = tmp_path / "rows.png"
    Image.fromarray(pixels).save(path)
    image = load_image(path)
    assert (image.width, image.height) == (3, 2)
    assert image.pixels.dtype == np.uint8 and image.pixels.shape == (2, 3, 4)
    assert image.pixels[0, 0].tolist() == [255, 0, 0, 255]
    assert image.pixels[1, 2].tolist() == [0, 0, 255, 255]
    assert image.source == str(path)


def test_palette_with_transparency_and_greyscale_convert(tmp_path: Path) -> None:
    palette = Image.new("P", (2, 1))
    palette.putpalette([10, 20, 30, 200, 100, 50] + [0] * 762)
    palette.putpixel((1, 0), 1)
    palette.info["transparency"] = 0
    path = tmp_path / "palette.png"
    palette.save(path, transparency=0)
    image = load_image(path)
    assert image.pixels[0, 0, 3] == 0
    assert image.pixels[0, 1].tolist() == [200, 100, 50, 255]
    grey = image_from_bytes(_png_bytes(Image.new("L", (4, 4), 77)), "grey")
    assert grey.pixels[2, 2].tolist() == [77, 77, 77, 255]


def test_missing_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(AssetError, match="not found") as info:
        load_image(tmp_path / "nope.png")
    assert info.value.path == str(tmp_path / "nope.png")


def test_corrupt_and_truncated_files_are_refused(tmp_path: Path) -> None:
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"this is not an image at all")
    with pytest.raises(AssetError, match=r"garbage\.png: not a recognised image"):
        load_image(garbage)
    data = _png_bytes(Image.new("RGB", (64, 64), (9, 9, 9)))
    truncated = tmp_path / "truncated.png"
    truncated.write_bytes(data[: len(data) - 30])
    with pytest.raises(AssetError, match=r"truncated\.png"):
        load_image(truncated)


def test_zero_sized_and_empty_images_are_refused() -> None:
    with pytest.raises(AssetError, match=r"zero\.png: not a recognised image"):
        image_from_bytes(_zero_width_png(), "zero.png")
    with pytest.raises(AssetError, match="embedded: image data is empty"):
        image_from_bytes(b"", "embedded")


def test_resolve_inside_accepts_subfolders(tmp_path: Path) -> None:
    (tmp_path / "textures").mkdir()
    target = resolve_inside(tmp_path, "textures\\wood.png", tmp_path / "m.obj")
    assert target == (tmp_path / "textures" / "wood.png").resolve()


@pytest.mark.parametrize(
    "reference", ["../secret.png", "/etc/passwd", "sub/../../x.png", "..\\x.png", "C:/x.png", ""]
)
def test_resolve_inside_refuses_escapes(tmp_path: Path, reference: str) -> None:
    with pytest.raises(AssetError, match="refuses file reference") as info:
        resolve_inside(tmp_path, reference, tmp_path / "m.obj")
    assert info.value.path == str(tmp_path / "m.obj")


def test_resolve_inside_refuses_symlink_out(tmp_path: Path) -> None:
    outside = tmp_path / "outside.png"
    outside.write_bytes(b"x")
    folder = tmp_path / "model"
    folder.mkdir()
    (folder / "link.png").symlink_to(outside)
    with pytest.raises(AssetError, match="leads out of"):
        resolve_inside(folder, "link.png", folder / "m.obj")


def test_real_textures_load() -> None:
    fern = load_image(require_testdata() / "obj" / "thinmatrix" / "fern.png")
    assert fern.width == fern.height and fern.width >= 2
    assert fern.pixels[..., 3].min() < 255  # the fern atlas has transparent gaps


def test_load_image_is_part_of_the_public_api() -> None:
    import engine

    assert "load_image" in engine.__all__ and engine.load_image is load_image
