"""glTF loading: every binary layout, the scene graph, materials, and refusal of broken files.

Files are generated in code by ``GltfDoc`` so each test states exactly the feature it covers.
"""

from __future__ import annotations

import base64
import io
import json
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from engine.assets.gltf import load_gltf
from engine.assets.loader import load_model
from engine.errors import AssetError
from tests.conftest import require_testdata
from tests.documents import F32, TRIANGLE, U8, U16, U32, GltfDoc, glb_bytes, refused_gltf


def _png(size: tuple[int, int] = (3, 2), color: tuple[int, int, int] = (10, 200, 30)) -> bytes:
    out = io.BytesIO()
    Image.new("RGB", size, color).save(out, "PNG")
    return out.getvalue()


@pytest.mark.parametrize("mode", ["bin", "data", "glb"])
def test_indexed_triangle_in_every_container(tmp_path: Path, mode: str) -> None:
    doc = GltfDoc()
    doc.triangle(np.array([0, 1, 2], np.uint16))
    model = load_gltf(doc.write(tmp_path, "m.glb" if mode == "glb" else "m.gltf", mode))
    (part,) = model.parts
    assert np.allclose(part.mesh.positions, TRIANGLE)
    assert part.mesh.indices.tolist() == [0, 1, 2]
    assert np.allclose(part.mesh.normals, [0, 0, 1])  # computed: the file has none
    assert np.all(part.mesh.uvs == 0) and part.mesh.joints is None
    assert np.array_equal(part.matrix, np.eye(4)) and part.matrix.dtype == np.float32


@pytest.mark.parametrize(("ctype", "dtype"), [(U8, np.uint8), (U32, np.uint32)])
def test_u8_and_u32_indices(tmp_path: Path, ctype: int, dtype: type) -> None:
    doc = GltfDoc()
    doc.triangle(np.array([2, 1, 0], dtype), ctype)
    assert load_gltf(doc.write(tmp_path)).parts[0].mesh.indices.tolist() == [2, 1, 0]


def test_no_indices_generates_a_sequence(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.triangle()
    assert load_gltf(doc.write(tmp_path)).parts[0].mesh.indices.tolist() == [0, 1, 2]


def test_interleaved_buffer_with_stride_and_uv_flip(tmp_path: Path) -> None:
    doc = GltfDoc()
    uvs = np.array([[0.0, 0.0], [1.0, 0.25], [0.5, 1.0]], np.float32)
    normals = np.tile(np.array([0, 0, -1], np.float32), (3, 1))
    interleaved = np.hstack([TRIANGLE, normals, uvs]).astype(np.float32)  # 32-byte records
    view = doc.view(interleaved.tobytes(), stride=32)
    attributes = {
        "POSITION": doc.accessor(view, F32, "VEC3", 3),
        "NORMAL": doc.accessor(view, F32, "VEC3", 3, byteOffset=12),
        "TEXCOORD_0": doc.accessor(view, F32, "VEC2", 3, byteOffset=24),
    }
    doc.node(mesh=doc.mesh(attributes))
    mesh = load_gltf(doc.write(tmp_path)).parts[0].mesh
    assert np.allclose(mesh.positions, TRIANGLE)
    assert np.allclose(mesh.normals, normals)  # the file's normals win over computed ones
    assert np.allclose(mesh.uvs, [[0.0, 1.0], [1.0, 0.75], [0.5, 0.0]])  # v' = 1 - v


def test_normalised_u8_uvs(tmp_path: Path) -> None:
    doc = GltfDoc()
    uv8 = np.array([[0, 255], [255, 0], [51, 102]], np.uint8)
    uv8 = np.hstack([uv8, np.zeros((3, 2), np.uint8)])  # pad each element to 4 bytes
    attributes = {
        "POSITION": doc.add(TRIANGLE, F32, "VEC3"),
        "TEXCOORD_0": doc.accessor(doc.view(uv8.tobytes(), 4), U8, "VEC2", 3, normalized=True),
    }
    doc.node(mesh=doc.mesh(attributes))
    mesh = load_gltf(doc.write(tmp_path)).parts[0].mesh
    assert np.allclose(mesh.uvs, [[0.0, 0.0], [1.0, 1.0], [0.2, 0.6]])


def test_texture_samples_the_uv_set_its_material_names(tmp_path: Path) -> None:
    doc = GltfDoc()
    uv16 = np.array([[0, 65535], [65535, 0], [13107, 0]], np.uint16)
    attributes = {
        "POSITION": doc.add(TRIANGLE, F32, "VEC3"),
        "TEXCOORD_0": doc.add(np.full((3, 2), 0.5, np.float32), F32, "VEC2"),
        "TEXCOORD_1": doc.add(uv16, U16, "VEC2", normalized=True),
    }
    doc.json["images"] = [{"bufferView": doc.view(_png())}]
    doc.json["textures"] = [{"source": 0}]
    texture = {"index": 0, "texCoord": 1}
    doc.json["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": texture}}]
    doc.node(mesh=doc.mesh(attributes, material=0))
    mesh = load_gltf(doc.write(tmp_path)).parts[0].mesh
    assert np.allclose(mesh.uvs, [[0.0, 0.0], [1.0, 1.0], [0.2, 1.0]])


def test_sparse_accessor_overrides_base_and_zeros(tmp_path: Path) -> None:
    doc = GltfDoc()
    base = doc.view(np.zeros((3, 3), np.float32).tobytes())
    sparse = {
        "count": 2,
        "indices": {
            "bufferView": doc.view(np.array([1, 2], np.uint8).tobytes()),
            "componentType": U8,
        },
        "values": {"bufferView": doc.view(TRIANGLE[1:].tobytes())},
    }
    positions = doc.accessor(base, F32, "VEC3", 3, sparse=sparse)
    normals = doc.accessor(
        None,
        F32,
        "VEC3",
        3,
        sparse={
            **sparse,
            "values": {"bufferView": doc.view(np.ones((2, 3), np.float32).tobytes())},
        },
    )
    doc.node(mesh=doc.mesh({"POSITION": positions, "NORMAL": normals}))
    mesh = load_gltf(doc.write(tmp_path)).parts[0].mesh
    assert np.allclose(mesh.positions, TRIANGLE)
    assert np.allclose(mesh.normals, [[0, 0, 0], [1, 1, 1], [1, 1, 1]])


def test_sparse_index_beyond_count_is_refused(tmp_path: Path) -> None:
    doc = GltfDoc()
    sparse = {
        "count": 1,
        "indices": {
            "bufferView": doc.view(np.array([7], np.uint32).tobytes()),
            "componentType": U32,
        },
        "values": {"bufferView": doc.view(np.ones(3, np.float32).tobytes())},
    }
    doc.node(mesh=doc.mesh({"POSITION": doc.accessor(None, F32, "VEC3", 3, sparse=sparse)}))
    refused_gltf(doc.write(tmp_path), "sparse index 7 >= count 3")


def test_node_trs_hierarchy_composes_parent_times_child(tmp_path: Path) -> None:
    doc = GltfDoc()
    mesh = doc.mesh({"POSITION": doc.add(TRIANGLE, F32, "VEC3")})
    half = np.sqrt(0.5)
    rotation = [0, 0, half, half]  # 90 degrees about z, x -> y
    child = doc.node(
        root=False, mesh=mesh, translation=[0, 0, 1], rotation=rotation, scale=[2, 3, 4]
    )
    doc.node(translation=[10, 0, 0], children=[child])
    matrix_child = doc.node(
        root=False, mesh=mesh, matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1]
    )
    doc.node(scale=[3, 3, 3], children=[matrix_child])
    model = load_gltf(doc.write(tmp_path))
    trs, matrix = model.parts
    # scale, then rotate, then translate, then the parent's translation
    assert np.allclose(trs.matrix @ [1, 0, 0, 1], [10, 2, 1, 1], atol=1e-6)
    assert np.allclose(matrix.matrix @ [1, 0, 0, 1], [3, 15, 0, 1])  # column-major translation
    assert trs.mesh is matrix.mesh  # one mesh instanced twice is one MeshData


def test_material_colour_texture_and_double_sided(tmp_path: Path) -> None:
    doc = GltfDoc()
    (tmp_path / "tex").mkdir()
    (tmp_path / "tex" / "a b.png").write_bytes(_png((5, 4)))
    doc.json["images"] = [{"uri": "tex/a%20b.png"}]
    doc.json["textures"] = [{"source": 0}]
    doc.json["materials"] = [
        {
            "name": "painted",
            "doubleSided": True,
            "pbrMetallicRoughness": {
                "baseColorFactor": [0.5, 0.25, 1, 0.8],
                "baseColorTexture": {"index": 0},
            },
        }
    ]
    doc.triangle(material=0)
    doc.triangle(material=0)
    first, second = load_gltf(doc.write(tmp_path)).parts
    material = first.material
    assert material.name == "painted" and material.double_sided
    assert material.base_color == pytest.approx((0.5, 0.25, 1.0, 0.8))
    assert material.texture is not None and (material.texture.width, material.texture.height) == (
        5,
        4,
    )
    assert second.material is material


def test_image_embedded_in_buffer_view_of_a_glb(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.json["images"] = [
        {"bufferView": doc.view(_png((7, 3), (255, 0, 0))), "mimeType": "image/png"}
    ]
    doc.json["textures"] = [{"source": 0}]
    doc.json["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    doc.triangle(material=0)
    texture = load_gltf(doc.write(tmp_path, "m.glb", "glb")).parts[0].material.texture
    assert texture is not None and texture.pixels.shape == (3, 7, 4)
    assert texture.pixels[0, 0].tolist() == [255, 0, 0, 255]


def test_image_as_data_uri(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.json["images"] = [
        {"uri": "data:image/png;base64," + base64.b64encode(_png((2, 6))).decode()}
    ]
    doc.json["textures"] = [{"source": 0}]
    doc.json["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    doc.triangle(material=0)
    texture = load_gltf(doc.write(tmp_path, mode="data")).parts[0].material.texture
    assert texture is not None and (texture.width, texture.height) == (2, 6)


def test_skinned_primitive_has_joints_weights_and_bind_placement(tmp_path: Path) -> None:
    doc = GltfDoc()
    joints = np.array([[0, 1, 0, 0]] * 3, np.uint8)
    weights = np.array([[0.75, 0.25, 0, 0]] * 3, np.float32)
    attributes = {
        "POSITION": doc.add(TRIANGLE, F32, "VEC3"),
        "JOINTS_0": doc.add(joints, U8, "VEC4"),
        "WEIGHTS_0": doc.add(weights, F32, "VEC4"),
    }
    inverse_bind = np.tile(np.eye(4, dtype=np.float32), (2, 1, 1))
    inverse_bind[:, 3, :3] = [0, -2, 0]  # column-major: translation (0, -2, 0)
    joint_b = doc.node(root=False)
    joint_a = doc.node(translation=[0, 2, 0], children=[joint_b])
    doc.json["skins"] = [
        {"joints": [joint_a, joint_b], "inverseBindMatrices": doc.add(inverse_bind, F32, "MAT4")}
    ]
    doc.node(mesh=doc.mesh(attributes), skin=0, translation=[100, 0, 0])  # ignored for skins
    (part,) = load_gltf(doc.write(tmp_path)).parts
    assert part.mesh.joints is not None and part.mesh.joints.dtype == np.uint16
    assert part.mesh.joints.tolist() == joints.tolist()
    assert part.mesh.weights is not None and np.allclose(part.mesh.weights, weights)
    assert np.allclose(part.matrix, np.eye(4))  # joint world cancels its inverse bind matrix


def test_joint_beyond_the_skin_is_refused(tmp_path: Path) -> None:
    doc = GltfDoc()
    attributes = {
        "POSITION": doc.add(TRIANGLE, F32, "VEC3"),
        "JOINTS_0": doc.add(np.full((3, 4), 5, np.uint16), U16, "VEC4"),
        "WEIGHTS_0": doc.add(np.ones((3, 4), np.float32), F32, "VEC4"),
    }
    doc.json["skins"] = [{"joints": [doc.node()]}]
    doc.node(mesh=doc.mesh(attributes), skin=0)
    refused_gltf(doc.write(tmp_path), "joint beyond skin 0")


def test_model_loads_through_the_dispatcher(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.triangle()
    assert load_model(doc.write(tmp_path, "m.GLB", "glb")).triangle_count == 1


@pytest.mark.parametrize(
    "uri",
    [
        "../model.bin",
        "/etc/passwd",
        "%2e%2e/model.bin",
        "sub\\..\\..\\model.bin",
        "file:///etc/passwd",
        "http://example.com/model.bin",
    ],
)
def test_buffer_uri_escaping_the_folder_is_refused(tmp_path: Path, uri: str) -> None:
    doc = GltfDoc()
    doc.triangle()
    (tmp_path / "inner").mkdir()
    path = doc.write(tmp_path / "inner")
    (tmp_path / "model.bin").write_bytes(bytes(doc.blob))
    data = json.loads(path.read_text())
    data["buffers"][0]["uri"] = uri
    path.write_text(json.dumps(data))
    refused_gltf(path, "refuses")


def test_missing_external_buffer_names_the_file(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.triangle()
    path = doc.write(tmp_path)
    (tmp_path / "model.bin").unlink()
    error = refused_gltf(path, "file not found", "buffer 0")
    assert error.path == str((tmp_path / "model.bin").resolve())


def test_draco_requirement_is_refused(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.triangle()
    doc.json["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    doc.json["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    refused_gltf(doc.write(tmp_path), "KHR_draco_mesh_compression")


def _edit(doc: GltfDoc, section: str, index: int, **fields: Any) -> GltfDoc:
    doc.json[section][index].update(fields)
    return doc


def _indexed() -> GltfDoc:
    doc = GltfDoc()
    doc.triangle(np.array([0, 1, 2], np.uint16))
    return doc


@pytest.mark.parametrize(
    ("broken", "phrase"),
    [
        (lambda d: _edit(d, "accessors", 1, count=4), "needs bytes 0..8 of bufferView 1"),
        (lambda d: _edit(d, "accessors", 0, byteOffset=40), "needs bytes 40..76"),
        (lambda d: _edit(d, "bufferViews", 1, byteLength=500), "but buffer 0 has"),
        (lambda d: _edit(d, "bufferViews", 0, byteStride=6), "byteStride 6"),
        (lambda d: _edit(d, "accessors", 0, componentType=5130), "componentType 5130"),
        (lambda d: _edit(d, "accessors", 0, type="VEC2"), "type 'VEC2'"),
        (lambda d: _edit(d, "accessors", 0, count=0), "count must be an integer >= 1"),
        (
            lambda d: _edit(d, "nodes", 0, mesh=4),
            "node 0 refers to mesh 4, but the file defines only mesh 0",
        ),
        (
            lambda d: _edit(d, "nodes", 0, skin=0),
            "node 0 refers to skin 0, but the file defines no skins",
        ),
        (lambda d: _edit(d, "nodes", 0, children=[0]), "cycle"),
        (lambda d: _edit(d, "scenes", 0, nodes=[0, 0]), "appears twice"),
        (
            lambda d: d.json.update(scene=3) or d,
            "the default scene refers to scene 3, but the file defines only scene 0",
        ),
        (lambda d: d.json.update(asset={"version": "1.0"}) or d, "only glTF 2.x"),
        (lambda d: d.json["meshes"][0]["primitives"][0].update(mode=1) or d, "mode 1"),
        (
            lambda d: d.json["meshes"][0]["primitives"][0].update(material=2) or d,
            "mesh 0 primitive 0 refers to material 2, but the file defines no materials",
        ),
        (lambda d: d.json["meshes"][0]["primitives"][0].update(attributes={}) or d, "no POSITION"),
    ],
)
def test_structural_defects_are_refused(tmp_path: Path, broken: Any, phrase: str) -> None:
    refused_gltf(broken(_indexed()).write(tmp_path), phrase)


def test_index_out_of_range_is_refused(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.triangle(np.array([0, 1, 3], np.uint16))
    refused_gltf(doc.write(tmp_path), "index 3 >= vertex count 3")


def test_index_count_not_whole_triangles_is_refused(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.triangle(np.array([0, 1], np.uint16))
    refused_gltf(doc.write(tmp_path), "not whole triangles")


@pytest.mark.parametrize(
    ("declared", "phrase"), [(1000, "declares 1000 bytes"), (4, "declares 4 bytes")]
)
def test_buffer_length_must_match_its_data(tmp_path: Path, declared: int, phrase: str) -> None:
    path = _indexed().write(tmp_path)
    data = json.loads(path.read_text())
    data["buffers"][0]["byteLength"] = declared
    path.write_text(json.dumps(data))
    refused_gltf(path, phrase)


def test_glb_binary_chunk_shorter_than_buffer_is_refused(tmp_path: Path) -> None:
    doc = _indexed()
    path = doc.write(tmp_path, "m.glb", "glb")
    text = json.dumps({**doc.json, "buffers": [{"byteLength": len(doc.blob) + 64}]}).encode()
    path.write_bytes(glb_bytes(text, bytes(doc.blob)))
    refused_gltf(path, "GLB BIN chunk has")


@pytest.mark.parametrize(
    ("mutate", "phrase"),
    [
        (lambda b: b[:8], "header truncated"),
        (lambda b: b"glTF" + struct.pack("<I", 1) + b[8:], "version 1"),
        (
            lambda b: b[:8] + struct.pack("<I", len(b) + 4) + b[12:] + b"\0\0\0\0",
            "chunk 2 header truncated",
        ),
        (lambda b: b[:8] + struct.pack("<I", len(b) - 4) + b[12:-4], "remain"),
        (lambda b: b[:-4], "declares"),
        (lambda b: b[:16] + b"BIN\0" + b[20:], "does not start with a JSON chunk"),
    ],
)
def test_broken_glb_containers_are_refused(tmp_path: Path, mutate: Any, phrase: str) -> None:
    good = _indexed().write(tmp_path, "m.glb", "glb").read_bytes()
    path = tmp_path / "broken.glb"
    path.write_bytes(mutate(good))
    refused_gltf(path, phrase)


@pytest.mark.parametrize(
    ("text", "phrase"),
    [
        ('{"asset": {"version": "2.0"}', "invalid JSON"),
        ("[1, 2]", "not an object"),
        ('{"asset": {"version": "2.0"}, "nodes": {"a": 1}}', "JSON does not fit glTF"),
        (
            '{"asset": {"version": "2.0"}, "scenes": [{"nodes": ["x"]}]}',
            "JSON does not fit glTF (ValueError",
        ),
        (
            '{"asset": {"version": "2.0"}, "scenes": [{"nodes": [5]}]}',
            "the scene refers to node 5, but the file defines no nodes",
        ),
    ],
)
def test_bad_json_is_refused(tmp_path: Path, text: str, phrase: str) -> None:
    path = tmp_path / "bad.gltf"
    path.write_text(text)
    refused_gltf(path, phrase)


def test_missing_file(tmp_path: Path) -> None:
    refused_gltf(tmp_path / "nothing.gltf", "not found")


def _box_models() -> list[Any]:
    static = require_testdata() / "gltf" / "static"
    names = ["BoxTextured.glb", "BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-Embedded.gltf"]
    return [load_gltf(static / name) for name in names]


def test_box_textured_is_the_same_in_all_three_containers() -> None:
    models = _box_models()
    for model in models:
        (part,) = model.parts
        assert part.mesh.triangle_count == 12 and len(part.mesh.positions) == 24
        assert part.material.texture is not None
        assert np.allclose(part.matrix @ [0, 1, 0, 0], [0, 0, -1, 0])  # the file's Z-up matrix
    first = models[0].parts[0]
    for model in models[1:]:
        part = model.parts[0]
        assert np.array_equal(part.mesh.positions, first.mesh.positions)
        assert np.array_equal(part.mesh.uvs, first.mesh.uvs)
        assert part.material.texture.pixels.shape == first.material.texture.pixels.shape
    assert first.mesh.uvs[:, 1].max() == pytest.approx(1.0)


@pytest.mark.parametrize("name", ["RiggedSimple.glb", "SimpleSkin.gltf", "Fox.glb"])
def test_skinned_samples_load_with_joints_and_weights(name: str) -> None:
    model = load_gltf(require_testdata() / "gltf" / "skinned" / name)
    assert model.parts
    for part in model.parts:
        mesh = part.mesh
        assert mesh.joints is not None and mesh.joints.shape == (len(mesh.positions), 4)
        assert mesh.weights is not None and np.allclose(mesh.weights.sum(axis=1), 1.0, atol=0.02)
        assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-3)


def test_fox_has_no_indices_or_normals_but_loads() -> None:
    (part,) = load_gltf(require_testdata() / "gltf" / "skinned" / "Fox.glb").parts
    assert part.mesh.indices.tolist() == list(range(len(part.mesh.positions)))
    assert part.mesh.joints.max() < 24
    assert part.material.texture is not None and part.material.texture.width == 1024
    assert part.mesh.uvs.min() >= 0.0 and part.mesh.uvs.max() <= 1.0


def test_rigged_simple_is_placed_in_bind_pose() -> None:
    (part,) = load_gltf(require_testdata() / "gltf" / "skinned" / "RiggedSimple.glb").parts
    # The cylinder is modelled along z; its bind pose stands it up along y.
    world = (part.matrix[:3, :3] @ part.mesh.positions.T).T
    extent = world.max(axis=0) - world.min(axis=0)
    assert extent[1] > 3 * extent[0] and extent[1] > 3 * extent[2]


def _validator_files() -> list[Path]:
    folder = require_testdata() / "gltf" / "edge" / "validator"
    return sorted(p for p in folder.iterdir() if p.name != "glb_valid.glb")


def test_validator_valid_control_loads() -> None:
    model = load_gltf(require_testdata() / "gltf" / "edge" / "validator" / "glb_valid.glb")
    assert model.parts == []


def test_every_broken_validator_file_is_refused_naming_it() -> None:
    files = _validator_files()
    assert len(files) >= 8
    for path in files:
        with pytest.raises(AssetError) as info:
            load_gltf(path)
        assert path.name in str(info.value)


def _textured_by_uri(tmp_path: Path, uri: str) -> Path:
    doc = GltfDoc()
    doc.json["images"] = [{"uri": uri}]
    doc.json["textures"] = [{"source": 0}]
    doc.json["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    doc.triangle(material=0)
    return doc.write(tmp_path)


def test_a_missing_image_file_is_the_placeholder_and_a_warning(tmp_path: Path, caplog) -> None:
    from engine.assets.lenient import placeholder_texture

    path = _textured_by_uri(tmp_path, "gone.png")
    assert load_gltf(path).parts[0].material.texture is placeholder_texture()
    (record,) = caplog.records
    assert record.levelname == "WARNING"
    assert str(path) in record.getMessage() and "gone.png not found" in record.getMessage()
    error = _refused_strictly(path)
    assert error.path == str((tmp_path / "gone.png").resolve())


def _refused_strictly(path: Path) -> AssetError:
    with pytest.raises(AssetError) as info:
        load_gltf(path, strict=True)
    return info.value


def _textured_from_image_3(doc: GltfDoc) -> None:
    doc.json["textures"] = [{"source": 3}]
    doc.json["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    doc.json["meshes"][0]["primitives"][0]["material"] = 0


@pytest.mark.parametrize(
    ("broken", "phrase"),
    [
        (_textured_from_image_3, "texture 0 refers to image 3, but the file defines no images"),
        (
            lambda d: d.json["accessors"][0].update(bufferView=9),
            "POSITION) refers to bufferView 9, but the file defines only bufferViews 0..1",
        ),
        (
            lambda d: d.json["meshes"][0]["primitives"][0].update(indices=7),
            "mesh 0 primitive 0 indices refers to accessor 7, but the file defines only "
            "accessors 0..1",
        ),
        (
            lambda d: d.json["bufferViews"][0].update(buffer=2),
            "bufferView 0 refers to buffer 2, but the file defines only buffer 0",
        ),
        (
            lambda d: d.json.update(skins=[{"joints": [4]}]),
            "skin 0 joint 0 refers to node 4, but the file defines only node 0",
        ),
    ],
)
def test_reference_errors_say_what_refers_to_what(tmp_path: Path, broken: Any, phrase: str):
    doc = _indexed()
    broken(doc)
    refused_gltf(doc.write(tmp_path), phrase)
