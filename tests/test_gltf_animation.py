"""glTF skeletons and clips: the node set, rest pose and palette, re-skinned parts, every
sampler kind and refusal of broken animation data (real files posed against an independent
computation are test_gltf_interop's).

Synthetic files are built with test_gltf's ``GltfDoc`` so each test states the feature it covers.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from engine.animation.posing import pose_at
from engine.assets.gltf import load_gltf
from engine.math.transforms import decompose
from tests.documents import F32, I8, TRIANGLE, U8, U16, GltfDoc, refused_gltf
from tests.helpers import rest_pose, skin_vertices

I16 = 5122
SKINNED = "gltf/skinned"


# --- helpers -------------------------------------------------------------------------------


def _f32(values: Any) -> np.ndarray:
    return np.asarray(values, np.float32)


def _translation(x: float, y: float, z: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def _rotation_z(degrees: float) -> np.ndarray:
    a = np.radians(degrees)
    m = np.eye(4)
    m[:2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
    return m


def _quat_z(degrees: float) -> list[float]:
    half = np.radians(degrees) / 2
    return [0.0, 0.0, float(np.sin(half)), float(np.cos(half))]


def _column_major(matrix: np.ndarray) -> list[float]:
    return [float(v) for v in np.asarray(matrix).T.reshape(-1)]


def _animate(
    doc: GltfDoc, name: str | None, channels: list[tuple[int, str, Any, Any, str]]
) -> None:
    """Append an animation: one sampler per (node, path, times, values, interpolation)."""
    samplers, entries = [], []
    for node, path, times, values, interpolation in channels:
        kind = "VEC4" if path == "rotation" else "VEC3"
        sampler = {
            "input": doc.add(_f32(times), F32, "SCALAR"),
            "output": doc.add(_f32(values), F32, kind),
            "interpolation": interpolation,
        }
        samplers.append(sampler)
        entries.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})
    animation: dict[str, Any] = {"samplers": samplers, "channels": entries}
    if name is not None:
        animation["name"] = name
    doc.json.setdefault("animations", []).append(animation)


def _skinned_mesh(doc: GltfDoc, joints: np.ndarray, weights: np.ndarray, ctype: int = U16) -> int:
    return doc.mesh(
        {
            "POSITION": doc.add(TRIANGLE, F32, "VEC3"),
            "JOINTS_0": doc.add(joints, ctype, "VEC4"),
            "WEIGHTS_0": doc.add(_f32(weights), F32, "VEC4"),
        }
    )


def _two_bone_doc(joint_ctype: int = U16) -> tuple[GltfDoc, int, int]:
    """A mesh skinned to a two-joint chain (root at y=1, child 1 above it) whose inverse
    binds are the joints' rest worlds inverted, so the rest pose is the bind pose."""
    doc = GltfDoc()
    dtype = np.uint8 if joint_ctype == U8 else np.uint16
    joints = np.array([[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0]], dtype)
    weights = [[0.5, 0.5, 0, 0], [1, 0, 0, 0], [1, 0, 0, 0]]
    mesh = _skinned_mesh(doc, joints, weights, joint_ctype)
    tip = doc.node(root=False, name="tip", translation=[0, 1, 0])
    base = doc.node(name="base", translation=[0, 1, 0], children=[tip])
    binds = np.stack([np.linalg.inv(_translation(0, 1, 0)), np.linalg.inv(_translation(0, 2, 0))])
    ibm = doc.add(_f32([m.T for m in binds]), F32, "MAT4")  # column-major in the file
    doc.json["skins"] = [{"joints": [base, tip], "inverseBindMatrices": ibm}]
    doc.node(name="body", mesh=mesh, skin=0)
    return doc, base, tip


# --- skeleton, palette and parts ------------------------------------------------------------


@pytest.mark.parametrize("ctype", [U8, U16])
def test_skin_becomes_a_skeleton_and_palette(tmp_path: Path, ctype: int) -> None:
    doc, _, tip = _two_bone_doc(ctype)
    _animate(doc, "bend", [(tip, "rotation", [0, 1], [_quat_z(0), _quat_z(90)], "LINEAR")])
    model = load_gltf(doc.write(tmp_path))
    skeleton = model.skeleton
    assert skeleton is not None and skeleton.names == ("base", "tip")
    assert skeleton.parents.tolist() == [-1, 0]
    assert skeleton.joint_nodes.tolist() == [0, 1]
    assert np.allclose(skeleton.translations, [[0, 1, 0], [0, 1, 0]])
    (part,) = model.parts
    assert part.mesh.joints.dtype == np.uint16
    assert part.mesh.joints.tolist() == [[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0]]
    assert np.allclose(part.matrix, np.eye(4))  # bind pose, as before
    world, palette = rest_pose(model)
    assert np.allclose(world[:, :3, 3], [[0, 1, 0], [0, 2, 0]])
    assert np.allclose(palette, np.eye(4), atol=1e-6)  # rest pose == bind pose
    # Half way through the clip the tip joint has turned 45 degrees about z at (0, 2, 0):
    # the vertex fully on the tip, (1, 0, 0) in model space, swings round it.
    _, palette = pose_at(skeleton, model.animations, "bend", 0.5)
    skinned = skin_vertices(model, palette)
    offset = _rotation_z(45)[:3, :3] @ np.array([1.0, -2.0, 0.0])
    assert np.allclose(skinned[1], np.array([0.0, 2.0, 0.0]) + offset, atol=1e-5)
    assert np.allclose(skinned[2], TRIANGLE[2], atol=1e-6)  # on the unmoved base joint


def test_weights_are_renormalised(tmp_path: Path) -> None:
    doc = GltfDoc()
    joint = doc.node(name="j")
    weights = [[2, 2, 0, 0], [0.3, 0, 0, 0], [1, 1, 1, 1]]
    mesh = _skinned_mesh(doc, np.zeros((3, 4), np.uint16), weights)
    doc.json["skins"] = [{"joints": [joint]}]
    doc.node(mesh=mesh, skin=0)
    weights = load_gltf(doc.write(tmp_path)).parts[0].mesh.weights
    assert np.allclose(weights, [[0.5, 0.5, 0, 0], [1, 0, 0, 0], [0.25] * 4])


def test_joints_that_are_children_of_the_mesh_node(tmp_path: Path) -> None:
    """The skinned node's own transform is ignored for its mesh but still places its
    children, the joints (SimpleSkin is built like this)."""
    doc = GltfDoc()
    mesh = _skinned_mesh(doc, np.zeros((3, 4), np.uint16), [[1, 0, 0, 0]] * 3)
    doc.node(root=False, name="bone", translation=[0, 1, 0])
    doc.json["skins"] = [{"joints": [0]}]  # no inverseBindMatrices: identity
    doc.node(name="skinned", mesh=mesh, skin=0, translation=[5, 0, 0], children=[0])
    model = load_gltf(doc.write(tmp_path))
    skeleton = model.skeleton
    assert skeleton.names == ("skinned", "bone") and skeleton.parents.tolist() == [-1, 0]
    assert skeleton.joint_nodes.tolist() == [1]
    assert np.allclose(skeleton.inverse_binds, np.eye(4))
    world, palette = rest_pose(model)
    assert np.allclose(world[1][:3, 3], [5, 1, 0])
    # Skinning puts the vertices where the joint is, whatever the mesh node's transform.
    assert np.allclose(skin_vertices(model, palette), TRIANGLE + np.array([5, 1, 0]), atol=1e-6)
    assert np.allclose(model.parts[0].matrix, _translation(5, 1, 0), atol=1e-6)


@pytest.mark.parametrize("mirror", [False, True])
def test_root_given_as_a_matrix_is_decomposed(tmp_path: Path, mirror: bool) -> None:
    matrix = _translation(1, 2, 3) @ _rotation_z(90) @ np.diag([2.0, -3.0 if mirror else 3.0, 1, 1])
    doc = GltfDoc()
    mesh = _skinned_mesh(doc, np.zeros((3, 4), np.uint16), [[1, 0, 0, 0]] * 3)
    bone = doc.node(root=False, name="bone", translation=[1, 0, 0])
    doc.node(name="root", matrix=_column_major(matrix), children=[bone])
    doc.json["skins"] = [{"joints": [bone]}]
    doc.node(mesh=mesh, skin=0)
    _animate(doc, None, [(bone, "translation", [0, 1], [[1, 0, 0], [2, 0, 0]], "LINEAR")])
    model = load_gltf(doc.write(tmp_path))
    skeleton = model.skeleton
    assert skeleton.names == ("root", "bone")
    assert np.allclose(np.abs(skeleton.scales[0]), [2, 3, 1])
    assert (np.prod(skeleton.scales[0]) < 0) == mirror
    world, _ = rest_pose(model)
    assert np.allclose(world[0], matrix, atol=1e-6)
    assert np.allclose(world[1], matrix @ _translation(1, 0, 0), atol=1e-6)
    world, _ = pose_at(skeleton, model.animations, "animation0", 1.0)
    assert np.allclose(world[1], matrix @ _translation(2, 0, 0), atol=1e-5)


def test_decompose_survives_a_zero_scale_axis() -> None:
    matrix = _translation(4, 5, 6) @ _rotation_z(30) @ np.diag([0.0, 2.0, 1.0, 1.0])
    t, q, s = decompose(matrix)
    assert np.allclose(t, [4, 5, 6]) and np.allclose(s, [0, 2, 1])
    assert np.isclose(np.linalg.norm(q), 1.0)
    assert np.allclose(q, _quat_z(30)) or np.allclose(q, -np.array(_quat_z(30)))


def test_sheared_matrix_on_a_skeleton_node_is_refused(tmp_path: Path) -> None:
    doc, base, _ = _two_bone_doc()
    shear = np.eye(4)
    shear[0, 1] = 0.5
    doc.json["nodes"][base] = {"name": "base", "matrix": _column_major(shear), "children": [0]}
    refused_gltf(doc.write(tmp_path), "node 1 matrix is not a translation, rotation and scale")


def test_rigid_part_under_an_animated_node_gets_its_own_slot(tmp_path: Path) -> None:
    """A door on a hinge (no skin) and a static crate beside it: both parts are skinned
    rigidly; the hinge's clip turns the door; the crate never moves."""
    doc = GltfDoc()
    box = doc.mesh({"POSITION": doc.add(TRIANGLE, F32, "VEC3")})
    door = doc.node(root=False, name="door", mesh=box, translation=[1, 0, 0])
    hinge = doc.node(name="hinge", translation=[0, 0, 2], children=[door])
    doc.node(name="crate", mesh=box, translation=[10, 0, 0])  # the same mesh, instanced
    _animate(doc, "open", [(hinge, "rotation", [0, 2], [_quat_z(0), _quat_z(90)], "LINEAR")])
    model = load_gltf(doc.write(tmp_path))
    skeleton = model.skeleton
    assert skeleton.names == ("hinge", "crate", "door")
    door_part, crate_part = model.parts
    assert door_part.mesh is not crate_part.mesh  # one copy per slot
    assert skeleton.joint_nodes[door_part.mesh.joints[:, 0]].tolist() == [2, 2, 2]
    assert skeleton.joint_nodes[crate_part.mesh.joints[:, 0]].tolist() == [1, 1, 1]
    for part in model.parts:
        assert np.all(part.mesh.joints[:, 1:] == 0)
        assert part.mesh.weights.tolist() == [[1, 0, 0, 0]] * 3
        assert np.allclose(part.mesh.positions, TRIANGLE)
    assert np.allclose(skeleton.inverse_binds, np.eye(4))
    _, palette = rest_pose(model)
    for part in model.parts:  # drawing through the palette at rest == drawing with matrix
        assert np.allclose(palette[part.mesh.joints[0, 0]], part.matrix, atol=1e-6)
    _, palette = pose_at(skeleton, model.animations, "open", 2.0)
    door_matrix = _translation(0, 0, 2) @ _rotation_z(90) @ _translation(1, 0, 0)
    assert np.allclose(palette[door_part.mesh.joints[0, 0]], door_matrix, atol=1e-6)
    assert np.allclose(palette[crate_part.mesh.joints[0, 0]], crate_part.matrix, atol=1e-6)
    expected = (door_matrix @ np.c_[TRIANGLE, np.ones(3)].T).T[:, :3]
    assert np.allclose(skin_vertices(model, palette, part=0), expected, atol=1e-6)


def test_second_skin_joints_are_moved_to_its_palette_slots(tmp_path: Path) -> None:
    doc = GltfDoc()
    a0, a1 = doc.node(name="a0"), doc.node(name="a1")
    b0, b1, b2 = (
        doc.node(name="b0"),
        doc.node(name="b1"),
        doc.node(name="b2", translation=[3, 0, 0]),
    )
    joints = np.array([[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0]], np.uint8)
    first = _skinned_mesh(doc, joints, [[1, 0, 0, 0]] * 3, U8)
    second_joints = np.array([[2, 0, 0, 0], [1, 0, 0, 0], [2, 0, 0, 0]], np.uint8)
    second = _skinned_mesh(doc, second_joints, [[1, 0, 0, 0]] * 3, U8)
    doc.json["skins"] = [{"joints": [a0, a1]}, {"joints": [b0, b1, b2]}]
    doc.node(mesh=first, skin=0)
    doc.node(mesh=second, skin=1)
    model = load_gltf(doc.write(tmp_path))
    skeleton = model.skeleton
    names = [skeleton.names[n] for n in skeleton.joint_nodes]
    assert names == ["a0", "a1", "b0", "b1", "b2"]
    assert model.parts[0].mesh.joints.tolist() == joints.tolist()
    assert model.parts[1].mesh.joints[:, 0].tolist() == [4, 3, 4]  # 2 + (2, 1, 2)
    _, palette = rest_pose(model)
    assert np.allclose(skin_vertices(model, palette, part=1)[0], TRIANGLE[0] + [3, 0, 0])


def test_a_file_without_skins_or_animations_has_no_skeleton(tmp_path: Path) -> None:
    doc = GltfDoc()
    doc.triangle()
    model = load_gltf(doc.write(tmp_path))
    assert model.skeleton is None and model.animations == []
    assert model.parts[0].mesh.joints is None


def test_duplicate_and_missing_node_names_are_made_unique(tmp_path: Path) -> None:
    doc = GltfDoc()
    box = doc.mesh({"POSITION": doc.add(TRIANGLE, F32, "VEC3")})
    doc.node(name="node2", mesh=box)
    doc.node(name="node2", mesh=box)
    doc.node(mesh=box)
    _animate(doc, None, [(0, "scale", [0, 1], [[1, 1, 1], [2, 2, 2]], "LINEAR")])
    names = load_gltf(doc.write(tmp_path)).skeleton.names
    assert len(set(names)) == 3 and names[0] == "node2" and names[1] != "node2"


# --- clips ---------------------------------------------------------------------------------


def _clips_doc() -> tuple[GltfDoc, int, int]:
    doc = GltfDoc()
    box = doc.mesh({"POSITION": doc.add(TRIANGLE, F32, "VEC3")})
    arm = doc.node(root=False, name="arm", mesh=box)
    body = doc.node(name="body", children=[arm])
    return doc, body, arm


def test_two_named_clips_step_and_cubic_spline(tmp_path: Path) -> None:
    doc, body, arm = _clips_doc()
    _animate(
        doc, "hop", [(body, "translation", [0, 1, 2], [[0, 0, 0], [0, 5, 0], [0, 7, 0]], "STEP")]
    )
    # CUBICSPLINE output per key: in-tangent, value, out-tangent. From 0 to 0 over one
    # second with out-tangent 2 at the first key: p(s) = (s^3 - 2s^2 + s) * 2.
    cubic = [[0, 0, 0], [0, 0, 0], [2, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]]
    _animate(doc, "wiggle", [(arm, "translation", [0.5, 1.5], cubic, "CUBICSPLINE")])
    model = load_gltf(doc.write(tmp_path))
    assert [c.name for c in model.animations] == ["hop", "wiggle"]
    hop, wiggle = model.animations
    assert hop.duration == pytest.approx(2.0) and wiggle.duration == pytest.approx(1.5)
    skeleton = model.skeleton
    assert skeleton.names == ("body", "arm")
    world, _ = pose_at(skeleton, model.animations, "hop", 0.99)
    assert np.allclose(world[0][:3, 3], [0, 0, 0])  # STEP holds the earlier key
    world, _ = pose_at(skeleton, model.animations, "hop", 1.5)
    assert np.allclose(world[1][:3, 3], [0, 5, 0])  # the arm rides on the body
    world, _ = pose_at(skeleton, model.animations, 1, 1.0)  # s = 0.5: 0.125 * 2 ... = 0.25
    assert np.allclose(world[1][:3, 3], [0.25, 0, 0], atol=1e-6)
    world, _ = pose_at(skeleton, model.animations, "wiggle", 0.0)  # before the first key
    assert np.allclose(world[1][:3, 3], [0, 0, 0])


def test_clip_starting_after_zero_keeps_its_times(tmp_path: Path) -> None:
    doc, body, _ = _clips_doc()
    _animate(doc, "late", [(body, "translation", [1, 3], [[0, 0, 0], [4, 0, 0]], "LINEAR")])
    model = load_gltf(doc.write(tmp_path))
    (clip,) = model.animations
    assert clip.duration == pytest.approx(3.0)
    assert clip.channels[0].track.times.tolist() == [1.0, 3.0]
    world, _ = pose_at(model.skeleton, model.animations, "late", 2.0)
    assert np.allclose(world[0][:3, 3], [2, 0, 0])


@pytest.mark.parametrize(("ctype", "scale"), [(I16, 32767), (I8, 127), (U16, 65535)])
def test_normalised_integer_rotation_keys(tmp_path: Path, ctype: int, scale: int) -> None:
    doc, body, _ = _clips_doc()
    keys = np.array([_quat_z(0), _quat_z(90)])  # all components >= 0, so unsigned fits too
    dtype = {I16: np.int16, I8: np.int8, U16: np.uint16}[ctype]
    output = doc.add(np.round(keys * scale).astype(dtype), ctype, "VEC4", normalized=True)
    doc.json["animations"] = [
        {
            "samplers": [{"input": doc.add(_f32([0, 1]), F32, "SCALAR"), "output": output}],
            "channels": [{"sampler": 0, "target": {"node": body, "path": "rotation"}}],
        }
    ]
    model = load_gltf(doc.write(tmp_path))
    world, _ = pose_at(model.skeleton, model.animations, 0, 1.0)
    assert np.allclose(
        world[0][:3, :3], _rotation_z(90)[:3, :3], atol=2e-2 if scale < 200 else 1e-4
    )


def test_non_unit_quaternion_keys_are_normalised(tmp_path: Path) -> None:
    doc, body, _ = _clips_doc()
    keys = [np.array(_quat_z(0)) * 3, np.array(_quat_z(60)) * 0.5]
    _animate(doc, "turn", [(body, "rotation", [0, 1], keys, "LINEAR")])
    model = load_gltf(doc.write(tmp_path))
    values = model.animations[0].channels[0].track.values
    assert np.allclose(np.linalg.norm(values, axis=1), 1.0)
    world, _ = pose_at(model.skeleton, model.animations, 0, 0.5)
    assert np.allclose(world[0], _rotation_z(30), atol=1e-6)


def test_morph_weight_channels_are_skipped(tmp_path: Path) -> None:
    doc, body, arm = _clips_doc()
    _animate(doc, "mix", [(body, "translation", [0, 1], [[0, 0, 0], [1, 0, 0]], "LINEAR")])
    weights = doc.add(_f32([[0.0], [1.0]]), F32, "SCALAR")
    animation = doc.json["animations"][0]
    animation["samplers"].append({"input": animation["samplers"][0]["input"], "output": weights})
    animation["channels"].append({"sampler": 1, "target": {"node": arm, "path": "weights"}})
    (clip,) = load_gltf(doc.write(tmp_path)).animations
    assert [(c.node, c.path) for c in clip.channels] == [(0, "translation")]


# --- refusals ------------------------------------------------------------------------------


def _broken(tmp_path: Path, mutate: Any, *phrases: str) -> None:
    doc, body, arm = _clips_doc()
    _animate(doc, "walk", [(body, "translation", [0, 1, 2], [[0, 0, 0]] * 3, "LINEAR")])
    mutate(doc, body, arm)
    refused_gltf(doc.write(tmp_path), *phrases)


def _set(doc: GltfDoc, where: str, value: Any) -> None:
    """Set doc.json at a dotted path of animation 0 (e.g. 'channels.0.target.node')."""
    *keys, last = where.split(".")
    target: Any = doc.json["animations"][0]
    for key in keys:
        target = target[int(key)] if key.isdigit() else target[key]
    target[last] = value


@pytest.mark.parametrize(
    ("where", "value", "phrases"),
    [
        (
            "channels.0.target.node",
            9,
            ("'walk'", "channel 0 target refers to node 9, but the file defines only nodes 0.."),
        ),
        (
            "channels.0.sampler",
            3,
            ("channel 0 refers to sampler 3, but animation 0 defines only sampler 0",),
        ),
        ("channels.0.sampler", None, ("channel 0 has no sampler",)),
        ("channels.0.target.path", "colour", ("path 'colour'",)),
        ("samplers.0.interpolation", "BEZIER", ("interpolation 'BEZIER'",)),
        ("samplers.0.interpolation", "CUBICSPLINE", ("3 values", "needs 3 x 3")),
        (
            "samplers.0.input",
            40,
            ("input refers to accessor 40, but the file defines only accessors 0..",),
        ),
    ],
)
def test_broken_channels_and_samplers_are_refused(
    tmp_path: Path, where: str, value: Any, phrases: tuple[str, ...]
) -> None:
    _broken(tmp_path, lambda doc, *_: _set(doc, where, value), *phrases)


def test_output_count_must_match_input(tmp_path: Path) -> None:
    def mutate(doc: GltfDoc, body: int, arm: int) -> None:
        _set(doc, "samplers.0.output", doc.add(_f32([[0, 0, 0]] * 2), F32, "VEC3"))

    _broken(tmp_path, mutate, "output has 2 values", "LINEAR with 3 key times needs 3")


def test_key_times_must_increase(tmp_path: Path) -> None:
    def mutate(doc: GltfDoc, body: int, arm: int) -> None:
        _set(doc, "samplers.0.input", doc.add(_f32([0, 2, 1]), F32, "SCALAR"))

    _broken(tmp_path, mutate, "channel 0", "strictly increasing")


def test_key_times_must_be_floats(tmp_path: Path) -> None:
    def mutate(doc: GltfDoc, body: int, arm: int) -> None:
        _set(doc, "samplers.0.input", doc.add(np.array([0, 1, 2], np.uint8), U8, "SCALAR"))

    _broken(tmp_path, mutate, "input", "componentType 5121")


def test_integer_rotation_keys_must_be_normalised(tmp_path: Path) -> None:
    def mutate(doc: GltfDoc, body: int, arm: int) -> None:
        doc.json["animations"][0]["channels"][0]["target"]["path"] = "rotation"
        keys = np.array([[0, 0, 0, 127]] * 3, np.int8)
        _set(doc, "samplers.0.output", doc.add(keys, I8, "VEC4"))

    _broken(tmp_path, mutate, "must be normalized")


def test_a_node_path_animated_twice_in_one_clip_is_refused(tmp_path: Path) -> None:
    def mutate(doc: GltfDoc, body: int, arm: int) -> None:
        channels = doc.json["animations"][0]["channels"]
        channels.append(dict(channels[0]))

    _broken(tmp_path, mutate, "animation 'walk'", "twice")


def test_all_zero_weights_are_refused(tmp_path: Path) -> None:
    doc, _, _ = _two_bone_doc()
    weights = doc.add(_f32([[1, 0, 0, 0], [0, 0, 0, 0], [1, 0, 0, 0]]), F32, "VEC4")
    doc.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = weights
    refused_gltf(doc.write(tmp_path), "WEIGHTS_0", "vertex 1 has all-zero weights")


def test_negative_weights_are_refused(tmp_path: Path) -> None:
    doc, _, _ = _two_bone_doc()
    weights = doc.add(_f32([[1, 0, 0, 0], [1, 0, 0, 0], [2, -1, 0, 0]]), F32, "VEC4")
    doc.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = weights
    refused_gltf(doc.write(tmp_path), "vertex 2 has a negative weight")


def test_joint_index_beyond_its_own_skin_is_refused_with_two_skins(tmp_path: Path) -> None:
    """Joint 2 exists in the palette (skin 0 has 2 joints, skin 1 one) but not in skin 1."""
    doc, _, _ = _two_bone_doc()
    extra = doc.node(name="extra")
    doc.json["skins"].append({"joints": [extra]})
    mesh = _skinned_mesh(doc, np.full((3, 4), 2, np.uint16), [[1, 0, 0, 0]] * 3)
    doc.node(mesh=mesh, skin=1)
    refused_gltf(doc.write(tmp_path), f"mesh {mesh} uses a joint beyond skin 1")


def test_skin_on_a_mesh_without_joints_is_refused(tmp_path: Path) -> None:
    doc, _, _ = _two_bone_doc()
    attributes = doc.json["meshes"][0]["primitives"][0]["attributes"]
    del attributes["JOINTS_0"], attributes["WEIGHTS_0"]
    refused_gltf(doc.write(tmp_path), "has skin 0", "no JOINTS_0/WEIGHTS_0")


def test_too_few_inverse_bind_matrices_are_refused(tmp_path: Path) -> None:
    doc, _, _ = _two_bone_doc()
    doc.json["skins"][0]["inverseBindMatrices"] = doc.add(_f32([np.eye(4)]), F32, "MAT4")
    refused_gltf(doc.write(tmp_path), "skin 0 inverseBindMatrices has fewer matrices than joints")
