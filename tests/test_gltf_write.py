"""engine.assets.gltf_write: the .glb container and the glTF rules it keeps (alignment, bounds,
column-major matrices, skinned nodes at the root), and models read back by load_gltf as they
were written: plain parts, skinned and rigid parts of an animated model, clips of every kind."""

import base64
import json
import struct

import numpy as np
import pytest

from engine.animation.posing import pose_at
from engine.animation.skeleton import SkeletonData
from engine.assets.gltf import load_gltf
from engine.assets.gltf_accessors import split_glb
from engine.assets.gltf_write import describe, save_glb
from engine.assets.mesh import ImageData, Material, Model, ModelPart
from engine.assets.shapes import box, transform_matrix, uv_sphere
from engine.errors import AssetError
from tests.helpers import arm_model, skinned, translate


def _skin(mesh, palette):
    points = np.c_[mesh.positions.astype(np.float64), np.ones(len(mesh.positions))]
    out = np.zeros((len(points), 3))
    for k in range(4):
        out += (
            mesh.weights[:, k, None]
            * np.einsum("nij,nj->ni", palette[mesh.joints[:, k]], points)[:, :3]
        )
    return out


def _all_skinned(model, clip, t):
    _, palette = pose_at(model.skeleton, model.animations, clip, t)
    points = np.concatenate([_skin(p.mesh, palette) for p in model.parts])
    return points[np.lexsort(points.T)]


def test_glb_container_and_the_rules_glTF_sets(tmp_path):
    path = save_glb(arm_model(), tmp_path / "arm.glb")
    data = path.read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data)
    assert (magic, version, length) == (b"glTF", 2, len(data))
    json_length, json_kind = struct.unpack_from("<II", data, 12)
    assert json_kind == 0x4E4F534A and json_length % 4 == 0
    bin_length, bin_kind = struct.unpack_from("<II", data, 20 + json_length)
    assert bin_kind == 0x004E4942 and bin_length % 4 == 0
    assert 28 + json_length + bin_length == len(data)
    doc = describe(path)
    assert doc["asset"]["version"] == "2.0"
    assert doc["buffers"] == [{"byteLength": bin_length}]
    for view in doc["bufferViews"]:
        assert view.get("byteOffset", 0) % 4 == 0
        assert view.get("byteOffset", 0) + view["byteLength"] <= bin_length
    accessors = doc["accessors"]
    for mesh in doc["meshes"]:
        for primitive in mesh["primitives"]:
            position = accessors[primitive["attributes"]["POSITION"]]
            assert len(position["min"]) == len(position["max"]) == 3
            if "JOINTS_0" in primitive["attributes"]:
                assert accessors[primitive["attributes"]["JOINTS_0"]]["componentType"] == 5123
                assert accessors[primitive["attributes"]["WEIGHTS_0"]]["componentType"] == 5126
    for animation in doc["animations"]:
        for sampler in animation["samplers"]:
            assert "min" in accessors[sampler["input"]] and "max" in accessors[sampler["input"]]
    roots = doc["scenes"][doc["scene"]]["nodes"]
    for skin in doc["skins"]:
        assert len(set(skin["joints"])) == len(skin["joints"])
    for index, node in enumerate(doc["nodes"]):
        if "skin" in node:  # at the root, untransformed
            assert index in roots
            assert not {"matrix", "translation", "rotation", "scale"} & node.keys()
    rigid = [n for n in doc["nodes"] if "mesh" in n and "skin" not in n]
    assert len(rigid) == 1 and doc["nodes"].index(rigid[0]) in doc["nodes"][1]["children"]


def test_inverse_binds_are_column_major(tmp_path):
    path = save_glb(arm_model(), tmp_path / "arm.glb")
    doc = describe(path)
    data = path.read_bytes()
    start = 28 + struct.unpack_from("<I", data, 12)[0]
    skin = doc["skins"][0]
    accessor = doc["accessors"][skin["inverseBindMatrices"]]
    view = doc["bufferViews"][accessor["bufferView"]]
    offset = start + view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    first = np.frombuffer(data, "<f4", 16, offset)
    np.testing.assert_allclose(first[12:15], [0.0, -1.0, 0.0])  # translation last, as glTF's


def test_plain_parts_round_trip(tmp_path):
    pixels = np.zeros((4, 8, 4), np.uint8)
    pixels[..., 0] = np.arange(8) * 30
    pixels[..., 3] = 255
    pixels[0, :, 1] = 200  # the top row, so a flipped image would show
    texture = ImageData(pixels)
    material = Material("leafy", (0.5, 0.8, 0.2, 1.0), texture, double_sided=True, alpha_cutoff=0.4)
    matrix = transform_matrix((1.0, 2.0, 3.0), 0.7, (1.0, 2.0, 1.0))
    model = Model(
        [ModelPart(uv_sphere(1.0, 6, 8), material, matrix), ModelPart(box(1, 2, 3), Material())]
    )
    loaded = load_gltf(save_glb(model, tmp_path / "plain.glb"))
    assert loaded.skeleton is None and loaded.animations == []
    assert len(loaded.parts) == 2
    for part, back in zip(model.parts, loaded.parts, strict=True):
        np.testing.assert_allclose(back.matrix, part.matrix, atol=1e-6)
        np.testing.assert_allclose(back.mesh.positions, part.mesh.positions, atol=1e-6)
        np.testing.assert_allclose(back.mesh.normals, part.mesh.normals, atol=1e-6)
        np.testing.assert_allclose(back.mesh.uvs, part.mesh.uvs, atol=1e-6)
        np.testing.assert_array_equal(back.mesh.indices, part.mesh.indices)
    leafy = loaded.parts[0].material
    assert leafy.base_color == pytest.approx(material.base_color)
    assert leafy.double_sided
    np.testing.assert_array_equal(leafy.texture.pixels, pixels)
    doc = describe(tmp_path / "plain.glb")
    assert doc["materials"][0]["alphaMode"] == "MASK"
    assert "matrix" not in doc["nodes"][1]  # identity: left out


def test_normal_mapped_tangents_round_trip(tmp_path):
    normal = np.full((4, 4, 4), 255, np.uint8)
    normal[..., :3] = (128, 128, 255)
    part = ModelPart(uv_sphere(1.0, 6, 8), Material(normal_map=ImageData(normal)))
    loaded = load_gltf(save_glb(Model([part]), tmp_path / "bumpy.glb"))
    np.testing.assert_allclose(loaded.parts[0].mesh.tangents, part.mesh.tangents, atol=1e-6)
    assert "normalTexture" in describe(tmp_path / "bumpy.glb")["materials"][0]


def test_animated_model_round_trip(tmp_path):
    model = arm_model()
    loaded = load_gltf(save_glb(model, tmp_path / "arm.glb"))
    assert loaded.skeleton.names[:2] == ("root", "arm")
    assert [c.name for c in loaded.animations] == ["swing", "mixed"]
    for clip in model.animations:
        back = next(c for c in loaded.animations if c.name == clip.name)
        assert back.duration == pytest.approx(clip.duration)
        for t in (0.0, 0.3, 0.75, 1.0):
            np.testing.assert_allclose(
                _all_skinned(loaded, clip.name, t), _all_skinned(model, clip.name, t), atol=1e-5
            )


def test_a_part_naming_one_node_twice_is_refused(tmp_path):
    skeleton = SkeletonData(
        ("root",), [-1], [[0, 0, 0]], [[0, 0, 0, 1]], [[1, 1, 1]], [0, 0],
        [np.eye(4), translate(0, -1, 0)],
    )  # fmt: skip
    part = ModelPart(skinned(box(1, 1, 1), [0, 1], [0.5, 0.5]), Material())
    with pytest.raises(ValueError, match="share a node"):
        save_glb(Model([part], skeleton=skeleton), tmp_path / "bad.glb")


def test_emissive_and_unlit_materials_round_trip_as_gltf_has_them(tmp_path):
    glow = Material(name="glass", emissive=(1.0, 0.6, 0.2))
    flat = Material(name="sign", unlit=True)
    model = Model([ModelPart(box(1, 1, 1), glow), ModelPart(box(1, 1, 1), flat)])
    path = tmp_path / "lamp.glb"
    save_glb(model, path)
    text = json.loads(split_glb(path.read_bytes(), path)[0])
    assert text["extensionsUsed"] == ["KHR_materials_unlit"]
    # glTF's emissiveFactor is linear light; the engine's emissive is sRGB, like base_color.
    np.testing.assert_allclose(text["materials"][0]["emissiveFactor"], [1.0, 0.6**2.2, 0.2**2.2])
    loaded = {p.material.name: p.material for p in load_gltf(path).parts}
    np.testing.assert_allclose(loaded["glass"].emissive, (1.0, 0.6, 0.2), atol=1e-6)
    assert loaded["sign"].unlit and not loaded["glass"].unlit


def test_a_negative_emissive_factor_is_refused_by_name(tmp_path):
    model = Model([ModelPart(box(1, 1, 1), Material(name="glass", emissive=(1.0, 0.5, 0.5)))])
    good = tmp_path / "bad.gltf"
    save_glb(model, tmp_path / "lamp.glb")
    chunk, binary = split_glb((tmp_path / "lamp.glb").read_bytes(), tmp_path / "lamp.glb")
    text = json.loads(chunk)
    text["materials"][0]["emissiveFactor"] = [1.0, -0.5, 0.0]
    buffer = text["buffers"][0]
    buffer["uri"] = "data:application/octet-stream;base64," + base64.b64encode(binary).decode()
    good.write_text(json.dumps(text))
    with pytest.raises(AssetError, match="emissiveFactor"):
        load_gltf(good)
