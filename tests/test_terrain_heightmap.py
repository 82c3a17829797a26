"""Heightmap images: 8- and 16-bit greyscale, colour (the red channel), mapped onto a height
range; resampled or refused when the size differs, never cropped; bad files named with the
reason; and the seed tutorials' own heightmap and blend map."""

from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest
from PIL import Image

from engine.assets.heightmap import load_heightmap, resample_grid
from engine.assets.image import load_image
from engine.errors import AssetError
from engine.terrain import terrain_from_heightmap
from tests.conftest import require_testdata


def _png(path, pixels: np.ndarray, colour_type: int, bits: int = 16, size=None) -> None:
    """A PNG written by hand, for formats Pillow does not write (16-bit colour, zero size)."""
    height, width = pixels.shape[:2] if size is None else size
    dtype = ">u2" if bits == 16 else "u1"
    rows = b"".join(b"\x00" + pixels[i].astype(dtype).tobytes() for i in range(len(pixels)))

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", width, height, bits, colour_type, 0, 0, 0)
    data = chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + data)


def test_8_bit_greyscale_maps_0_and_255_to_the_height_range(tmp_path):
    values = np.array([[0, 51], [204, 255]], dtype=np.uint8)
    Image.fromarray(values, "L").save(tmp_path / "h.png")
    heights = load_heightmap(tmp_path / "h.png", -10.0, 40.0)
    assert heights.dtype == np.float32 and heights.shape == (2, 2)
    np.testing.assert_allclose(heights, [[-10.0, 0.0], [30.0, 40.0]], atol=1e-5)


def test_16_bit_greyscale_keeps_its_full_precision(tmp_path):
    values = np.array([[0, 1], [32768, 65535]], dtype=np.uint16)
    Image.fromarray(values).save(tmp_path / "h16.png")
    assert Image.open(tmp_path / "h16.png").mode.startswith("I")
    heights = load_heightmap(tmp_path / "h16.png", 0.0, 65535.0)
    np.testing.assert_array_equal(heights, values.astype(np.float32))


def test_colour_heightmaps_use_the_red_channel(tmp_path):
    rgb = np.zeros((2, 2, 3), dtype=np.uint8)
    rgb[..., 0] = [[0, 255], [255, 0]]
    rgb[..., 1:] = 200  # green and blue must not matter
    Image.fromarray(rgb, "RGB").save(tmp_path / "c.png")
    np.testing.assert_allclose(load_heightmap(tmp_path / "c.png", 0, 1), [[0, 1], [1, 0]])
    rgba = np.dstack([rgb, np.full((2, 2), 90, np.uint8)])
    Image.fromarray(rgba, "RGBA").save(tmp_path / "c4.png")
    np.testing.assert_allclose(load_heightmap(tmp_path / "c4.png", 0, 1), [[0, 1], [1, 0]])


def test_16_bit_colour_reads_the_red_channel(tmp_path):
    pixels = np.zeros((2, 2, 3), dtype=np.uint16)
    pixels[..., 0] = [[0, 65535], [32896, 0]]
    pixels[..., 1] = 65535
    _png(tmp_path / "c16.png", pixels.reshape(2, 6), colour_type=2, size=(2, 2))
    heights = load_heightmap(tmp_path / "c16.png", 0.0, 1.0)
    np.testing.assert_allclose(heights, [[0, 1], [128 / 255, 0]], atol=1e-6)


def test_a_different_resolution_is_resampled_corner_to_corner(tmp_path):
    values = np.array([[0, 255], [255, 0]], dtype=np.uint8)
    Image.fromarray(values, "L").save(tmp_path / "h.png")
    heights = load_heightmap(tmp_path / "h.png", 0.0, 1.0, resolution=3)
    np.testing.assert_allclose(heights, [[0, 0.5, 1], [0.5, 0.5, 0.5], [1, 0.5, 0]], atol=1e-6)
    grid = np.random.default_rng(1).random((9, 9))
    up = resample_grid(grid, 17)
    np.testing.assert_allclose(up[::2, ::2], grid, atol=1e-12)  # never cropped or shifted


def test_a_different_resolution_can_be_refused_instead(tmp_path):
    Image.fromarray(np.zeros((4, 4), np.uint8), "L").save(tmp_path / "h.png")
    with pytest.raises(AssetError, match=r"4x4.*wants 9x9") as info:
        load_heightmap(tmp_path / "h.png", 0, 1, resolution=9, resample=False)
    assert info.value.path.endswith("h.png")


def test_unreadable_files_name_the_file_and_the_reason(tmp_path):
    with pytest.raises(AssetError, match="not found") as info:
        load_heightmap(tmp_path / "missing.png", 0, 1)
    assert "missing.png" in str(info.value)
    (tmp_path / "empty.png").write_bytes(b"")
    with pytest.raises(AssetError, match="empty"):
        load_heightmap(tmp_path / "empty.png", 0, 1)
    (tmp_path / "junk.png").write_bytes(b"this is not an image at all")
    with pytest.raises(AssetError, match="not a recognised image"):
        load_heightmap(tmp_path / "junk.png", 0, 1)
    good = tmp_path / "good.png"
    Image.fromarray(np.zeros((64, 64), np.uint8), "L").save(good)
    (tmp_path / "cut.png").write_bytes(good.read_bytes()[:60])
    with pytest.raises(AssetError, match=r"cut\.png"):
        load_heightmap(tmp_path / "cut.png", 0, 1)


def test_zero_sized_non_square_and_tiny_heightmaps_are_refused(tmp_path):
    _png(tmp_path / "zero.png", np.zeros((0, 0), np.uint8), 0, bits=8, size=(0, 4))
    with pytest.raises(AssetError, match=r"zero\.png: .*(zero size|empty)"):
        load_heightmap(tmp_path / "zero.png", 0, 1)
    Image.fromarray(np.zeros((4, 6), np.uint8), "L").save(tmp_path / "wide.png")
    with pytest.raises(AssetError, match="6x4 pixels; it must be square"):
        load_heightmap(tmp_path / "wide.png", 0, 1)
    Image.fromarray(np.zeros((1, 1), np.uint8), "L").save(tmp_path / "dot.png")
    with pytest.raises(AssetError, match="at least 2x2"):
        load_heightmap(tmp_path / "dot.png", 0, 1)


def test_out_of_range_parameters_are_value_errors(tmp_path):
    Image.fromarray(np.zeros((4, 4), np.uint8), "L").save(tmp_path / "h.png")
    with pytest.raises(ValueError, match="below min_height"):
        load_heightmap(tmp_path / "h.png", 5.0, 1.0)
    with pytest.raises(ValueError, match="finite"):
        load_heightmap(tmp_path / "h.png", 0.0, float("nan"))
    with pytest.raises(ValueError, match="at least 2"):
        load_heightmap(tmp_path / "h.png", 0, 1, resolution=1)
    with pytest.raises(ValueError, match="size"):
        terrain_from_heightmap(tmp_path / "h.png", size=-3.0, min_height=0, max_height=1)


def test_the_tutorials_heightmap_and_blend_map_load():
    folder = require_testdata() / "terrain" / "thinmatrix"
    terrain = terrain_from_heightmap(
        folder / "heightmap.png", size=800.0, min_height=-40.0, max_height=40.0
    )
    assert terrain.resolution == 256
    low, high = terrain.height_range
    assert -40.0 <= low < -10.0 and 10.0 < high <= 40.0  # hills and hollows, mid-grey is 0
    assert abs(float(np.median(terrain.heights))) < 5.0
    # Near grey (channels differ by a level or two): the red channel is the height.
    grey = np.asarray(Image.open(folder / "heightmap.png").convert("RGBA")).astype(int)
    assert np.abs(grey[..., 0] - grey[..., 1]).max() <= 2
    np.testing.assert_allclose(terrain.heights, -40.0 + grey[..., 0] / 255.0 * 80.0, atol=1e-4)
    blend = load_image(folder / "blendMap.png")
    assert (blend.width, blend.height) == (1024, 1024)
    rgb = blend.pixels[..., :3].astype(int)
    for channel in range(3):  # red mud, green flowers, blue paths, black grass: all present
        assert (rgb[..., channel] > 200).mean() > 0.01
    assert (rgb.sum(axis=-1) < 30).mean() > 0.3
