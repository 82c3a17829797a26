"""Every path an asset names stays in the asset's folder, for every loader: escapes, absolute
paths, URI schemes and symlinks out are refused with an error naming the reference, even
where the file would be missing (which alone only warns)."""

from __future__ import annotations

import base64
import json
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.assets.bmfont import load_font
from engine.assets.cubemap import FACE_NAMES, load_cubemap
from engine.assets.loader import load_model
from engine.errors import AssetError

HOSTILE = [
    "../outside.png",
    "sub/../../outside.png",
    "..\\outside.png",
    "/etc/passwd",
    "C:\\outside.png",
    "file:///etc/passwd",
    "http://example.com/x.png",
    "link.png",  # a symlink in the folder that leads out of it
]
TRIANGLE_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n"
TRIANGLE_BYTES = np.array([0, 0, 0, 1, 0, 0, 0, 1, 0], np.float32).tobytes()


def _folder(tmp_path: Path) -> Path:
    """``tmp_path/asset`` holding ``link.png`` -> ``tmp_path/outside.png``, which exists."""
    Image.new("RGB", (2, 2)).save(tmp_path / "outside.png")
    folder = tmp_path / "asset"
    folder.mkdir()
    (folder / "link.png").symlink_to(tmp_path / "outside.png")
    return folder


def _obj_mtllib(folder: Path, ref: str) -> Path:
    (folder / "m.obj").write_text(f"mtllib {ref}\n" + TRIANGLE_OBJ)
    return folder / "m.obj"


def _obj_texture(folder: Path, ref: str) -> Path:
    (folder / "m.mtl").write_text(f"newmtl a\nmap_Kd {ref}\n")
    (folder / "m.obj").write_text("mtllib m.mtl\nusemtl a\n" + TRIANGLE_OBJ)
    return folder / "m.obj"


def _gltf(folder: Path, buffer_uri: str | None, image_uri: str | None) -> Path:
    data = "data:application/octet-stream;base64," + base64.b64encode(TRIANGLE_BYTES).decode()
    size = len(TRIANGLE_BYTES)
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"uri": buffer_uri or data, "byteLength": size}],
        "bufferViews": [{"buffer": 0, "byteLength": size}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 3}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
        "materials": [{}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
    }
    if image_uri is not None:
        doc["images"] = [{"uri": image_uri}]
        doc["textures"] = [{"source": 0}]
        doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    (folder / "m.gltf").write_text(json.dumps(doc))
    return folder / "m.gltf"


def _dae(folder: Path, ref: str) -> Path:
    escaped = ref.replace("&", "&amp;").replace("<", "&lt;")
    (folder / "m.dae").write_text(
        '<?xml version="1.0"?>'
        '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">'
        f'<library_images><image id="img"><init_from>{escaped}</init_from></image>'
        "</library_images><library_effects><effect id='fx'><profile_COMMON>"
        '<newparam sid="s"><surface type="2D"><init_from>img</init_from></surface></newparam>'
        '<newparam sid="p"><sampler2D><source>s</source></sampler2D></newparam>'
        '<technique sid="t"><lambert><diffuse><texture texture="p" texcoord="UV"/></diffuse>'
        "</lambert></technique></profile_COMMON></effect></library_effects>"
        '<library_materials><material id="mat"><instance_effect url="#fx"/></material>'
        "</library_materials><library_geometries><geometry id='g'><mesh>"
        '<source id="pos"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>'
        '<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" '
        'type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>'
        "</accessor></technique_common></source>"
        '<vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>'
        '<triangles count="1" material="m"><input semantic="VERTEX" source="#v" offset="0"/>'
        "<p>0 1 2</p></triangles></mesh></geometry></library_geometries>"
        '<library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g">'
        '<bind_material><technique_common><instance_material symbol="m" target="#mat"/>'
        "</technique_common></bind_material></instance_geometry></node></visual_scene>"
        '</library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>'
    )
    return folder / "m.dae"


MODELS: dict[str, Callable[[Path, str], Path]] = {
    "obj mtllib": _obj_mtllib,
    "obj map_Kd": _obj_texture,
    "gltf buffer": lambda folder, ref: _gltf(folder, ref, None),
    "gltf image": lambda folder, ref: _gltf(folder, None, ref),
    "dae image": _dae,
}


TEXTURES = ("obj map_Kd", "gltf image", "dae image")


@pytest.mark.parametrize("ref", HOSTILE)
@pytest.mark.parametrize("kind", sorted(MODELS))
def test_model_references_out_of_the_folder_are_refused(tmp_path: Path, kind: str, ref: str):
    """Strict, every reference out of the folder is refused; lenient, all but textures."""
    path = MODELS[kind](_folder(tmp_path), ref)
    for strict in (True,) if kind in TEXTURES else (False, True):
        with pytest.raises(AssetError, match="refuses") as info:
            load_model(path, strict=strict)
        holder = path if kind == "gltf image" else _holder(path, kind)
        assert info.value.path in (str(holder), str(path))
        assert repr(ref) in str(info.value) or ref[:80] in str(info.value)  # names it


@pytest.mark.parametrize("ref", HOSTILE)
@pytest.mark.parametrize("kind", TEXTURES)
def test_a_texture_out_of_the_folder_is_the_placeholder_and_never_read(
    tmp_path: Path, kind: str, ref: str, caplog
):
    """Blender and assimp load a model whose texture is ``./../X/bottom.tga``: lenient, it
    draws the placeholder with one warning naming the reference, and nothing is read."""
    import logging

    from engine.assets.lenient import placeholder_texture

    path = MODELS[kind](_folder(tmp_path), ref)
    with caplog.at_level(logging.WARNING, logger="engine.assets"):
        model = load_model(path)
    assert model.triangle_count == 1
    assert model.parts[0].material.texture is placeholder_texture()
    (warning,) = [r.getMessage() for r in caplog.records]
    assert "refuses file reference" in warning and "referenced by" in warning


def _holder(path: Path, kind: str) -> Path:
    return path.with_suffix(".mtl") if kind == "obj map_Kd" else path  # the file naming it


@pytest.mark.parametrize("kind", sorted(MODELS))
def test_the_same_models_load_with_a_reference_inside(tmp_path: Path, kind: str):
    folder = _folder(tmp_path)
    Image.new("RGB", (2, 2)).save(folder / "inside.png")
    ref = "inside.png"
    if kind == "obj mtllib":
        (folder / "inside.mtl").write_text("newmtl a\n")
        ref = "inside.mtl"
    elif kind == "gltf buffer":
        (folder / "inside.bin").write_bytes(TRIANGLE_BYTES)
        ref = "inside.bin"
    assert load_model(MODELS[kind](folder, ref), strict=True).triangle_count == 1


@pytest.mark.parametrize("ref", HOSTILE)
def test_font_pages_out_of_the_folder_are_refused(tmp_path: Path, ref: str):
    folder = _folder(tmp_path)
    path = folder / "f.fnt"
    path.write_text(
        "info face=x size=8\ncommon lineHeight=8 base=6 scaleW=2 scaleH=2\n"
        f'page id=0 file="{ref}"\nchar id=65 x=0 y=0 width=1 height=1 xoffset=0 yoffset=0 '
        "xadvance=2\n"
    )
    for blank_pages in (False, True):
        with pytest.raises(AssetError, match="refuses file reference") as info:
            load_font(path, blank_pages=blank_pages)
        assert info.value.path == str(path)


def test_a_cube_map_face_linked_out_of_the_folder_is_refused(tmp_path: Path):
    folder = _folder(tmp_path)
    (folder / "link.png").unlink()
    for name in FACE_NAMES[1:]:
        Image.new("RGB", (2, 2)).save(folder / f"{name}.png")
    (folder / "right.png").symlink_to(tmp_path / "outside.png")
    with pytest.raises(AssetError, match="leads out of"):
        load_cubemap(folder)
    (folder / "right.png").unlink()
    Image.new("RGB", (2, 2)).save(folder / "right.png")
    assert load_cubemap(folder).size == 2


def test_gltf_data_uris_are_the_only_scheme_read(tmp_path: Path):
    path = _gltf(tmp_path, None, "data:image/png;base64,")
    with pytest.raises(AssetError, match="image data is empty"):
        load_model(path)


def test_nothing_an_asset_holds_is_evaluated_or_unpickled():
    """No loader may hand file contents to eval/exec, pickle, or numpy's pickle path."""
    sources = Path(__file__).resolve().parents[1] / "engine"
    banned = re.compile(r"\b(eval|exec)\(|\bpickle\b|allow_pickle=True|yaml\.load|\bmarshal\b")
    found = [
        f"{path.name}: {match.group()}"
        for path in sources.rglob("*.py")
        for match in banned.finditer(path.read_text())
    ]
    assert found == []
    # The asset cache's entries are raw bytes under a JSON table: object dtypes are refused.
    assert "dtype.hasobject" in (sources / "assets" / "cache.py").read_text()
