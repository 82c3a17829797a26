"""Declared sizes over the limits, or more than a file's bytes could hold, are refused with an
AssetError before anything is allocated (engine.assets.limits)."""

from __future__ import annotations

import json
import struct
import zlib
from pathlib import Path

import pytest
from PIL import Image

from engine.assets.bmfont import load_font
from engine.assets.gltf import load_gltf
from engine.assets.heightmap import load_heightmap
from engine.assets.image import image_from_bytes, load_image
from engine.assets.limits import AssetLimits, asset_limits, current_limits, set_asset_limits
from engine.errors import AssetError


def _png_header(width: int, height: int) -> bytes:
    """A PNG that declares ``width`` x ``height`` RGBA pixels but holds no pixel data."""

    def chunk(kind: bytes, body: bytes) -> bytes:
        return (
            struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
        )

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IEND", b"")


def test_the_defaults_and_a_block_with_other_limits() -> None:
    assert current_limits() == AssetLimits(10**8, 16384, 16384 * 16384, 4096)
    with asset_limits(max_image_side=8) as limits:
        assert limits.max_image_side == 8 and current_limits() is limits
    assert current_limits().max_image_side == 16384
    previous = set_asset_limits(AssetLimits(max_elements=5))
    try:
        assert current_limits().max_elements == 5
    finally:
        set_asset_limits(previous)
    with pytest.raises(TypeError):
        set_asset_limits({"max_elements": 5})  # type: ignore[arg-type]


def test_an_image_over_the_side_limit_is_refused(tmp_path: Path) -> None:
    Image.new("RGB", (100, 20)).save(tmp_path / "wide.png")
    with asset_limits(max_image_side=64), pytest.raises(AssetError, match="100x20 pixels, over"):
        load_image(tmp_path / "wide.png")
    assert load_image(tmp_path / "wide.png").width == 100


def test_a_tiny_file_declaring_a_big_image_is_refused_before_decoding() -> None:
    header = _png_header(4000, 4000)  # 64 MB of RGBA in a few dozen bytes
    with pytest.raises(AssetError, match=r"4000x4000 pixels in only \d+ bytes"):
        image_from_bytes(header, "bomb.png")


def test_pillows_decompression_bomb_limit_is_an_asset_error() -> None:
    with pytest.raises(AssetError, match=r"bomb\.png: image is too large to decode safely"):
        image_from_bytes(_png_header(16000, 16000), "bomb.png")


def test_a_heightmap_over_the_limits_is_refused(tmp_path: Path) -> None:
    Image.new("L", (64, 64)).save(tmp_path / "h.png")
    with asset_limits(max_image_pixels=1000), pytest.raises(AssetError, match="64x64 pixels"):
        load_heightmap(tmp_path / "h.png")


def test_a_glb_accessor_declaring_more_than_the_limit_is_refused(tmp_path: Path) -> None:
    doc = {
        "asset": {"version": "2.0"},
        "accessors": [{"componentType": 5126, "type": "VEC3", "count": 10**12}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
    }
    path = tmp_path / "huge.gltf"
    path.write_text(json.dumps(doc))  # no bufferView: the loader would allocate zeros
    with pytest.raises(AssetError, match="declares 3000000000000 elements, over the limit"):
        load_gltf(path)


def test_a_sparse_accessor_longer_than_its_accessor_is_refused(tmp_path: Path) -> None:
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"uri": "data:application/octet-stream;base64,AAAAAA==", "byteLength": 4}],
        "bufferViews": [{"buffer": 0, "byteLength": 4}],
        "accessors": [
            {
                "componentType": 5126,
                "type": "VEC3",
                "count": 3,
                "sparse": {
                    "count": 10**9,
                    "indices": {"bufferView": 0, "componentType": 5125},
                    "values": {"bufferView": 0},
                },
            }
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
    }
    path = tmp_path / "sparse.gltf"
    path.write_text(json.dumps(doc))
    with pytest.raises(AssetError, match="sparse count 1000000000 is more than its 3 elements"):
        load_gltf(path)


def test_a_blank_font_page_over_the_limits_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "f.fnt"
    path.write_text(
        "info face=x size=8\ncommon lineHeight=8 base=6 scaleW=65535 scaleH=65535\n"
        'page id=0 file="gone.png"\n'
    )
    with pytest.raises(AssetError, match="65535x65535 pixels, over the limit"):
        load_font(path, blank_pages=True)
