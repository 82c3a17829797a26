"""glTF 2.0 models (.gltf with external or data: buffers, and .glb) through pygltflib.

pygltflib only maps JSON onto dataclasses, so this module checks everything it uses: references
between objects, sizes (in gltf_accessors), the GLB container and required extensions (none are
implemented, so any is refused). The only exception that escapes is AssetError naming the file.

Placement: the default scene's nodes are walked and each triangle primitive becomes a ModelPart
whose matrix is the node's world transform (column vectors: world = M @ [x, y, z, 1]). A skinned
node's own transform is ignored, as the spec says; its part is placed where skinning with the
file's rest pose puts it, ``world(first joint) @ inverseBind(first joint)``, which is the bind
pose for ordinary files. Texture coordinates are flipped to OpenGL convention (v' = 1 - v) to
match the OBJ loader; images stay top to bottom. A file with skins or animations also gets a
skeleton and clips, and every part is then skinned to its palette (see gltf_animation).

An image file that is missing is put up with (see :mod:`engine.assets.lenient`): the
placeholder texture stands in and the load warns, or with ``strict=True`` refuses. Buffers
and images are only read from the file's own folder or from ``data:`` URIs.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import numpy as np
from pygltflib import GLTF2

from engine.assets import gltf_accessors as acc
from engine.assets.gltf_animation import Rig, normalised_weights
from engine.assets.image import image_from_bytes, read_asset_bytes
from engine.assets.lenient import LoadContext
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart, compute_normals
from engine.color import GAMMA
from engine.errors import AssetError
from engine.math.quaternions import quat_to_matrix

UNLIT_EXTENSION = "KHR_materials_unlit"  # a material drawn as its colour, unlit

_TRIANGLES = 4
_INDEX_TYPES = acc.UNSIGNED
_JOINT_TYPES = frozenset({5121, 5123})
_FLOAT32_MAX = float(np.finfo(np.float32).max)


def load_gltf(
    path: str | Path, missing_texture: ImageData | None = None, *, strict: bool = False
) -> Model:
    """Load every triangle primitive of the default scene, with materials and textures; a
    missing image file is ``missing_texture`` (or the placeholder) and a warning, or with
    ``strict`` an AssetError."""
    context = LoadContext(path, strict, missing_texture)
    return context.finish(read_gltf(Path(path), context))


def read_gltf(path: Path, context: LoadContext) -> Model:
    """:func:`load_gltf` inside a load that ``context`` reports on."""
    raw = read_asset_bytes(path, "glTF file")
    if path.suffix.lower() == ".glb" or raw[:4] == acc.GLB_MAGIC:
        text, binary = acc.split_glb(raw, path)
    else:
        text, binary = acc.decode_json_text(raw, path), None
    gltf = _parse(text, path)
    try:
        return _Builder(gltf, acc.BinaryData(gltf, path, binary), path, context).model()
    except (TypeError, ValueError, AttributeError, KeyError) as exc:
        # pygltflib does not type-check JSON, so a wrong type in an unchecked corner lands here.
        raise AssetError(path, f"malformed glTF ({type(exc).__name__}: {exc})") from exc


def _parse(text: str, path: Path) -> GLTF2:
    """Check the JSON, version and required extensions before handing it to pygltflib."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise AssetError(path, f"invalid JSON: {exc.msg} (line {exc.lineno})") from None
    if not isinstance(doc, dict):
        raise AssetError(path, "the JSON top level is not an object")
    asset = doc.get("asset")
    version = asset.get("version") if isinstance(asset, dict) else None
    if not isinstance(version, str) or not version.startswith("2."):
        raise AssetError(path, f"asset.version is {version!r}; only glTF 2.x is supported")
    required = doc.get("extensionsRequired") or []
    if required:
        raise AssetError(path, f"requires unsupported extension(s): {required}")
    try:
        return GLTF2.from_json(text, infer_missing=True)
    except Exception as exc:  # pygltflib raises whatever its dataclass decoder hits
        raise AssetError(path, f"JSON does not fit glTF ({type(exc).__name__}: {exc})") from exc


class _Builder:
    """State of one load: caches make instanced meshes and shared textures one object each."""

    def __init__(self, gltf: GLTF2, data: acc.BinaryData, path: Path, context: LoadContext) -> None:
        self.gltf = gltf
        self.context = context
        self.data = data
        self.path = path
        self.meshes: dict[tuple[int, int], MeshData] = {}
        self.materials: dict[int | None, Material] = {}
        self.images: dict[int, ImageData] = {}

    def model(self) -> Model:
        self._check_skins()
        world = self._world_matrices()
        placed = [(index, self._node_parts(index, world)) for index in self._drawn_nodes()]
        parts = [part for _, node_parts in placed for part in node_parts]
        skeleton, clips = Rig(self, self._parents()).apply(placed)  # re-skins parts in place
        return Model(parts, str(self.path), skeleton, clips)

    def _check_skins(self) -> None:
        """Every skin needs joints that exist, even one no node uses (the validator agrees)."""
        for i, skin in enumerate(self.gltf.skins or []):
            if not skin.joints:
                raise AssetError(self.path, f"skin {i} has an empty joints array")
            for k, joint in enumerate(skin.joints):
                acc.pick(self.gltf.nodes, joint, f"skin {i} joint {k}", "node", self.path)

    def _numbers(self, values: Any, count: int, what: str) -> np.ndarray:
        array = np.asarray(values, dtype=np.float64).reshape(-1)
        if array.size != count or not np.isfinite(array).all():
            raise AssetError(self.path, f"{what} must be {count} finite numbers, got {values!r}")
        return array

    def _local_matrix(self, index: int) -> np.ndarray:
        node = self.gltf.nodes[index]
        if node.matrix is not None:  # column-major in the file
            return self._numbers(node.matrix, 16, f"node {index} matrix").reshape(4, 4).T
        t, r, s = np.eye(4), np.eye(4), np.eye(4)
        if node.translation is not None:
            t[:3, 3] = self._numbers(node.translation, 3, f"node {index} translation")
        if node.rotation is not None:
            r[:3, :3] = quat_to_matrix(self._numbers(node.rotation, 4, f"node {index} rotation"))
        if node.scale is not None:
            s[:3, :3] = np.diag(self._numbers(node.scale, 3, f"node {index} scale"))
        return t @ r @ s

    def _parents(self) -> dict[int, int]:
        nodes = self.gltf.nodes or []
        parent: dict[int, int] = {}
        for i, node in enumerate(nodes):
            if node.mesh is not None:
                acc.pick(self.gltf.meshes, node.mesh, f"node {i}", "mesh", self.path)
            if node.skin is not None:
                acc.pick(self.gltf.skins, node.skin, f"node {i}", "skin", self.path)
            for child in node.children or []:
                acc.pick(nodes, child, f"node {i} (its children)", "node", self.path)
                if child in parent:
                    raise AssetError(self.path, f"node {child} has more than one parent")
                parent[child] = i
        return parent

    def _world_matrices(self) -> list[np.ndarray]:
        """World transform of every node (joints need theirs even outside the scene)."""
        parent = self._parents()
        count = len(self.gltf.nodes or [])
        world: dict[int, np.ndarray] = {}
        for i in range(count):
            chain: list[int] = []
            j: int | None = i
            while j is not None and j not in world:
                chain.append(j)
                if len(chain) > count:
                    raise AssetError(self.path, f"node {i} is part of a cycle in the hierarchy")
                j = parent.get(j)
            matrix = np.eye(4) if j is None else world[j]
            for k in reversed(chain):
                with np.errstate(over="ignore", invalid="ignore"):
                    matrix = world[k] = matrix @ self._local_matrix(k)
                if not (np.abs(matrix) <= _FLOAT32_MAX).all():  # also false for NaN
                    raise AssetError(
                        self.path, f"node {k}'s world transform overflows 32-bit floats"
                    )
        return [world[i] for i in range(count)]

    def _drawn_nodes(self) -> list[int]:
        """Nodes of the default scene (or the first, or all roots if there is none), in order."""
        gltf, nodes = self.gltf, self.gltf.nodes or []
        if gltf.scene is not None:
            scene = acc.pick(gltf.scenes, gltf.scene, "the default scene", "scene", self.path)
            roots = scene.nodes or []
        elif gltf.scenes:
            roots = gltf.scenes[0].nodes or []
        else:
            children = {c for n in nodes for c in n.children or []}
            roots = [i for i in range(len(nodes)) if i not in children]
        for root in roots:
            acc.pick(nodes, root, "the scene", "node", self.path)
        order: list[int] = []
        seen: set[int] = set()
        stack = list(reversed(roots))
        while stack:
            index = stack.pop()
            if index in seen:
                raise AssetError(self.path, f"node {index} appears twice in the scene")
            seen.add(index)
            order.append(index)
            stack += reversed(nodes[index].children or [])
        return order

    def _node_parts(self, index: int, world: list[np.ndarray]) -> list[ModelPart]:
        node = self.gltf.nodes[index]
        if node.mesh is None:
            return []
        matrix = world[index] if node.skin is None else self._bind_placement(node.skin, world)
        parts = []
        for p, prim in enumerate(self.gltf.meshes[node.mesh].primitives or []):
            mesh = self._mesh(node.mesh, p, prim)
            if node.skin is not None and mesh.joints is not None:
                joints = len(self.gltf.skins[node.skin].joints)
                if int(mesh.joints.max(initial=0)) >= joints:
                    raise AssetError(
                        self.path,
                        f"mesh {node.mesh} uses a joint beyond skin {node.skin}'s {joints}",
                    )
            material = self._material(prim.material)
            parts.append(ModelPart(mesh, material, matrix.astype(np.float32)))
        return parts

    def _bind_placement(self, skin_index: int, world: list[np.ndarray]) -> np.ndarray:
        skin = self.gltf.skins[skin_index]
        inverse_bind = np.eye(4)
        if skin.inverseBindMatrices is not None:
            what = f"skin {skin_index} inverseBindMatrices"
            matrices = self.data.floats(skin.inverseBindMatrices, ("MAT4",), what)
            if len(matrices) < len(skin.joints):
                raise AssetError(self.path, f"{what} has fewer matrices than joints")
            inverse_bind = matrices[0].reshape(4, 4).T.astype(np.float64)
        return world[skin.joints[0]] @ inverse_bind

    def _mesh(self, mesh_index: int, prim_index: int, prim: Any) -> MeshData:
        key = (mesh_index, prim_index)
        if key not in self.meshes:
            self.meshes[key] = self._read_primitive(
                prim, f"mesh {mesh_index} primitive {prim_index}"
            )
        return self.meshes[key]

    def _read_primitive(self, prim: Any, where: str) -> MeshData:
        mode = _TRIANGLES if prim.mode is None else prim.mode
        if mode != _TRIANGLES:
            raise AssetError(self.path, f"{where} has mode {mode!r}; only triangles (4) load")
        attrs = prim.attributes
        if getattr(attrs, "POSITION", None) is None:
            raise AssetError(self.path, f"{where} has no POSITION attribute")
        positions = self.data.floats(attrs.POSITION, ("VEC3",), f"{where} POSITION")
        n = len(positions)
        indices = self._indices(prim.indices, n, where)
        uv_name = f"TEXCOORD_{self._uv_set(prim.material, where)}"
        uv_index = getattr(attrs, uv_name, None)
        uvs = np.zeros((n, 2), np.float32)
        if uv_index is not None:
            uvs = self._attribute(uv_index, "VEC2", n, f"{where} {uv_name}")
            uvs[:, 1] = 1.0 - uvs[:, 1]
        if attrs.NORMAL is None:
            normals = compute_normals(positions, indices)
        else:
            normals = self._attribute(attrs.NORMAL, "VEC3", n, f"{where} NORMAL")
        joints, weights = self._skinning(attrs, n, where)
        tangents = None
        if getattr(attrs, "TANGENT", None) is not None:
            tangents = self._attribute(attrs.TANGENT, "VEC4", n, f"{where} TANGENT")
            # The V flip above mirrors UV space, so the bitangent's handedness flips too.
            tangents[:, 3] = np.where(tangents[:, 3] < 0.0, 1.0, -1.0)
        name = f"{self.path.stem}/{where}"
        return MeshData(
            positions,
            normals,
            uvs,
            indices,
            name,
            joints,
            weights,
            tangents=tangents,
            has_uvs=uv_index is not None,
        )

    def _attribute(self, index: Any, kind: str, n: int, what: str) -> np.ndarray:
        values = self.data.floats(index, (kind,), what)
        if len(values) != n:
            raise AssetError(self.path, f"{what} has {len(values)} elements, POSITION has {n}")
        return values

    def _indices(self, index: Any, n: int, where: str) -> np.ndarray:
        if index is None:
            indices = np.arange(n, dtype=np.int64)
        else:
            what = f"{where} indices"
            indices = self.data.integers(index, ("SCALAR",), _INDEX_TYPES, what).reshape(-1)
            if len(indices) and int(indices.max()) >= n:
                raise AssetError(
                    self.path, f"{what}: index {int(indices.max())} >= vertex count {n}"
                )
        if len(indices) % 3:
            raise AssetError(self.path, f"{where}: {len(indices)} indices is not whole triangles")
        return indices

    def _skinning(self, attrs: Any, n: int, where: str) -> tuple[np.ndarray | None, ...]:
        joints_index = getattr(attrs, "JOINTS_0", None)
        weights_index = getattr(attrs, "WEIGHTS_0", None)
        if joints_index is None and weights_index is None:
            return None, None
        if joints_index is None or weights_index is None:
            raise AssetError(self.path, f"{where} needs both JOINTS_0 and WEIGHTS_0")
        what = f"{where} JOINTS_0"
        joints = self.data.integers(joints_index, ("VEC4",), _JOINT_TYPES, what)
        if len(joints) != n:
            raise AssetError(self.path, f"{what} has {len(joints)} elements, POSITION has {n}")
        what = f"{where} WEIGHTS_0"
        weights = normalised_weights(
            self._attribute(weights_index, "VEC4", n, what), self.path, what
        )
        return joints.astype(np.uint16), weights

    def _uv_set(self, material_index: Any, where: str) -> int:
        """The TEXCOORD set the base colour texture samples (0 when untextured)."""
        if material_index is None:
            return 0
        material = acc.pick(self.gltf.materials, material_index, where, "material", self.path)
        pbr = material.pbrMetallicRoughness
        info = pbr.baseColorTexture if pbr is not None else None
        return acc.integer(info.texCoord or 0, "texCoord", self.path) if info else 0

    def _material(self, index: Any) -> Material:
        if index not in self.materials:
            self.materials[index] = Material() if index is None else self._read_material(index)
        return self.materials[index]

    def _read_material(self, index: int) -> Material:
        material = acc.pick(self.gltf.materials, index, "a primitive", "material", self.path)
        pbr = material.pbrMetallicRoughness
        factor = [1.0, 1.0, 1.0, 1.0]
        texture = None
        if pbr is not None:
            if pbr.baseColorFactor is not None:
                factor = self._numbers(pbr.baseColorFactor, 4, f"material {index} baseColorFactor")
            if pbr.baseColorTexture is not None:
                owner = f"material {index} baseColorTexture"
                texture = self._texture(pbr.baseColorTexture.index, owner)
        r, g, b, a = (float(c) for c in factor)
        return Material(
            name=material.name or f"material{index}",
            base_color=(r, g, b, a),
            texture=texture,
            double_sided=bool(material.doubleSided),
            emissive=self._emissive(material, index),
            unlit=UNLIT_EXTENSION in (material.extensions or {}),
        )

    def _emissive(self, material: Any, index: int) -> tuple[float, float, float]:
        """``emissiveFactor`` (linear in glTF) as the Material's sRGB ``emissive``; an
        ``emissiveTexture`` is not read (the engine's emissive is one colour)."""
        if material.emissiveFactor is None:
            return (0.0, 0.0, 0.0)
        factor = self._numbers(material.emissiveFactor, 3, f"material {index} emissiveFactor")
        if (factor < 0.0).any():
            raise AssetError(self.path, f"material {index} emissiveFactor is negative: {factor}")
        r, g, b = (float(c) ** (1.0 / GAMMA) for c in factor)
        return (r, g, b)

    def _texture(self, index: Any, owner: str) -> ImageData | None:
        """Decode a texture's image once; a texture without a source (extension-only) has none."""
        texture = acc.pick(self.gltf.textures, index, owner, "texture", self.path)
        if texture.source is None:
            return None
        source = texture.source
        if source not in self.images:
            image = acc.pick(self.gltf.images, source, f"texture {index}", "image", self.path)
            self.images[source] = self._image(image, f"image {source}")
        return self.images[source]

    def _image(self, image: Any, what: str) -> ImageData:
        if image.bufferView is not None:
            view, _ = self.data.view(image.bufferView, what)
            return image_from_bytes(bytes(view), f"{self.path} ({what})")
        uri = image.uri
        if uri is None:
            raise AssetError(self.path, f"{what} has neither uri nor bufferView")
        if isinstance(uri, str) and uri.startswith("data:"):
            data = acc.decode_data_uri(uri, self.path, what)
            return image_from_bytes(data, f"{self.path} ({what}, data URI)")
        if not isinstance(uri, str) or not uri:
            raise AssetError(self.path, f"{what} has an invalid uri {uri!r}")
        return self.context.texture_at(self.path.parent, unquote(uri), f"{self.path} {what}")
