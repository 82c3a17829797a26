"""Model files written in code for the loader tests: glTF documents (``GltfDoc``) and COLLADA
documents (``dae_document`` and its parts), so each test states exactly the feature it covers
and the fuzz tests start from the same seeds."""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from engine.assets.gltf import load_gltf
from engine.errors import AssetError

F32, U8, U16, U32, I8 = 5126, 5121, 5123, 5125, 5120


TRIANGLE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)


class GltfDoc:
    """A glTF document under construction with one binary buffer."""

    def __init__(self) -> None:
        self.blob = bytearray()
        self.json: dict[str, Any] = {
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": []}],
            "nodes": [],
            "meshes": [],
            "accessors": [],
            "bufferViews": [],
        }

    def view(self, data: bytes, stride: int | None = None) -> int:
        self.blob += b"\0" * (-len(self.blob) % 4)
        entry: dict[str, Any] = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)}
        if stride:
            entry["byteStride"] = stride
        self.blob += data
        self.json["bufferViews"].append(entry)
        return len(self.json["bufferViews"]) - 1

    def accessor(self, view: int | None, ctype: int, kind: str, count: int, **extra: Any) -> int:
        entry = {"componentType": ctype, "type": kind, "count": count, **extra}
        if view is not None:
            entry["bufferView"] = view
        self.json["accessors"].append(entry)
        return len(self.json["accessors"]) - 1

    def add(self, array: np.ndarray, ctype: int, kind: str, **extra: Any) -> int:
        return self.accessor(self.view(array.tobytes()), ctype, kind, len(array), **extra)

    def mesh(self, attributes: dict[str, int], **primitive: Any) -> int:
        self.json["meshes"].append({"primitives": [{"attributes": attributes, **primitive}]})
        return len(self.json["meshes"]) - 1

    def node(self, root: bool = True, **fields: Any) -> int:
        self.json["nodes"].append(fields)
        index = len(self.json["nodes"]) - 1
        if root:
            self.json["scenes"][0]["nodes"].append(index)
        return index

    def triangle(
        self, indices: np.ndarray | None = None, ctype: int = U16, **primitive: Any
    ) -> int:
        """A mesh of TRIANGLE (optionally indexed) placed by one root node."""
        attributes = {"POSITION": self.add(TRIANGLE, F32, "VEC3")}
        if indices is not None:
            primitive["indices"] = self.add(indices, ctype, "SCALAR")
        mesh = self.mesh(attributes, **primitive)
        self.node(mesh=mesh)
        return mesh

    def write(self, folder: Path, name: str = "model.gltf", mode: str = "bin") -> Path:
        """mode: 'bin' (external file), 'data' (base64 data URI) or 'glb'."""
        doc = dict(self.json)
        path = folder / name
        buffer: dict[str, Any] = {"byteLength": len(self.blob)}
        if mode == "bin":
            (folder / "model.bin").write_bytes(bytes(self.blob))
            buffer["uri"] = "model.bin"
        elif mode == "data":
            encoded = base64.b64encode(bytes(self.blob)).decode()
            buffer["uri"] = f"data:application/octet-stream;base64,{encoded}"
        doc["buffers"] = [buffer] if self.blob else []
        text = json.dumps(doc).encode()
        if mode == "glb":
            path.write_bytes(glb_bytes(text, bytes(self.blob)))
        else:
            path.write_bytes(text)
        return path


def glb_bytes(text: bytes, binary: bytes) -> bytes:
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if binary:
        chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def refused_gltf(path: Path, *phrases: str) -> AssetError:
    with pytest.raises(AssetError) as info:
        load_gltf(path)
    assert info.value.path == str(path) or str(path.parent) in str(info.value)
    for phrase in phrases:
        assert phrase in str(info.value)
    return info.value


def dae_numbers(values) -> str:
    return " ".join(repr(float(v)) for v in np.asarray(values, np.float64).reshape(-1))


def dae_source(sid: str, values, params: str, kind: str = "float") -> str:
    """A <source> of floats (params one letter a component, or TRANSFORM for matrices),
    or of names (kind="name")."""
    if kind == "name":
        count = len(values)
        array = f'<Name_array id="{sid}-a" count="{count}">{" ".join(values)}</Name_array>'
        param = f'<param name="{params}" type="name"/>'
        stride = 1
    else:
        flat = np.asarray(values, np.float64).reshape(-1)
        array = f'<float_array id="{sid}-a" count="{len(flat)}">{dae_numbers(flat)}</float_array>'
        if params == "TRANSFORM":
            stride, param = 16, '<param name="TRANSFORM" type="float4x4"/>'
        else:
            stride = len(params)
            param = "".join(f'<param name="{p}" type="float"/>' for p in params)
        count = len(flat) // stride
    accessor = f'<accessor source="#{sid}-a" count="{count}" stride="{stride}">{param}</accessor>'
    return f'<source id="{sid}">{array}<technique_common>{accessor}</technique_common></source>'


def dae_geometry(gid: str, positions, p, uvs=None, normals=None, material=None, poly=None) -> str:
    """A mesh whose <p> interleaves VERTEX (offset 0), then NORMAL, then TEXCOORD if given;
    ``poly`` holds vcounts to write a <polylist> instead of <triangles>."""
    inputs = [f'<input semantic="VERTEX" source="#{gid}-v" offset="0"/>']
    sources = dae_source(f"{gid}-p", positions, "XYZ")
    if normals is not None:
        sources += dae_source(f"{gid}-n", normals, "XYZ")
        inputs.append(f'<input semantic="NORMAL" source="#{gid}-n" offset="{len(inputs)}"/>')
    if uvs is not None:
        sources += dae_source(f"{gid}-t", uvs, "ST")
        offset = len(inputs)
        inputs.append(f'<input semantic="TEXCOORD" source="#{gid}-t" offset="{offset}" set="0"/>')
    corners = len(np.asarray(p).reshape(-1)) // len(inputs)
    mat = f' material="{material}"' if material else ""
    indices = f"<p>{' '.join(str(int(i)) for i in np.reshape(p, -1))}</p>"
    if poly is None:
        prim = f'<triangles count="{corners // 3}"{mat}>{"".join(inputs)}{indices}</triangles>'
    else:
        vcount = f"<vcount>{' '.join(map(str, poly))}</vcount>"
        prim = f'<polylist count="{len(poly)}"{mat}>{"".join(inputs)}{vcount}{indices}</polylist>'
    vertices = f'<vertices id="{gid}-v"><input semantic="POSITION" source="#{gid}-p"/></vertices>'
    return f'<geometry id="{gid}"><mesh>{sources}{vertices}{prim}</mesh></geometry>'


def dae_skin(cid: str, geometry: str, joints: list[str], binds, weights, vcount, v) -> str:
    """A skin controller: ``weights`` the weight values, ``v`` (joint, weight index) pairs."""
    return (
        f'<controller id="{cid}"><skin source="#{geometry}">'
        f"<bind_shape_matrix>{dae_numbers(np.eye(4))}</bind_shape_matrix>"
        + dae_source(f"{cid}-j", joints, "JOINT", kind="name")
        + dae_source(f"{cid}-b", binds, "TRANSFORM")
        + dae_source(f"{cid}-w", weights, "W")
        + f'<joints><input semantic="JOINT" source="#{cid}-j"/>'
        f'<input semantic="INV_BIND_MATRIX" source="#{cid}-b"/></joints>'
        f'<vertex_weights count="{len(vcount)}">'
        f'<input semantic="JOINT" source="#{cid}-j" offset="0"/>'
        f'<input semantic="WEIGHT" source="#{cid}-w" offset="1"/>'
        f"<vcount>{' '.join(map(str, vcount))}</vcount>"
        f"<v>{' '.join(str(int(i)) for i in np.reshape(v, -1))}</v>"
        "</vertex_weights></skin></controller>"
    )


def dae_animation(aid: str, target: str, times, matrices, interpolation: str = "LINEAR") -> str:
    n = len(times)
    return (
        f'<animation id="{aid}">'
        + dae_source(f"{aid}-in", times, "T")
        + dae_source(f"{aid}-out", matrices, "TRANSFORM")
        + dae_source(f"{aid}-int", [interpolation] * n, "INTERPOLATION", kind="name")
        + f'<sampler id="{aid}-s"><input semantic="INPUT" source="#{aid}-in"/>'
        f'<input semantic="OUTPUT" source="#{aid}-out"/>'
        f'<input semantic="INTERPOLATION" source="#{aid}-int"/></sampler>'
        f'<channel source="#{aid}-s" target="{target}"/></animation>'
    )


def dae_document(nodes: str, *, up: str = "Y_UP", **libraries: str) -> str:
    body = "".join(
        f"<library_{name}>{content}</library_{name}>" for name, content in libraries.items()
    )
    return (
        '<?xml version="1.0" encoding="utf-8"?>'
        '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">'
        f"<asset><up_axis>{up}</up_axis></asset>{body}"
        f'<library_visual_scenes><visual_scene id="Scene">{nodes}</visual_scene>'
        '</library_visual_scenes><scene><instance_visual_scene url="#Scene"/></scene></COLLADA>'
    )


def write_dae(tmp_path: Path, text: str, name: str = "model.dae") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def translation(x: float, y: float, z: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def rotation_z(degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    m = np.eye(4)
    m[:2, :2] = [[c, -s], [s, c]]
    return m


def dae_matrix(m: np.ndarray, sid: str = "transform") -> str:
    return f'<matrix sid="{sid}">{dae_numbers(m)}</matrix>'


CHAIN_POSITIONS = np.array([[-0.1, 0, 0], [0.1, 0, 0], [0, 1, 0], [0, 2, 0]], np.float64)


def dae_chain(tmp_path: Path, interpolation: str = "LINEAR") -> Path:
    """Root at the origin, Mid 1 up, Tip 1 further; over one second Root slides 1 along +x
    and Mid turns 90 degrees about z. Vertex i is bound wholly to joint (0, 0, 1, 2)[i]."""
    joints = (
        '<node id="Rig" type="NODE">'
        f'<node id="Root" sid="Root" type="JOINT">{dae_matrix(np.eye(4))}'
        f'<node id="Mid" sid="Mid" type="JOINT">{dae_matrix(translation(0, 1, 0))}'
        f'<node id="Tip" sid="Tip" type="JOINT">{dae_matrix(translation(0, 1, 0))}</node>'
        "</node></node></node>"
        '<node id="Body" type="NODE"><instance_controller url="#skin">'
        "<skeleton>#Root</skeleton></instance_controller></node>"
    )
    binds = [np.eye(4), translation(0, -1, 0), translation(0, -2, 0)]
    skin = dae_skin(
        "skin", "chain", ["Root", "Mid", "Tip"], binds, [1.0], [1, 1, 1, 1],
        [0, 0, 0, 0, 1, 0, 2, 0],
    )  # fmt: skip
    animations = dae_animation(
        "root", "Root/transform", [0, 1], [np.eye(4), translation(1, 0, 0)], interpolation
    ) + dae_animation(
        "mid",
        "Mid/transform",
        [0, 1],
        [translation(0, 1, 0), translation(0, 1, 0) @ rotation_z(90)],
        interpolation,
    )
    return write_dae(
        tmp_path,
        dae_document(
            joints,
            geometries=dae_geometry("chain", CHAIN_POSITIONS, [0, 1, 2, 0, 2, 3]),
            controllers=skin,
            animations=animations,
        ),
    )


def dae_textured(tmp_path: Path, image_ref: str) -> Path:
    images = f'<image id="img"><init_from>{image_ref}</init_from></image>'
    effects = (
        '<effect id="fx"><profile_COMMON>'
        '<newparam sid="surf"><surface type="2D"><init_from>img</init_from></surface></newparam>'
        '<newparam sid="samp"><sampler2D><source>surf</source></sampler2D></newparam>'
        '<technique sid="common"><phong><diffuse><texture texture="samp" texcoord="UVMap"/>'
        "</diffuse></phong></technique></profile_COMMON></effect>"
        '<effect id="red"><profile_COMMON><technique sid="common"><lambert><diffuse>'
        '<color sid="diffuse">0.8 0.1 0.2 1</color></diffuse></lambert></technique>'
        "</profile_COMMON></effect>"
    )
    materials = (
        '<material id="skin-mat" name="Skin"><instance_effect url="#fx"/></material>'
        '<material id="red-mat" name="Red"><instance_effect url="#red"/></material>'
    )
    tri = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    uvs = [[0.25, 0.1], [1, 0], [0, 1]]
    geometry = dae_geometry("a", tri, [0, 0, 1, 1, 2, 2], uvs=uvs, material="m")
    geometry += dae_geometry("b", tri, [0, 1, 2], material="m")
    node = (
        '<node id="A"><instance_geometry url="#a"><bind_material><technique_common>'
        '<instance_material symbol="m" target="#skin-mat">'
        '<bind_vertex_input semantic="UVMap" input_semantic="TEXCOORD" input_set="0"/>'
        "</instance_material></technique_common></bind_material></instance_geometry></node>"
        '<node id="B"><instance_geometry url="#b"><bind_material><technique_common>'
        '<instance_material symbol="m" target="#red-mat"/>'
        "</technique_common></bind_material></instance_geometry></node>"
    )
    text = dae_document(
        node, images=images, effects=effects, materials=materials, geometries=geometry
    )
    return write_dae(tmp_path, text)
