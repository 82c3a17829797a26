"""COLLADA 1.4 models (.dae) through pycollada: meshes, materials, skins, skeleton, animations.

pycollada parses the XML, sources, primitives (polylists and polygons are fan-triangulated by
it), materials, controllers and the scene graph; this module walks the default visual scene,
un-indexes each primitive's corners into vertices (one per distinct position/uv/normal triple,
so every vertex keeps its source position's skin weights), and reads what pycollada leaves
alone: animation samplers and channels (``collada_animation``) and ``library_animation_clips``.
The only exception that escapes is AssetError naming the file.

Axes: a Z_UP (or X_UP) file is turned Y-up by a rotation C: vertices and normals are rotated
by C and every matrix (node transforms, inverse binds, animation keys) is conjugated,
M' = C M C^-1, so skinning and the hierarchy stay consistent. Units are kept as written.

Placement and skinning: a part's ``matrix`` is where it sits in the rest pose. A skinned part's
vertices are in bind space, with the bind shape matrix applied; the node that instances the
controller is ignored (as glTF does), and the part sits where skinning with the rest pose puts
its first joint, ``world(joint 0) @ inverseBind(joint 0)`` (identity when rest = bind). A model
with a skin or an animation gets a skeleton: the JOINT nodes, the skins' joints, the animated
nodes, the nodes of rigid parts, and their ancestors, parents first. Each rigid part then gets
a palette slot for its node (identity inverse bind) and vertices naming it with weight 1, so
the rest palette of that slot is the part's matrix. More than four influences per vertex keep
the four strongest, renormalised; a used vertex with no weight is an error.

Textures: image references are URL-decoded and resolved next to the file; one leading out of
its folder (``..``, an absolute path, ``file:``) is refused (see :mod:`engine.assets.paths`).
A missing texture is put up with as the OBJ loader does (the placeholder and a warning, or
with ``strict=True`` an AssetError). Texture coordinates are flipped to OpenGL convention
(v' = 1 - v). The document is read from memory, so pycollada never opens another file, and
one with a DOCTYPE or zipped (.zae) is refused.
"""

from __future__ import annotations

import io
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import unquote
from xml.etree.ElementTree import Element

import collada
import numpy as np
from collada import controller as dae_controller
from collada import material as dae_material
from collada import polylist, triangleset
from collada import scene as dae_scene

from engine.animation.skeleton import SkeletonData
from engine.assets.collada_animation import AnimationReader, build_clip
from engine.assets.collada_unused import without_unused
from engine.assets.image import read_asset_bytes
from engine.assets.lenient import LoadContext
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart, compute_normals
from engine.assets.xml_guard import check_xml
from engine.errors import AssetError
from engine.math.transforms import decompose

_TO_Y_UP = {
    "Y_UP": np.eye(4),
    "Z_UP": np.array([[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]], np.float64),
    "X_UP": np.array([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], np.float64),
}
MAX_INFLUENCES = 4
_FLOAT32_MAX = float(np.finfo(np.float32).max)
# pycollada reports broken documents with its own errors and, in corners it does not check,
# whatever Python or numpy raised; all of them mean a malformed file.
_ERRORS = (
    collada.DaeError,
    dae_scene.DaeInstanceNotLoadedError,
    dae_material.DaeMissingSampler2D,
    ValueError,
    TypeError,
    KeyError,
    IndexError,
    AttributeError,
    RecursionError,
    ArithmeticError,  # e.g. an integer too large for numpy's C long
)


def load_collada(
    path: str | Path, missing_texture: ImageData | None = None, *, strict: bool = False
) -> Model:
    """Load the default visual scene's meshes, skins, skeleton and animation clips; a
    missing texture file is ``missing_texture`` (or the placeholder) and a warning, or with
    ``strict`` an AssetError."""
    context = LoadContext(path, strict, missing_texture)
    return context.finish(read_collada(Path(path), context))


def read_collada(path: Path, context: LoadContext) -> Model:
    """:func:`load_collada` inside a load that ``context`` reports on."""
    data = read_asset_bytes(path, "COLLADA file")
    if zipfile.is_zipfile(io.BytesIO(data)):
        raise AssetError(path, "is a zip archive (.zae); only plain COLLADA XML is read")
    check_xml(data, str(path))
    try:
        doc = collada.Collada(io.BytesIO(data))
    except _ERRORS as exc:
        doc = without_unused(data, path, context, exc, _ERRORS)
    try:
        return _Builder(doc, path, context).model()
    except _ERRORS as exc:
        raise AssetError(path, f"malformed COLLADA ({type(exc).__name__}: {exc})") from exc


@dataclass(slots=True)
class _Node:
    """A visual-scene node; ``local`` and ``world`` are already in the engine's axes."""

    name: str
    xml: Element
    parent: int
    local: np.ndarray
    world: np.ndarray
    stack: list[tuple[Element, np.ndarray]]  # transform elements, file axes, for animation
    instances: list[Any] = field(default_factory=list)


class _Builder:
    """State of one load: the flattened scene, the skin palette and the caches."""

    def __init__(self, doc: Any, path: Path, context: LoadContext) -> None:
        self.doc, self.path, self.context = doc, path, context
        axis = getattr(doc.assetInfo, "upaxis", None) or "Y_UP"
        if axis not in _TO_Y_UP:
            raise AssetError(path, f"unknown up_axis {axis!r}")
        self.axes = _TO_Y_UP[axis]
        self.nodes: list[_Node] = []
        self.node_ids: dict[str, list[int]] = {}
        self.node_names: set[str] = set()
        self.skeleton_index: dict[int, int] = {}
        self.palette: dict[tuple[int, bytes], int] = {}
        self.palette_nodes: list[int] = []
        self.palette_binds: list[np.ndarray] = []
        self.meshes: dict[tuple, MeshData] = {}
        self.materials: dict[str, Material] = {}

    def convert(self, matrices: np.ndarray) -> np.ndarray:
        """Matrices (..., 4, 4) from the file's axes to Y-up: C M C^-1."""
        return self.axes @ matrices @ self.axes.T

    def model(self) -> Model:
        scene = self.doc.scene or (self.doc.scenes[0] if len(self.doc.scenes) else None)
        if scene is None:  # libraries only: a valid, empty model
            return Model([], str(self.path))
        self._walk(scene.nodes, -1, ())
        stacks = [n.stack for n in self.nodes]
        clips = AnimationReader(self.doc, self.path, self.node_ids, stacks).clips(self.path.stem)
        skins = {
            id(inst): self._skin_joints(inst)
            for n in self.nodes
            for inst in n.instances
            if isinstance(getattr(inst, "controller", None), dae_controller.Skin)
        }
        animated = {node for clip in clips for node in clip.nodes}
        skeleton = None
        if skins or animated:
            self._skeleton_nodes(skins, animated)
        parts = [part for i in range(len(self.nodes)) for part in self._node_parts(i, skins)]
        if not parts:
            return Model([], str(self.path))
        if skins or animated:
            skeleton = self._skeleton()
            clips = [
                build_clip(c, stacks, self.skeleton_index, self.convert, self.path) for c in clips
            ]
        return Model(parts, str(self.path), skeleton, clips if skeleton else [])

    # --- the scene graph -----------------------------------------------------------------

    def _walk(self, children: list[Any], parent: int, ancestors: tuple[int, ...]) -> None:
        for child in children:
            if isinstance(child, dae_scene.Node):
                target = child.node if isinstance(child, dae_scene.NodeNode) else child
                if id(target) in ancestors:
                    raise AssetError(self.path, f"node {target.id!r} instances itself")
                index = self._add_node(target, parent)
                self._walk(target.children, index, (*ancestors, id(target)))
            elif parent >= 0 and isinstance(
                child, (dae_scene.GeometryNode, dae_scene.ControllerNode)
            ):
                self.nodes[parent].instances.append(child)

    def _add_node(self, node: Any, parent: int) -> int:
        xml = node.xmlnode
        stack = [(t.xmlnode, np.asarray(t.matrix, np.float64)) for t in node.transforms]
        local = np.eye(4)
        with np.errstate(over="ignore", invalid="ignore"):  # checked just below
            for _, matrix in stack:
                local = local @ matrix
            local = self.convert(local)
            world = local if parent < 0 else self.nodes[parent].world @ local
        base = node.id or xml.get("name") or xml.get("sid") or f"node{len(self.nodes)}"
        if not (np.abs(world) <= _FLOAT32_MAX).all():  # also false for NaN
            raise AssetError(self.path, f"node {base!r}: its transform is not finite")
        name, copy = base, 1
        while name in self.node_names:
            copy += 1
            name = f"{base}#{copy}"
        self.node_names.add(name)
        index = len(self.nodes)
        self.nodes.append(_Node(name, xml, parent, local, world, stack))
        if node.id:
            self.node_ids.setdefault(node.id, []).append(index)
        return index

    def _descendants(self, roots: list[int]) -> list[int]:
        inside = set(roots)
        for i, node in enumerate(self.nodes):  # parents come first
            if node.parent in inside:
                inside.add(i)
        return sorted(inside)

    def _skin_joints(self, inst: Any) -> list[int]:
        """Scene nodes of a skin's joints: names are sids (or ids) under its <skeleton> roots."""
        skin = inst.controller
        roots = []
        for element in inst.xmlnode.findall(self.doc.tag("skeleton")):
            ref = (element.text or "").strip().lstrip("#")
            if ref not in self.node_ids:
                raise AssetError(self.path, f"skin {skin.id!r}: skeleton root {ref!r} not found")
            roots += self.node_ids[ref]
        candidates = self._descendants(roots) if roots else range(len(self.nodes))
        by_attribute: list[dict[str, int]] = []  # the first candidate of each sid, id, name
        for attribute in ("sid", "id", "name"):
            first: dict[str, int] = {}
            for i in candidates:
                first.setdefault(self.nodes[i].xml.get(attribute), i)
            by_attribute.append(first)
        joints = []
        for name in _names(skin.sourcebyid[skin.joint_source].data):
            found = next((found[name] for found in by_attribute if name in found), None)
            if found is None:
                raise AssetError(
                    self.path, f"skin {skin.id!r}: joint {name!r} is not a node of the scene"
                )
            joints.append(found)
        return joints

    def _skeleton_nodes(self, skins: dict[int, list[int]], animated: set[int]) -> None:
        """Choose the skeleton's nodes (see the module docstring) and number them."""
        wanted = set(animated) | {j for joints in skins.values() for j in joints}
        for i, node in enumerate(self.nodes):
            rigid = any(
                not isinstance(getattr(inst, "controller", None), dae_controller.Skin)
                for inst in node.instances
            )
            if rigid or node.xml.get("type") == "JOINT":
                wanted.add(i)
        for i in sorted(wanted, reverse=True):
            parent = self.nodes[i].parent
            while parent >= 0 and parent not in wanted:
                wanted.add(parent)
                parent = self.nodes[parent].parent
        self.skeleton_index = {node: k for k, node in enumerate(sorted(wanted))}

    def _skeleton(self) -> SkeletonData:
        order = sorted(self.skeleton_index, key=self.skeleton_index.__getitem__)
        parents = [self.skeleton_index.get(self.nodes[i].parent, -1) for i in order]
        t, r, s = decompose(np.stack([self.nodes[i].local for i in order]))
        return SkeletonData(
            [self.nodes[i].name for i in order],
            parents,
            t,
            r,
            s,
            np.array(self.palette_nodes, np.int64),
            np.array(self.palette_binds, np.float64).reshape(-1, 4, 4),
            str(self.path),
        )

    def _slot(self, scene_node: int, inverse_bind: np.ndarray) -> int:
        """The palette slot of (node, inverse bind), shared by every part that needs it."""
        key = (self.skeleton_index[scene_node], inverse_bind.tobytes())
        if key not in self.palette:
            self.palette[key] = len(self.palette_nodes)
            self.palette_nodes.append(key[0])
            self.palette_binds.append(inverse_bind)
        return self.palette[key]

    # --- parts -----------------------------------------------------------------------------

    def _node_parts(self, index: int, skins: dict[int, list[int]]) -> list[ModelPart]:
        parts = []
        for inst in self.nodes[index].instances:
            ctl = getattr(inst, "controller", None)
            if isinstance(ctl, dae_controller.Skin):
                parts += self._skinned_parts(inst, skins[id(inst)])
            else:  # a geometry, or a morph drawn as its base shape
                geometry = inst.geometry if ctl is None else ctl.source_geometry
                slot = self._slot(index, np.eye(4)) if self.skeleton_index else None
                world = self.nodes[index].world
                influence = ("rigid", slot)
                parts += self._parts(geometry, inst.materials, self.axes, world, influence, slot)
        return parts

    def _skinned_parts(self, inst: Any, joints: list[int]) -> list[ModelPart]:
        skin = inst.controller
        binds = np.asarray(skin.sourcebyid[skin.joint_matrix_source].data, np.float64)
        shape = np.asarray(skin.bind_shape_matrix, np.float64).reshape(4, 4)
        if not (np.abs(binds) <= _FLOAT32_MAX).all() or not np.isfinite(shape).all():
            raise AssetError(self.path, f"skin {skin.id!r}: a bind matrix is not finite")
        binds = self.convert(binds.reshape(-1, 4, 4))
        slots = [self._slot(j, bind) for j, bind in zip(joints, binds, strict=True)]
        influences = _influences(skin, slots, self.path)
        placement = self.nodes[joints[0]].world @ binds[0]
        shape = self.axes @ shape
        reuse = (skin.id, *slots)  # the same skin on the same joints makes the same mesh
        influence = ("skin", influences)
        return self._parts(skin.geometry, inst.materials, shape, placement, influence, reuse)

    def _parts(self, geometry, bindings, transform, placement, influence, reuse) -> list[ModelPart]:
        bound = {m.symbol: m for m in bindings}
        parts = []
        for k, prim in enumerate(geometry.primitives):
            if isinstance(prim, polylist.Polylist):
                prim = prim.triangleset()
            if not isinstance(prim, triangleset.TriangleSet) or not len(prim):
                continue  # lines, or an empty set
            binding = bound.get(prim.material)
            material, uv_set = self._material(binding, prim)
            key = (geometry.id, k, uv_set, influence[0], reuse)
            if key not in self.meshes:
                where = f"geometry {geometry.id!r} primitive {k}"
                self.meshes[key] = self._mesh(prim, where, transform, uv_set, influence)
            parts.append(ModelPart(self.meshes[key], material, placement.astype(np.float32)))
        return parts

    def _mesh(self, prim: Any, where: str, transform: np.ndarray, uv_set, influence) -> MeshData:
        vertex_index = np.asarray(prim.vertex_index, np.int64).reshape(-1)
        missing = np.full_like(vertex_index, -1)
        uv_index = missing if uv_set is None else prim.texcoord_indexset[uv_set].reshape(-1)
        normal_index = missing if prim.normal is None else prim.normal_index.reshape(-1)
        table = np.stack([vertex_index, uv_index, normal_index], axis=1).astype(np.int64)
        present = [True, uv_set is not None, prim.normal is not None]
        if any(ok and table[:, c].min() < 0 for c, ok in enumerate(present)):
            raise AssetError(self.path, f"{where} has a negative index")
        unique, first, inverse = np.unique(table, axis=0, return_index=True, return_inverse=True)
        order = np.argsort(first)  # vertices in the order the file first uses them
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        unique, indices = unique[order], rank[inverse.reshape(-1)]
        linear = transform[:3, :3]
        positions = np.asarray(prim.vertex, np.float64)[unique[:, 0]] @ linear.T + transform[:3, 3]
        if not np.isfinite(positions).all():
            raise AssetError(self.path, f"{where} has a position that is not finite")
        if prim.normal is None:
            normals = compute_normals(positions, indices)
        else:
            normals = np.asarray(prim.normal, np.float64)[unique[:, 2]] @ np.linalg.inv(linear)
            length = np.linalg.norm(normals, axis=1, keepdims=True)
            normals = np.where(length > 1e-12, normals / np.maximum(length, 1e-12), [0, 1, 0])
        uvs = np.zeros((len(unique), 2))
        if uv_set is not None:
            uvs = np.asarray(prim.texcoordset[uv_set], np.float64)[unique[:, 1], :2].copy()
            uvs[:, 1] = 1.0 - uvs[:, 1]
        joints, weights = self._vertex_influences(unique[:, 0], len(prim.vertex), where, influence)
        name = f"{self.path.stem}/{where}"
        return MeshData(
            positions, normals, uvs, indices, name, joints, weights, has_uvs=uv_set is not None
        )

    def _vertex_influences(self, positions: np.ndarray, count: int, where: str, influence):
        kind, data = influence
        if kind == "rigid":
            if data is None:
                return None, None
            joints = np.zeros((len(positions), MAX_INFLUENCES), np.uint16)
            joints[:, 0] = data
            weights = np.zeros((len(positions), MAX_INFLUENCES), np.float32)
            weights[:, 0] = 1.0
            return joints, weights
        joints, weights = data
        if len(joints) != count:
            raise AssetError(
                self.path, f"{where}: the skin weighs {len(joints)} vertices of {count}"
            )
        unweighted = np.flatnonzero(weights[positions].sum(axis=1) <= 0.0)
        if len(unweighted):
            vertex = int(positions[unweighted[0]])
            raise AssetError(self.path, f"{where}: vertex {vertex} has no joint weight")
        return joints[positions], weights[positions]

    # --- materials ---------------------------------------------------------------------------

    def _material(self, binding: Any, prim: Any) -> tuple[Material, int | None]:
        """The bound material and the index of the texture coordinate set it samples."""
        sets = prim.sources.get("TEXCOORD") or []
        uv_set = 0 if sets else None
        if binding is None:
            return Material(), uv_set
        target = binding.target
        diffuse = target.effect.diffuse
        if sets and isinstance(diffuse, dae_material.Map):
            for semantic, input_semantic, input_set in binding.inputs:
                if semantic == diffuse.texcoord and input_semantic == "TEXCOORD":
                    chosen = [i for i, s in enumerate(sets) if str(s[3]) == str(input_set)]
                    uv_set = chosen[0] if chosen else 0
        if target.id not in self.materials:
            self.materials[target.id] = self._read_material(target)
        return self.materials[target.id], uv_set

    def _read_material(self, target: Any) -> Material:
        effect, name = target.effect, target.name or target.id
        texture, colour = None, (1.0, 1.0, 1.0, 1.0)
        if isinstance(effect.diffuse, dae_material.Map):
            texture = self._texture(effect.diffuse, name)
        elif effect.diffuse is not None:
            rgba = [float(c) for c in effect.diffuse][:4] + [1.0] * (4 - len(effect.diffuse))
            colour = (rgba[0], rgba[1], rgba[2], rgba[3])
        specular = effect.specular
        reflectivity = 0.0
        if specular is not None and not isinstance(specular, dae_material.Map):
            reflectivity = float(np.mean([float(c) for c in specular][:3]))
        shininess = effect.shininess if isinstance(effect.shininess, (int, float)) else 10.0
        if not np.isfinite([*colour, reflectivity, float(shininess)]).all():
            raise AssetError(
                self.path, f"material {name!r}: a colour or its shininess is not a finite number"
            )
        return Material(
            name=name,
            base_color=colour,
            texture=texture,
            shine_damper=max(float(shininess), 1.0),
            reflectivity=reflectivity,
            double_sided=bool(effect.double_sided),
        )

    def _texture(self, texture_map: Any, owner: str) -> ImageData:
        surface = getattr(texture_map.sampler, "surface", None)
        reference = getattr(getattr(surface, "image", None), "path", None)
        if not reference:
            raise AssetError(self.path, f"material {owner!r}: its texture names no image file")
        referrer = f"{self.path} material {owner!r}"
        return self.context.texture_at(self.path.parent, unquote(reference), referrer)


def _names(data: Any) -> list[str]:
    return [str(n) for n in np.asarray(data).reshape(-1)]


def _influences(skin: Any, slots: list[int], path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Per-position palette slots and weights (V, 4) of a skin: the four strongest of each
    vertex's influences, renormalised; a vertex with none has zero weights."""
    where = f"skin {skin.id!r}"
    index = {name: j for j, name in enumerate(_names(skin.sourcebyid[skin.joint_source].data))}
    weight_joints = _names(skin.weight_joints.data)
    unknown = [n for n in weight_joints if n not in index]
    if unknown:
        raise AssetError(path, f"{where}: vertex weights name unknown joint {unknown[0]!r}")
    slot_of = np.array([slots[index[n]] for n in weight_joints], np.int64)
    counts = np.asarray(skin.vcounts, np.int64).reshape(-1)
    pairs = np.asarray(skin.vertex_weight_index, np.int64).reshape(-1)
    if counts.min(initial=0) < 0 or len(pairs) != counts.sum() * skin.nindices:
        raise AssetError(path, f"{where}: <vcount> does not match the <v> indices")
    pairs = pairs.reshape(-1, skin.nindices)
    joint, weight_index = pairs[:, skin.offsets[0]], pairs[:, skin.offsets[1]]
    values = np.asarray(skin.weights.data, np.float64).reshape(-1)
    if len(pairs) and (joint.min() < 0 or weight_index.min() < 0):
        raise AssetError(path, f"{where}: a negative joint or weight index (bind shape joint)")
    weight = values[weight_index]
    if not np.isfinite(weight).all() or (weight < 0.0).any():
        raise AssetError(path, f"{where}: weights must be finite and not negative")
    owner = np.repeat(np.arange(len(counts)), counts)
    order = np.lexsort((-weight, owner))  # each vertex's influences, strongest first
    rank = np.arange(len(order)) - np.repeat(np.cumsum(counts) - counts, counts)
    keep = order[rank < MAX_INFLUENCES]
    column = rank[rank < MAX_INFLUENCES]
    joints = np.zeros((len(counts), MAX_INFLUENCES), np.uint16)
    weights = np.zeros((len(counts), MAX_INFLUENCES), np.float64)
    joints[owner[keep], column] = slot_of[joint[keep]]
    weights[owner[keep], column] = weight[keep]
    total = weights.sum(axis=1, keepdims=True)
    weights = np.where(total > 0.0, weights / np.where(total > 0.0, total, 1.0), 0.0)
    return joints, weights.astype(np.float32)
