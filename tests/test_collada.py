"""COLLADA loading: ThinMatrix's animated character, small documents written here for each
feature (a posed joint chain, influence reduction, up-axis conversion, materials, rigid parts
of a rig), and refusal of broken files by name.
"""

from __future__ import annotations

import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.animation.posing import pose_at
from engine.animation.skeleton import global_matrices, local_matrices, palette_matrices
from engine.assets.collada import load_collada
from engine.assets.loader import load_model
from engine.errors import AssetError
from tests.conftest import require_testdata
from tests.documents import (
    CHAIN_POSITIONS,
    dae_animation,
    dae_chain,
    dae_document,
    dae_geometry,
    dae_matrix,
    dae_skin,
    dae_textured,
    rotation_z,
    translation,
    write_dae,
)

NS = {"c": "http://www.collada.org/2005/11/COLLADASchema"}
Z_TO_Y = np.array([[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]], np.float64)


# --- writing documents ---------------------------------------------------------------------


def _skinned(mesh, palette: np.ndarray) -> np.ndarray:
    """Linear blend skinning of a mesh's positions by a palette (P, 4, 4)."""
    points = np.c_[mesh.positions, np.ones(len(mesh.positions))]
    moved = np.einsum("vkij,vj->vki", palette[mesh.joints.astype(np.int64)], points)
    return (moved[..., :3] * mesh.weights[..., None]).sum(axis=1)


# --- a three-joint chain with known motion --------------------------------------------------


def test_chain_joints_follow_the_hand_computed_motion(tmp_path):
    model = load_collada(dae_chain(tmp_path))
    skeleton = model.skeleton
    assert skeleton.names == ("Rig", "Root", "Mid", "Tip")
    assert list(skeleton.parents) == [-1, 0, 1, 2]
    assert [c.name for c in model.animations] == ["model"]
    assert model.animations[0].duration == pytest.approx(1.0)
    half = np.sqrt(0.5)
    expected = {
        0.0: {"Root": (0, 0, 0), "Mid": (0, 1, 0), "Tip": (0, 2, 0)},
        0.5: {"Root": (0.5, 0, 0), "Mid": (0.5, 1, 0), "Tip": (0.5 - half, 1 + half, 0)},
        1.0: {"Root": (1, 0, 0), "Mid": (1, 1, 0), "Tip": (0, 1, 0)},
    }
    for time, joints in expected.items():
        world, _ = pose_at(skeleton, model.animations, 0, time)
        for name, position in joints.items():
            np.testing.assert_allclose(world[skeleton.index(name), :3, 3], position, atol=1e-6)


def test_chain_skin_moves_each_vertex_with_its_joint(tmp_path):
    model = load_collada(dae_chain(tmp_path))
    (part,) = model.parts
    mesh = part.mesh
    np.testing.assert_allclose(part.matrix, np.eye(4), atol=1e-6)  # rest pose = bind pose
    _, palette = pose_at(model.skeleton, model.animations, 0, 1.0)
    moved = _skinned(mesh, palette)
    # Root's vertices slide by +x; the tip vertex turns with Mid to Tip's place (0, 1, 0).
    for source, target in [(0, (0.9, 0, 0)), (1, (1.1, 0, 0)), (2, (1, 1, 0)), (3, (0, 1, 0))]:
        row = np.flatnonzero(np.all(np.isclose(mesh.positions, CHAIN_POSITIONS[source]), 1))
        assert len(row) == 1
        np.testing.assert_allclose(moved[row[0]], target, atol=1e-6)


def test_step_interpolation_holds_each_key(tmp_path):
    model = load_collada(dae_chain(tmp_path, "STEP"))
    assert {c.track.interpolation for c in model.animations[0].channels} == {"STEP"}
    world, _ = pose_at(model.skeleton, model.animations, 0, 0.9)
    np.testing.assert_allclose(world[model.skeleton.index("Tip"), :3, 3], (0, 2, 0), atol=1e-6)


def test_a_named_animation_clip_names_the_clip_and_shifts_its_start(tmp_path):
    text = (
        dae_chain(tmp_path)
        .read_text()
        .replace(
            "<library_visual_scenes>",
            '<library_animation_clips><animation_clip id="walk" name="Walk" start="0.5">'
            '<instance_animation url="#root"/></animation_clip></library_animation_clips>'
            "<library_visual_scenes>",
        )
    )
    model = load_collada(write_dae(tmp_path, text, "clip.dae"))
    (clip,) = model.animations
    assert clip.name == "Walk" and clip.duration == pytest.approx(0.5)
    assert clip.nodes == {model.skeleton.index("Root")}  # only the instanced animation


# --- influences ------------------------------------------------------------------------------


def test_more_than_four_influences_keep_the_strongest_four_renormalised(tmp_path):
    names = [f"J{i}" for i in range(6)]
    joints = "".join(
        f'<node id="{n}" sid="{n}" type="JOINT">{dae_matrix(np.eye(4))}</node>' for n in names
    )
    nodes = joints + '<node id="Body"><instance_controller url="#skin"/></node>'
    # Position 0 has six influences; positions 1 and 2 one each. Position 0 is used by two
    # corners with different UVs, so it becomes two vertices that both need its weights.
    weights = [0.05, 0.3, 0.12, 0.25, 0.2, 0.08, 1.0]
    v = [0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 1, 6, 2, 6]
    positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    uvs = [[0, 0], [1, 0], [0, 1], [0.5, 0.5]]
    p = [0, 0, 1, 1, 2, 2, 0, 3, 2, 2, 1, 1]  # (vertex, uv) corners
    geometry = dae_geometry("tri", positions, p, uvs=uvs)
    skin = dae_skin("skin", "tri", names, [np.eye(4)] * 6, weights, [6, 1, 1], v)
    model = load_collada(
        write_dae(tmp_path, dae_document(nodes, geometries=geometry, controllers=skin))
    )
    mesh = model.parts[0].mesh
    slot_names = [model.skeleton.names[n] for n in model.skeleton.joint_nodes]
    corner = np.flatnonzero(np.all(mesh.positions == 0.0, axis=1))
    assert len(corner) == 2
    kept = np.array([0.3, 0.25, 0.2, 0.12])
    for row in corner:
        assert [slot_names[j] for j in mesh.joints[row]] == ["J1", "J3", "J4", "J2"]
        np.testing.assert_allclose(mesh.weights[row], kept / kept.sum(), rtol=1e-6)
    others = np.flatnonzero(~np.all(mesh.positions == 0.0, axis=1))
    np.testing.assert_allclose(mesh.weights[others], [[1, 0, 0, 0]] * len(others))
    assert {slot_names[mesh.joints[r, 0]] for r in others} == {"J1", "J2"}


# --- axes, geometry and materials ----------------------------------------------------------


@pytest.mark.parametrize(
    ("up", "points", "normal"),
    [
        ("Z_UP", [[0, 5, 0], [1, 5, 0], [0, 7, 0]], [0, 0, 1]),
        ("Y_UP", [[0, 0, 5], [1, 0, 5], [0, 0, 7]], [0, -1, 0]),
    ],
)
def test_z_up_files_are_turned_y_up_and_y_up_files_are_kept(tmp_path, up, points, normal):
    geometry = dae_geometry(
        "tri", [[0, 0, 0], [1, 0, 0], [0, 0, 2]], [0, 0, 1, 0, 2, 0], normals=[[0, -1, 0]]
    )
    node = (
        '<node id="Thing"><translate sid="location">0 0 5</translate>'
        '<instance_geometry url="#tri"/></node>'
    )
    model = load_collada(write_dae(tmp_path, dae_document(node, up=up, geometries=geometry)))
    (part,) = model.parts
    assert model.skeleton is None and model.animations == []
    world = part.mesh.positions @ part.matrix[:3, :3].T + part.matrix[:3, 3]
    np.testing.assert_allclose(world, points, atol=1e-6)
    np.testing.assert_allclose(part.mesh.normals, [normal] * 3, atol=1e-6)


def test_polylists_are_triangulated_and_missing_normals_computed(tmp_path):
    quad = [[0, 0, 0], [1, 0, 0], [1, 0, -1], [0, 0, -1]]  # in the y = 0 plane, facing +y
    geometry = dae_geometry("quad", quad, [0, 1, 2, 3], poly=[4])
    node = '<node id="Floor"><instance_geometry url="#quad"/></node>'
    model = load_collada(write_dae(tmp_path, dae_document(node, geometries=geometry)))
    mesh = model.parts[0].mesh
    assert mesh.triangle_count == 2
    np.testing.assert_allclose(mesh.normals, [[0, 1, 0]] * 4, atol=1e-6)


def test_textures_are_url_decoded_and_uvs_flipped_colours_kept(tmp_path):
    Image.new("RGBA", (2, 3), (10, 20, 30, 255)).save(tmp_path / "my tex.png")
    model = load_collada(dae_textured(tmp_path, "my%20tex.png"))
    textured, red = model.parts
    assert textured.material.name == "Skin"
    assert textured.material.texture.pixels.shape == (3, 2, 4)
    assert textured.material.texture.pixels[0, 0].tolist() == [10, 20, 30, 255]
    row = np.flatnonzero(np.all(textured.mesh.positions == 0.0, axis=1))[0]
    np.testing.assert_allclose(textured.mesh.uvs[row], (0.25, 0.9), atol=1e-6)
    assert red.material.texture is None and not red.mesh.has_uvs
    assert red.material.base_color == pytest.approx((0.8, 0.1, 0.2, 1.0))


def test_strict_refuses_a_missing_texture_naming_the_image_and_the_model(tmp_path):
    path = dae_textured(tmp_path, "gone%20away.png")
    with pytest.raises(AssetError, match=r"texture .* not found") as info:
        load_collada(path, strict=True)
    assert "gone away.png" in str(info.value) and str(path) in str(info.value)


def test_a_missing_texture_is_the_placeholder_and_one_warning(tmp_path, caplog):
    from engine.assets.lenient import placeholder_texture

    path = dae_textured(tmp_path, "gone%20away.png")
    textured, _ = load_collada(path).parts
    assert textured.material.texture is placeholder_texture()
    (record,) = caplog.records
    assert record.levelname == "WARNING" and str(path) in record.getMessage()
    assert "gone away.png not found" in record.getMessage()


@pytest.mark.parametrize(
    "reference",
    ["../outside.png", "/etc/passwd", "file:///etc/passwd", "file%3A//x.png", "C:/art/x.png"],
)
def test_an_image_path_out_of_the_folder_is_never_read(tmp_path, reference):
    """Strict, refused; lenient (as Blender and assimp open such files), the placeholder."""
    from engine.assets.lenient import placeholder_texture

    (tmp_path / "outside.png").write_bytes(b"")  # not an image: reading it would fail
    (tmp_path / "model").mkdir()
    path = dae_textured(tmp_path / "model", reference)
    with pytest.raises(AssetError, match="refuses file reference") as info:
        load_collada(path, strict=True)
    assert info.value.path == str(path)
    assert load_collada(path).parts[0].material.texture is placeholder_texture()


def test_a_doctype_or_a_zip_is_refused(tmp_path):
    import zipfile

    text = dae_textured(tmp_path, "x.png").read_text()
    entity = '<!DOCTYPE c [<!ENTITY e SYSTEM "file:///etc/passwd">]>'
    path = write_dae(tmp_path, text.replace("?>", "?>" + entity, 1), "doctype.dae")
    with pytest.raises(AssetError, match="refuses a DOCTYPE"):
        load_collada(path)
    zipped = tmp_path / "zipped.dae"
    with zipfile.ZipFile(zipped, "w") as archive:
        archive.writestr("model.dae", text)
    with pytest.raises(AssetError, match="zip archive"):
        load_collada(zipped)


def test_a_document_without_geometry_is_an_empty_model(tmp_path, caplog):
    path = write_dae(tmp_path, dae_document('<node id="Empty"/>'))
    assert load_collada(path).parts == []
    assert "holds no triangles" in caplog.records[0].getMessage()
    with pytest.raises(AssetError, match="holds no triangles"):
        load_collada(path, strict=True)


def test_rigid_parts_of_an_animated_model_get_their_node_as_a_palette_slot(tmp_path):
    # A blade hangs off a spinning hub; the model has no skin at all.
    geometry = dae_geometry("blade", [[0, 0, 0], [1, 0, 0], [1, 0.1, 0]], [0, 1, 2])
    nodes = (
        f'<node id="Hub">{dae_matrix(translation(0, 3, 0))}'
        f'<node id="Blade">{dae_matrix(translation(0.5, 0, 0))}'
        '<instance_geometry url="#blade"/></node></node>'
    )
    spin = dae_animation(
        "spin",
        "Hub/transform",
        [0, 1],
        [translation(0, 3, 0), translation(0, 3, 0) @ rotation_z(90)],
    )
    path = write_dae(tmp_path, dae_document(nodes, geometries=geometry, animations=spin))
    model = load_collada(path)
    (part,) = model.parts
    skeleton = model.skeleton
    assert skeleton.names == ("Hub", "Blade")
    (slot,) = set(part.mesh.joints[:, 0].tolist())
    assert skeleton.joint_nodes[slot] == skeleton.index("Blade")
    np.testing.assert_array_equal(part.mesh.weights, [[1, 0, 0, 0]] * 3)
    rest = local_matrices(
        skeleton.translations[None], skeleton.rotations[None], skeleton.scales[None]
    )
    rest_palette = palette_matrices(skeleton, global_matrices(skeleton, rest))[0]
    np.testing.assert_allclose(rest_palette[slot], part.matrix, atol=1e-6)
    np.testing.assert_allclose(part.matrix[:3, 3], (0.5, 3, 0), atol=1e-6)
    _, palette = pose_at(skeleton, model.animations, 0, 1.0)
    np.testing.assert_allclose(_skinned(part.mesh, palette)[1], (0, 4.5, 0), atol=1e-6)


# --- broken files ------------------------------------------------------------------------------


def test_a_missing_file_is_an_error_naming_it(tmp_path):
    for load in (load_collada, load_model):
        with pytest.raises(AssetError, match="not found") as info:
            load(tmp_path / "absent.dae")
        assert "absent.dae" in str(info.value)


def _chain_with(tmp_path: Path, old: str, new: str) -> Path:
    text = dae_chain(tmp_path).read_text()
    assert old in text
    return write_dae(tmp_path, text.replace(old, new, 1), "broken.dae")


@pytest.mark.parametrize(
    ("old", "new", "problem"),
    [
        ("</COLLADA>", "</COLLAD>", "malformed XML: mismatched tag"),
        ('target="Mid/transform"', 'target="Elbow/transform"', "missing node 'Elbow'"),
        ('target="Mid/transform"', 'target="Mid/location"', "no transform 'location'"),
        (">0.0 1.0</float_array>", ">1.0 1.0</float_array>", "key times are not increasing"),
        ("<vcount>1 1 1 1</vcount>", "<vcount>1 1 1 0</vcount>", "does not match"),
        ("<vcount>1 1 1 1</vcount>", f"<vcount>{10**20} 1 1 1</vcount>", "OverflowError"),
        ("Root Mid Tip</Name_array>", "Root Mid Toe</Name_array>", "joint 'Toe' is not a node"),
        ("<skeleton>#Root</skeleton>", "<skeleton>#Nowhere</skeleton>", "'Nowhere' not found"),
    ],
)
def test_broken_documents_are_errors_naming_the_file(tmp_path, old, new, problem):
    path = _chain_with(tmp_path, old, new)
    with pytest.raises(AssetError, match=problem) as info:
        load_collada(path)
    assert str(path) in str(info.value)


def test_a_used_vertex_without_weight_is_an_error(tmp_path):
    # The tip vertex's only influence weighs 0.
    path = _chain_with(tmp_path, "<v>0 0 0 0 1 0 2 0</v>", "<v>0 0 0 0 1 0 2 1</v>")
    text = path.read_text().replace(
        'count="1">1.0</float_array>', 'count="2">1.0 0.0</float_array>'
    )
    text = text.replace(
        '<accessor source="#skin-w-a" count="1"', '<accessor source="#skin-w-a" count="2"'
    )
    path.write_text(text)
    with pytest.raises(AssetError, match="vertex 3 has no joint weight") as info:
        load_collada(path)
    assert str(path) in str(info.value)


# --- ThinMatrix's character ------------------------------------------------------------------


@pytest.fixture(scope="module")
def character(tmp_path_factory):
    """The shared model.dae beside its texture under the name the file uses
    ("character%20Texture.png"; the shared folder holds it as diffuse.png)."""
    source = require_testdata() / "collada"
    folder = tmp_path_factory.mktemp("character")
    shutil.copy(source / "model.dae", folder / "model.dae")
    shutil.copy(source / "diffuse.png", folder / "character Texture.png")
    return folder / "model.dae", load_model(folder / "model.dae")


def test_the_shared_character_names_its_missing_texture():
    path = require_testdata() / "collada" / "model.dae"
    with pytest.raises(AssetError, match=r"character Texture\.png"):
        load_model(path, strict=True)


def test_character_has_sixteen_joints_a_clip_and_a_texture(character):
    _, model = character
    (part,) = model.parts
    assert model.skeleton.palette_size == 16
    joint_names = {model.skeleton.names[n] for n in model.skeleton.joint_nodes}
    assert {"Torso", "Head", "Hand_L", "Foot_R"} <= joint_names
    (clip,) = model.animations
    assert clip.name == "model" and clip.duration == pytest.approx(0.8333333)
    assert part.material.texture is not None and part.material.texture.width == 1024
    mesh = part.mesh
    assert mesh.joints.shape == (len(mesh.positions), 4) and mesh.joints.dtype == np.uint16
    np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-5)


def test_character_keeps_the_strongest_four_of_up_to_six_influences(character):
    path, model = character
    root = ET.parse(path).getroot()
    weights_node = root.find(".//c:vertex_weights", NS)
    counts = np.array(weights_node.find("c:vcount", NS).text.split(), int)
    pairs = np.array(weights_node.find("c:v", NS).text.split(), int).reshape(-1, 2)
    values = np.array(
        root.find(".//c:source[@id='Armature_Cube-skin-weights']/c:float_array", NS).text.split(),
        float,
    )
    names = root.find(".//c:Name_array[@id='Armature_Cube-skin-joints-array']", NS).text.split()
    positions = np.array(
        root.find(".//c:float_array[@id='Cube-mesh-positions-array']", NS).text.split(), float
    ).reshape(-1, 3)
    assert counts.max() == 6
    mesh = model.parts[0].mesh
    skeleton = model.skeleton
    slot_names = [skeleton.names[n] for n in skeleton.joint_nodes]
    starts = np.cumsum(counts) - counts
    converted = positions @ Z_TO_Y[:3, :3].T
    for vertex in np.flatnonzero(counts > 4):
        mine = pairs[starts[vertex] : starts[vertex] + counts[vertex]]
        order = np.argsort(-values[mine[:, 1]], kind="stable")[:4]
        strongest = values[mine[order, 1]]
        rows = np.flatnonzero(np.all(np.abs(mesh.positions - converted[vertex]) < 1e-5, axis=1))
        assert len(rows) >= 1
        for row in rows:
            got = sorted(
                zip(mesh.weights[row], [slot_names[j] for j in mesh.joints[row]], strict=True),
                reverse=True,
            )
            np.testing.assert_allclose(
                [w for w, _ in got], np.sort(strongest)[::-1] / strongest.sum(), rtol=1e-5
            )
            assert {n for _, n in got} == {names[j] for j in mine[order, 0]}


def test_character_stands_up_along_y_and_its_bind_pose_reproduces_the_mesh(character):
    _, model = character
    (part,) = model.parts
    positions = part.mesh.positions
    lo, hi = positions.min(axis=0), positions.max(axis=0)
    width, height, depth = hi - lo
    assert height > 8.0 and height > 1.5 * width and height > 2 * depth
    assert abs(lo[1]) < 0.1  # feet on the ground
    skeleton = model.skeleton
    rest = local_matrices(
        skeleton.translations[None], skeleton.rotations[None], skeleton.scales[None]
    )
    palette = palette_matrices(skeleton, global_matrices(skeleton, rest))[0]
    np.testing.assert_allclose(_skinned(part.mesh, palette), positions, atol=1e-4)
    world = global_matrices(skeleton, rest)[0]
    head, torso, foot = (world[skeleton.index(n), 1, 3] for n in ("Head", "Torso", "Foot_L"))
    assert head > torso > foot


def _raw_key_matrices(path: Path) -> dict[str, np.ndarray]:
    """Each animated joint's key matrices (K, 4, 4) straight from the XML."""
    root = ET.parse(path).getroot()
    keys = {}
    for animation in root.iter(f"{{{NS['c']}}}animation"):
        channel = animation.find("c:channel", NS)
        if channel is None:
            continue
        output = animation.find("c:source[2]/c:float_array", NS)
        matrices = np.array(output.text.split(), float).reshape(-1, 4, 4)
        keys[channel.get("target").split("/")[0]] = matrices
    return keys


def test_character_key_poses_match_the_file_and_joints_stay_connected(character):
    path, model = character
    skeleton, (clip,) = model.skeleton, model.animations
    raw = _raw_key_matrices(path)
    assert len(raw) == 16
    times = clip.groups[0].times
    assert len(times) == 5
    for k, time in enumerate(times):
        world, _ = pose_at(skeleton, model.animations, 0, time)
        for j, name in enumerate(skeleton.names):
            if name not in raw:
                continue
            chain, node = np.eye(4), j
            while skeleton.names[node] in raw:
                chain = raw[skeleton.names[node]][k] @ chain
                node = int(skeleton.parents[node])
            expected = world[node] @ Z_TO_Y @ chain @ Z_TO_Y.T
            np.testing.assert_allclose(world[j], expected, atol=1e-4)
    rest_world, _ = pose_at(skeleton, model.animations, 0, times[0])
    # Bones between joints keep their length; the Torso bobs on the Armature (root motion).
    joints = set(skeleton.joint_nodes.tolist())
    bones = [j for j in joints if skeleton.parents[j] in joints]
    parent = skeleton.parents[bones]
    length = np.linalg.norm(rest_world[bones, :3, 3] - rest_world[parent, :3, 3], axis=1)
    for time in np.linspace(0.0, clip.duration, 11):
        world, palette = pose_at(skeleton, model.animations, 0, time)
        now = np.linalg.norm(world[bones, :3, 3] - world[parent, :3, 3], axis=1)
        np.testing.assert_allclose(now, length, atol=1e-4)
        posed = _skinned(model.parts[0].mesh, palette)
        width, height, depth = posed.max(axis=0) - posed.min(axis=0)
        assert height > 7.0 and height > width and height > depth  # still upright mid-stride


def test_the_shared_model_loads_with_a_stand_in_for_its_missing_texture():
    from engine.assets.image import load_image
    from engine.assets.loader import load_model

    folder = require_testdata() / "collada"
    stand_in = load_image(folder / "diffuse.png")
    model = load_model(folder / "model.dae", missing_texture=stand_in)
    assert model.parts[0].material.texture is stand_in
    assert model.skeleton is not None and model.animations


def test_a_node_transform_that_is_not_finite_is_refused(tmp_path):
    geometry = dae_geometry("tri", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0, 1, 2])
    node = '<node id="Far"><scale>1e20 1 1</scale><node id="Farther"><scale>1e20 1 1</scale>'
    node += '<instance_geometry url="#tri"/></node></node>'
    path = write_dae(tmp_path, dae_document(node, geometries=geometry))
    with pytest.raises(AssetError, match="node 'Farther': its transform is not finite"):
        load_collada(path)


def test_lights_and_cameras_the_engine_does_not_draw_never_stop_a_load(tmp_path, caplog):
    """assimp's cube_tristrips.dae has a <light> with no technique_common, which pycollada
    refuses; Blender and assimp open it. The engine draws no COLLADA lights or cameras, so
    they are left out with one warning, strict or not."""
    import logging

    geometry = dae_geometry("tri", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0, 1, 2])
    nodes = (
        '<node id="Thing"><instance_geometry url="#tri"/></node>'
        '<node id="Lamp"><instance_light url="#lamp"/></node>'
        '<node id="Eye"><instance_camera url="#eye"/></node>'
    )
    text = dae_document(
        nodes,
        geometries=geometry,
        lights='<light id="lamp"><extra/></light>',
        cameras='<camera id="eye"><optics/></camera>',
    )
    path = write_dae(tmp_path, text)
    with caplog.at_level(logging.WARNING, logger="engine.assets"):
        model = load_collada(path)
    assert len(model.parts) == 1 and model.parts[0].mesh.triangle_count == 1
    (warning,) = [r.getMessage() for r in caplog.records]
    assert "lights" in warning and "cameras" in warning and "left out" in warning
    assert len(load_collada(path, strict=True).parts) == 1


def test_a_colour_that_is_not_a_number_is_refused_by_material(tmp_path):
    """Found by the semantic fuzz profile: a NaN diffuse colour loaded into the material."""
    Image.new("RGB", (4, 2)).save(tmp_path / "skin.png")
    text = dae_textured(tmp_path, "skin.png").read_text()
    broken = text.replace('<color sid="diffuse">', '<color sid="diffuse">nan ', 1)
    assert broken != text
    path = write_dae(tmp_path, broken, "nan.dae")
    with pytest.raises(AssetError, match="not a finite number"):
        load_collada(path)
