"""Fuzzing the glTF loader: GLB containers, their JSON and binary chunks, and .gltf JSON with
data: URIs, all mutated from a small skinned, animated, textured model written by save_glb.
Each case loads into a valid model or is an AssetError (see tests/fuzzing.py)."""

from __future__ import annotations

import base64
import functools
import json
import struct
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from engine.animation.clip import AnimationClip, Channel
from engine.animation.sampling import Track
from engine.animation.skeleton import SkeletonData
from engine.assets.gltf import load_gltf
from engine.assets.gltf_write import save_glb
from engine.assets.mesh import Material, MeshData, Model, ModelPart
from engine.assets.shapes import box
from engine.assets.textures import checker_texture
from tests.fuzz_checks import check_model, check_model_in_use
from tests.fuzzing import (
    FUZZ,
    json_bytes,
    mutated_bytes,
    mutated_json,
    outcome,
    semantic_json,
)


def _skinned_box(offset: float, slots: list[int], weights: list[float]) -> MeshData:
    mesh = box(0.2, 0.4, 0.2)
    n = len(mesh.positions)
    joints = np.zeros((n, 4), np.uint16)
    joints[:, : len(slots)] = slots
    w = np.zeros((n, 4), np.float32)
    w[:, : len(slots)] = weights
    positions = mesh.positions + np.array([0.0, offset, 0.0], np.float32)
    return MeshData(positions, mesh.normals, mesh.uvs, mesh.indices, "arm", joints, w)


def _arm() -> Model:
    """Two joints, a skinned part, a blended part, a textured material and a clip."""
    bind = np.eye(4)
    bind[1, 3] = -1.0
    skeleton = SkeletonData(
        ("root", "arm"),
        [-1, 0],
        [[0, 0, 0], [0, 1, 0]],
        [[0, 0, 0, 1]] * 2,
        [[1, 1, 1]] * 2,
        [0, 1],
        [np.eye(4), bind],
    )
    texture = checker_texture(8, 2)
    parts = [
        ModelPart(_skinned_box(0.0, [0], [1.0]), Material("body", texture=texture)),
        ModelPart(_skinned_box(1.0, [0, 1], [0.25, 0.75]), Material("arm", (1, 0, 0, 1))),
    ]
    times = np.array([0.0, 0.5, 1.0])
    turn = [[0, 0, 0, 1], [0, 0, np.sin(0.3), np.cos(0.3)], [0, 0, np.sin(0.6), np.cos(0.6)]]
    clip = AnimationClip("swing", [Channel(1, "rotation", Track(times, np.array(turn)))])
    return Model(parts, skeleton=skeleton, animations=[clip])


@functools.cache
def _seed(folder: Path) -> tuple[bytes, dict, bytes]:
    """The seed GLB's bytes, its JSON and its BIN chunk."""
    data = save_glb(_arm(), folder / "seed.glb").read_bytes()
    json_length = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20 : 20 + json_length])
    binary = data[20 + json_length + 8 :]
    return data, doc, binary


def _glb(text: bytes, binary: bytes) -> bytes:
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def _load(path: Path, data: bytes, check=check_model) -> None:
    path.write_bytes(data)
    outcome(lambda: load_gltf(path), check)


def _folder(tmp_path_factory, name: str) -> Path:
    folder = tmp_path_factory.getbasetemp() / name
    folder.mkdir(exist_ok=True)
    return folder


def test_the_seed_loads(tmp_path_factory) -> None:
    folder = tmp_path_factory.mktemp("gltf-seed")
    _seed(folder)
    model = load_gltf(folder / "seed.glb")
    check_model(model)
    assert model.skeleton is not None and model.animations and len(model.parts) == 2


@FUZZ
@given(data=st.data())
def test_mutated_glb_bytes(tmp_path_factory, data: st.DataObject) -> None:
    folder = _folder(tmp_path_factory, "fuzz-glb")
    seed, _, _ = _seed(folder)
    _load(folder / "case.glb", data.draw(mutated_bytes(seed)))


@FUZZ
@given(data=st.data())
def test_mutated_glb_json(tmp_path_factory, data: st.DataObject) -> None:
    folder = _folder(tmp_path_factory, "fuzz-glb-json")
    _, doc, binary = _seed(folder)
    _load(folder / "case.glb", _glb(json_bytes(data.draw(mutated_json(doc))), binary))


@FUZZ
@given(data=st.data())
def test_mutated_glb_binary_chunk(tmp_path_factory, data: st.DataObject) -> None:
    folder = _folder(tmp_path_factory, "fuzz-glb-bin")
    _, doc, binary = _seed(folder)
    mutated = bytearray(data.draw(mutated_bytes(binary)))
    mutated += b"\0" * max(0, len(binary) - len(mutated))  # keep the declared length covered
    _load(folder / "case.glb", _glb(json_bytes(doc), bytes(mutated[: len(binary)])))


@FUZZ
@given(data=st.data())
def test_mutated_gltf_json_with_data_uris(tmp_path_factory, data: st.DataObject) -> None:
    folder = _folder(tmp_path_factory, "fuzz-gltf")
    _, doc, binary = _seed(folder)
    doc = json.loads(json.dumps(doc))
    uri = "data:application/octet-stream;base64," + base64.b64encode(binary).decode()
    doc["buffers"] = [{"byteLength": len(binary), "uri": uri}]
    mutated = data.draw(mutated_json(doc))
    _load(folder / "case.gltf", json_bytes(mutated))


@FUZZ
@given(data=st.data())
def test_semantic_values_in_glb_json(tmp_path_factory, data: st.DataObject) -> None:
    """Counts, strides, offsets and indices set to 0, 1, -1, huge or NaN, the model used."""
    folder = _folder(tmp_path_factory, "fuzz-glb-semantic")
    _, doc, binary = _seed(folder)
    mutated = _glb(json_bytes(data.draw(semantic_json(doc))), binary)
    _load(folder / "case.glb", mutated, check_model_in_use)
