"""Writing a Model as binary glTF 2.0 (.glb) through pygltflib: the loader's inverse.

Every part becomes a mesh node; materials keep their base colour, texture and normal map
(embedded PNGs; the Phong terms ride along in the material's extras).
A model with a skeleton also gets the skeleton's nodes (rest-pose TRS, children lists), a skin
over the palette (inverse bind matrices) and its clips as animations, one sampler per channel.

Placement follows the spec rather than our structs: a skinned mesh node sits at the scene root
with no transform (glTF ignores a skinned node's own transform, and its vertices are in bind
space), a rigid part of an animated model (every vertex on one palette slot whose inverse bind
is the identity) becomes a mesh node under that slot's node, and a part of a model without a
skeleton is a root node with the part's matrix. Matrices are row-major here and column-major in
glTF, so each one is transposed on the way out; texture coordinates are flipped back to glTF's
convention (v = 1 - v, undoing the loader's flip), and so is the tangents' handedness.
"""

from __future__ import annotations

import io
import json
import struct
from pathlib import Path

import numpy as np
import pygltflib as gl
from PIL import Image as PilImage

from engine.animation.clip import AnimationClip
from engine.animation.skeleton import SkeletonData
from engine.assets.gltf import UNLIT_EXTENSION
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart
from engine.color import GAMMA

_ARRAY_BUFFER = 34962
_ELEMENT_ARRAY_BUFFER = 34963
_FLOAT, _U16, _U32 = 5126, 5123, 5125
_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}
_LINEAR, _LINEAR_MIPMAP_LINEAR, _REPEAT = 9729, 9987, 10497
_GLB_MAGIC, _GLB_VERSION = b"glTF", 2
_CHUNK_JSON, _CHUNK_BIN = 0x4E4F534A, 0x004E4942
_RIGID_TOLERANCE = 1e-6


def save_glb(model: Model, path: str | Path) -> Path:
    """Write ``model`` to ``path`` as a .glb file (one buffer, the BIN chunk); returns the path.

    Raises ValueError for what glTF cannot say: a skinned part whose palette slots name one
    node twice (a skin's joints are unique), or more palette slots than JOINTS_0 can index.
    """
    path = Path(path)
    writer = _Writer()
    writer.model(model)
    path.write_bytes(writer.glb())
    return path


class _Writer:
    """One document being built: the JSON objects and the bytes of the one buffer."""

    def __init__(self) -> None:
        self.gltf = gl.GLTF2(asset=gl.Asset(version="2.0", generator="Natura gltf_write"))
        self.blob = bytearray()
        self.materials: dict[int, int] = {}
        self.images: dict[int, int] = {}
        self.meshes: dict[tuple[int, int, bool], int] = {}
        self.inputs: dict[bytes, int] = {}

    # --- the binary buffer ---------------------------------------------------------------

    def _view(self, data: bytes, target: int | None = None) -> int:
        """A buffer view of ``data``, starting on a 4-byte boundary."""
        self.blob += b"\0" * (-len(self.blob) % 4)
        view = gl.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data))
        view.target = target
        self.blob += data
        self.gltf.bufferViews.append(view)
        return len(self.gltf.bufferViews) - 1

    def _accessor(
        self,
        values: np.ndarray,
        component: int,
        target: int | None = None,
        bounds: bool = False,
    ) -> int:
        """An accessor over ``values`` (count, width) in a view of its own; ``bounds`` adds the
        min and max the spec requires of POSITION and of animation inputs."""
        dtype = {_FLOAT: "<f4", _U16: "<u2", _U32: "<u4"}[component]
        array = np.ascontiguousarray(values, dtype=dtype)
        count = array.shape[0]
        width = 1 if array.ndim == 1 else int(np.prod(array.shape[1:]))
        array = array.reshape(count, width)
        accessor = gl.Accessor(
            bufferView=self._view(array.tobytes(), target),
            componentType=component,
            count=count,
            type=_TYPES[width],
        )
        if bounds and count:
            accessor.min = [float(v) for v in array.min(axis=0)]
            accessor.max = [float(v) for v in array.max(axis=0)]
        self.gltf.accessors.append(accessor)
        return len(self.gltf.accessors) - 1

    def glb(self) -> bytes:
        """The GLB container: header, JSON chunk (space padded), BIN chunk (zero padded)."""
        self.blob += b"\0" * (-len(self.blob) % 4)
        if self.blob:
            self.gltf.buffers = [gl.Buffer(byteLength=len(self.blob))]
        text = self.gltf.gltf_to_json(separators=(",", ":"), indent=None).encode("utf-8")
        text += b" " * (-len(text) % 4)
        chunks = struct.pack("<II", len(text), _CHUNK_JSON) + text
        if self.blob:
            chunks += struct.pack("<II", len(self.blob), _CHUNK_BIN) + bytes(self.blob)
        header = struct.pack("<4sII", _GLB_MAGIC, _GLB_VERSION, 12 + len(chunks))
        return header + chunks

    # --- the model -----------------------------------------------------------------------

    def model(self, model: Model) -> None:
        roots: list[int] = []
        skeleton = model.skeleton
        if skeleton is not None:
            roots += self._skeleton(skeleton)
        skins: dict[tuple[int, ...], int] = {}
        for part in model.parts:
            node = gl.Node(name=part.mesh.name)
            slots = _used_slots(part.mesh) if skeleton is not None else None
            if slots is None:  # unskinned: placed by its matrix
                node.mesh = self._mesh(part, skinned=False)
                if not np.allclose(part.matrix, np.eye(4), rtol=0.0, atol=1e-12):
                    node.matrix = _column_major(part.matrix)
                roots.append(self._node(node))
            elif _is_rigid(part.mesh, slots, skeleton):
                node.mesh = self._mesh(part, skinned=False)
                parent = self.gltf.nodes[int(skeleton.joint_nodes[slots[0]])]
                parent.children.append(self._node(node))
            else:
                node.mesh, node.skin = self._skinned(part, slots, skeleton, skins)
                roots.append(self._node(node))
        self.gltf.scenes = [gl.Scene(nodes=roots)]
        self.gltf.scene = 0
        if skeleton is not None:
            for clip in model.animations:
                self._animation(clip)

    def _node(self, node: gl.Node) -> int:
        self.gltf.nodes.append(node)
        return len(self.gltf.nodes) - 1

    def _skeleton(self, skeleton: SkeletonData) -> list[int]:
        """Nodes 0..J-1 are the skeleton's nodes, in its order; returns its roots."""
        rotations = skeleton.rotations / np.linalg.norm(skeleton.rotations, axis=1)[:, None]
        for j, name in enumerate(skeleton.names):
            self._node(
                gl.Node(
                    name=name,
                    translation=[float(v) for v in skeleton.translations[j]],
                    rotation=[float(v) for v in rotations[j]],
                    scale=[float(v) for v in skeleton.scales[j]],
                )
            )
        for j, parent in enumerate(skeleton.parents.tolist()):
            if parent >= 0:
                self.gltf.nodes[parent].children.append(j)
        return [j for j, parent in enumerate(skeleton.parents.tolist()) if parent < 0]

    def _skinned(
        self,
        part: ModelPart,
        slots: list[int],
        skeleton: SkeletonData,
        skins: dict[tuple[int, ...], int],
    ) -> tuple[int, int]:
        """(mesh, skin) of a skinned part: the whole palette as one skin when its nodes are
        unique (JOINTS_0 kept as they are), else a skin of the slots this part uses."""
        palette = skeleton.joint_nodes
        if len(palette) > 65536:
            raise ValueError(f"{len(palette)} palette slots: JOINTS_0 (uint16) holds 65536")
        if len(set(palette.tolist())) == len(palette):
            key, remap = tuple(range(len(palette))), None
        else:
            nodes = palette[slots]
            if len(set(nodes.tolist())) != len(nodes):
                raise ValueError(
                    f"part {part.mesh.name!r} uses palette slots that share a node; "
                    "a glTF skin names each joint once"
                )
            key = tuple(slots)
            remap = np.zeros(len(palette), dtype=np.int64)
            remap[slots] = np.arange(len(slots))
        if key not in skins:
            binds = skeleton.inverse_binds[list(key)].transpose(0, 2, 1).reshape(-1, 16)
            skin = gl.Skin(
                joints=[int(palette[s]) for s in key],
                inverseBindMatrices=self._accessor(binds, _FLOAT),
            )
            self.gltf.skins.append(skin)
            skins[key] = len(self.gltf.skins) - 1
        return self._mesh(part, skinned=True, remap=remap), skins[key]

    # --- meshes and materials ------------------------------------------------------------

    def _mesh(self, part: ModelPart, skinned: bool, remap: np.ndarray | None = None) -> int:
        key = (id(part.mesh), id(part.material), skinned)
        if key in self.meshes and remap is None:
            return self.meshes[key]
        mesh = part.mesh
        attributes = gl.Attributes(
            POSITION=self._accessor(mesh.positions, _FLOAT, _ARRAY_BUFFER, bounds=True),
            NORMAL=self._accessor(mesh.normals, _FLOAT, _ARRAY_BUFFER),
        )
        if mesh.has_uvs:
            uvs = mesh.uvs.astype(np.float32)
            uvs[:, 1] = 1.0 - uvs[:, 1]
            attributes.TEXCOORD_0 = self._accessor(uvs, _FLOAT, _ARRAY_BUFFER)
        if mesh.tangents is not None:
            tangents = mesh.tangents.astype(np.float32)
            tangents[:, 3] = np.where(tangents[:, 3] < 0.0, 1.0, -1.0)  # the V flip mirrors
            attributes.TANGENT = self._accessor(tangents, _FLOAT, _ARRAY_BUFFER)
        if skinned:
            joints, weights = _skin_attributes(mesh, remap)
            attributes.JOINTS_0 = self._accessor(joints, _U16, _ARRAY_BUFFER)
            attributes.WEIGHTS_0 = self._accessor(weights, _FLOAT, _ARRAY_BUFFER)
        small = len(mesh.positions) <= 65535
        indices = self._accessor(mesh.indices, _U16 if small else _U32, _ELEMENT_ARRAY_BUFFER)
        primitive = gl.Primitive(
            attributes=attributes, indices=indices, material=self._material(part.material)
        )
        self.gltf.meshes.append(gl.Mesh(name=mesh.name, primitives=[primitive]))
        self.meshes[key] = len(self.gltf.meshes) - 1
        return self.meshes[key]

    def _material(self, material: Material) -> int:
        if id(material) in self.materials:
            return self.materials[id(material)]
        pbr = gl.PbrMetallicRoughness(
            baseColorFactor=[float(c) for c in material.base_color],
            metallicFactor=0.0,
            roughnessFactor=1.0,
        )
        if material.texture is not None:
            pbr.baseColorTexture = gl.TextureInfo(index=self._texture(material.texture))
        normal = None
        if material.normal_map is not None:  # green = +V = toward the image's top, as glTF's
            normal = gl.NormalMaterialTexture(index=self._texture(material.normal_map))
        out = gl.Material(
            name=material.name,
            pbrMetallicRoughness=pbr,
            normalTexture=normal,
            doubleSided=material.double_sided,
            extras={
                "shine_damper": float(material.shine_damper),
                "reflectivity": float(material.reflectivity),
            },
        )
        if material.alpha_cutoff > 0.0:
            out.alphaMode, out.alphaCutoff = "MASK", float(material.alpha_cutoff)
        if any(material.emissive):  # glTF's factor is linear; the Material's is sRGB
            out.emissiveFactor = [min(float(c) ** GAMMA, 1.0) for c in material.emissive]
        if material.unlit:
            out.extensions = {UNLIT_EXTENSION: {}}
            if UNLIT_EXTENSION not in self.gltf.extensionsUsed:
                self.gltf.extensionsUsed.append(UNLIT_EXTENSION)
        self.gltf.materials.append(out)
        self.materials[id(material)] = len(self.gltf.materials) - 1
        return self.materials[id(material)]

    def _texture(self, image: ImageData) -> int:
        if id(image) not in self.images:
            if not self.gltf.samplers:
                self.gltf.samplers.append(
                    gl.Sampler(
                        magFilter=_LINEAR,
                        minFilter=_LINEAR_MIPMAP_LINEAR,
                        wrapS=_REPEAT,
                        wrapT=_REPEAT,
                    )
                )
            png = io.BytesIO()
            PilImage.fromarray(np.ascontiguousarray(image.pixels, np.uint8), "RGBA").save(
                png, "PNG"
            )
            self.gltf.images.append(
                gl.Image(bufferView=self._view(png.getvalue()), mimeType="image/png")
            )
            self.gltf.textures.append(gl.Texture(sampler=0, source=len(self.gltf.images) - 1))
            self.images[id(image)] = len(self.gltf.textures) - 1
        return self.images[id(image)]

    # --- animations ----------------------------------------------------------------------

    def _animation(self, clip: AnimationClip) -> None:
        if not clip.channels:
            return  # glTF needs at least one channel; an empty clip has nothing to say
        animation = gl.Animation(name=clip.name)
        if clip.events:  # the markers, as engine.assets.gltf_animation reads them back
            animation.extras = {"events": [[time, name] for time, name in clip.events]}
        for channel in clip.channels:
            track = channel.track
            times = np.asarray(track.times, dtype=np.float32)
            key = times.tobytes()
            if key not in self.inputs:
                self.inputs[key] = self._accessor(times, _FLOAT, bounds=True)
            values = np.asarray(track.values, dtype=np.float64)
            values = values.reshape(-1, values.shape[-1])  # CUBICSPLINE: (3K, C), as glTF
            sampler = gl.AnimationSampler(
                input=self.inputs[key],
                output=self._accessor(values, _FLOAT),
                interpolation=track.interpolation,
            )
            animation.samplers.append(sampler)
            animation.channels.append(
                gl.AnimationChannel(
                    sampler=len(animation.samplers) - 1,
                    target=gl.AnimationChannelTarget(node=int(channel.node), path=channel.path),
                )
            )
        self.gltf.animations.append(animation)


def _column_major(matrix: np.ndarray) -> list[float]:
    return [float(v) for v in np.asarray(matrix, dtype=np.float64).T.reshape(-1)]


def _used_slots(mesh: MeshData) -> list[int] | None:
    """The palette slots a skinned mesh's vertices name with a non-zero weight (sorted), or
    None for a mesh without skinning data."""
    if mesh.joints is None or mesh.weights is None:
        return None
    return sorted(set(mesh.joints[mesh.weights > 0.0].tolist()))


def _is_rigid(mesh: MeshData, slots: list[int], skeleton: SkeletonData) -> bool:
    """Every vertex on one slot with weight 1, and that slot's inverse bind the identity: the
    vertices are in the node's own space, as a glTF mesh node under that node."""
    if len(slots) != 1:
        return False
    identity = np.abs(skeleton.inverse_binds[slots[0]] - np.eye(4)).max() < _RIGID_TOLERANCE
    return bool(identity and np.abs(mesh.weights.sum(axis=1) - 1.0).max() < 1e-4)


def _skin_attributes(mesh: MeshData, remap: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """JOINTS_0 (remapped to the skin's joints) and WEIGHTS_0, unused influences at joint 0."""
    joints = mesh.joints.astype(np.int64)
    if remap is not None:
        joints = remap[joints]
    weights = mesh.weights.astype(np.float32)
    joints = np.where(weights > 0.0, joints, 0)
    return joints.astype(np.uint16), weights


def describe(path: str | Path) -> dict:
    """The JSON chunk of a .glb as a dict: for tests and for looking at what was written."""
    data = Path(path).read_bytes()
    length, kind = struct.unpack_from("<II", data, 12)
    if data[:4] != _GLB_MAGIC or kind != _CHUNK_JSON:
        raise ValueError(f"{path}: not a GLB file")
    return json.loads(data[20 : 20 + length])
