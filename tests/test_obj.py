"""OBJ/MTL loading: face formats, grouping, materials, confinement, line-numbered errors, and
leniency (what is missing warns, or with strict=True refuses)."""

from __future__ import annotations

import logging
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.assets.lenient import placeholder_texture
from engine.assets.loader import load_model
from engine.assets.obj import load_obj
from engine.errors import AssetError
from tests.conftest import require_testdata

QUAD = """\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
"""


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _error(path: Path) -> AssetError:
    """The error a strict load gives (lenient ones put up with what is missing)."""
    with pytest.raises(AssetError) as info:
        load_obj(path, strict=True)
    return info.value


def _warnings(caplog: pytest.LogCaptureFixture) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]


def test_full_corners_share_vertices_and_keep_uvs(tmp_path: Path) -> None:
    path = _write(tmp_path, "quad.obj", QUAD + "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
    model = load_obj(path)
    (part,) = model.parts
    mesh = part.mesh
    assert len(mesh.positions) == 4 and mesh.triangle_count == 2
    assert mesh.indices.tolist() == [0, 1, 2, 0, 2, 3]  # first-use order is kept
    assert np.allclose(mesh.uvs, [[0, 0], [1, 0], [1, 1], [0, 1]])  # OBJ v already GL-style
    assert np.allclose(mesh.normals, [0, 0, 1])
    assert part.material.name == "default" and model.source == str(path)


def test_ngon_is_fan_triangulated_and_normals_are_computed(tmp_path: Path) -> None:
    text = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n"
    mesh = load_obj(_write(tmp_path, "pentagon.obj", text)).parts[0].mesh
    assert mesh.indices.tolist() == [0, 1, 2, 0, 2, 3, 0, 3, 4]
    assert np.allclose(mesh.normals, [0, 0, 1], atol=1e-6)
    assert np.all(mesh.uvs == 0)


def test_position_normal_form_without_uvs(tmp_path: Path) -> None:
    text = QUAD + "vn 0 0 -1\nf 1//2 2//2 3//2\n"
    mesh = load_obj(_write(tmp_path, "vn.obj", text)).parts[0].mesh
    assert np.allclose(mesh.normals, [0, 0, -1])  # the file's normal, not a computed +z
    assert np.all(mesh.uvs == 0)


def test_position_uv_form_and_distinct_uvs_split_vertices(tmp_path: Path) -> None:
    text = QUAD + "f 1/1 2/2 3/3\nf 1/4 3/3 4/4\n"
    mesh = load_obj(_write(tmp_path, "vt.obj", text)).parts[0].mesh
    assert len(mesh.positions) == 5  # position 1 appears with two different uvs
    assert np.allclose(mesh.normals, [0, 0, 1], atol=1e-6)


def test_negative_indices_are_relative_to_the_line(tmp_path: Path) -> None:
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 -2 -1\n"
    mesh = load_obj(_write(tmp_path, "neg.obj", text)).parts[0].mesh
    assert mesh.triangle_count == 2
    assert np.allclose(mesh.positions[3:], [[5, 5, 5], [6, 5, 5], [5, 6, 5]])


def test_groups_merge_per_material_and_mtl_values_map(tmp_path: Path) -> None:
    (tmp_path / "tex").mkdir()
    Image.new("RGB", (4, 2), (0, 255, 0)).save(tmp_path / "tex" / "leaf.png")
    _write(
        tmp_path,
        "mats.mtl",
        "newmtl red\nKd 1 0 0\nd 0.5\nNs 32\nKs 0.2 0.4 0.6\n"
        "newmtl leaf\nKd 0.5\nTr 0.25\nmap_Kd -s 1 1 1 tex/leaf.png\n",
    )
    text = (
        "mtllib mats.mtl\n" + QUAD + "o A\nusemtl red\nf 1 2 3\ng B\nusemtl leaf\nf 1 3 4\n"
        "o C\nusemtl red\nf 2 3 4\n"
    )
    parts = load_obj(_write(tmp_path, "mats.obj", text)).parts
    assert [p.material.name for p in parts] == ["red", "leaf"]
    red, leaf = parts
    assert red.mesh.triangle_count == 2 and leaf.mesh.triangle_count == 1
    assert red.material.base_color == (1.0, 0.0, 0.0, 0.5)
    assert red.material.shine_damper == 32.0
    assert red.material.reflectivity == pytest.approx(0.4)
    assert red.material.texture is None
    assert leaf.material.base_color == (0.5, 0.5, 0.5, 0.75)
    assert leaf.material.texture is not None and leaf.material.texture.width == 4


def test_texture_shared_by_two_materials_loads_once(tmp_path: Path) -> None:
    Image.new("RGB", (2, 2)).save(tmp_path / "t.png")
    _write(tmp_path, "m.mtl", "newmtl a\nmap_Kd t.png\nnewmtl b\nmap_Kd t.png\n")
    text = "mtllib m.mtl\n" + QUAD + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n"
    a, b = load_obj(_write(tmp_path, "m.obj", text)).parts
    assert a.material.texture is b.material.texture


def test_strict_refuses_a_missing_mtl_naming_it(tmp_path: Path) -> None:
    error = _error(_write(tmp_path, "m.obj", "mtllib gone.mtl\n" + QUAD + "f 1 2 3\n"))
    assert error.path == str((tmp_path / "gone.mtl").resolve())
    assert "m.obj:1" in str(error)


def test_strict_refuses_a_missing_texture_naming_it(tmp_path: Path) -> None:
    _write(tmp_path, "m.mtl", "newmtl a\nmap_Kd gone.png\n")
    error = _error(_write(tmp_path, "m.obj", "mtllib m.mtl\n" + QUAD + "usemtl a\nf 1 2 3\n"))
    assert error.path == str((tmp_path / "gone.png").resolve())
    assert "m.mtl:2" in str(error)


def test_strict_refuses_an_undefined_material(tmp_path: Path) -> None:
    error = _error(_write(tmp_path, "m.obj", QUAD + "usemtl Default\nf 1 2 3\n"))
    assert "line 10: material 'Default' is not defined by any mtllib" in str(error)


def test_a_missing_mtl_loads_with_the_default_material_and_one_warning(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    path = _write(tmp_path, "m.obj", "mtllib gone.mtl\n" + QUAD + "usemtl Default\nf 1 2 3\n")
    (part,) = load_obj(path).parts
    assert part.material.name == "default" and part.material.texture is None
    (line,) = _warnings(caplog)
    assert line.startswith(f"{path}: ") and "'gone.mtl' not found" in line
    assert "material 'Default' is not defined" in line


def test_a_missing_texture_is_the_placeholder_with_a_warning(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    _write(tmp_path, "m.mtl", "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd gone.png\n")
    path = _write(tmp_path, "m.obj", "mtllib m.mtl\n" + QUAD + "usemtl a\nf 1 2 3\n")
    (part,) = load_model(path).parts
    placeholder = placeholder_texture()
    assert part.material.texture is placeholder
    colours = {tuple(c) for c in placeholder.pixels.reshape(-1, 4).tolist()}
    assert colours == {(255, 0, 255, 255), (0, 0, 0, 255)}  # magenta and black: obvious
    (line,) = _warnings(caplog)
    assert str(path) in line and "gone.png not found" in line and "m.mtl:3" in line


def test_texture_argument_paints_untextured_parts_and_stands_in(tmp_path: Path) -> None:
    Image.new("RGB", (2, 2), (255, 0, 0)).save(tmp_path / "red.png")
    _write(tmp_path, "m.mtl", "newmtl a\nmap_Kd gone.png\nnewmtl b\nKd 0 1 0\n")
    text = "mtllib m.mtl\n" + QUAD + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\nusemtl c\nf 2 3 4\n"
    a, b, c = load_model(_write(tmp_path, "m.obj", text), texture=tmp_path / "red.png").parts
    assert a.material.texture is b.material.texture is c.material.texture
    assert a.material.texture.pixels[0, 0].tolist() == [255, 0, 0, 255]
    assert b.material.base_color[:3] == (0.0, 1.0, 0.0)  # the rest of the material is kept


def test_plain_white_parts_are_a_warning(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    path = _write(tmp_path, "m.obj", QUAD + "f 1 2 3\n")
    load_model(path)
    (line,) = _warnings(caplog)
    assert str(path) in line and "draw plain white" in line and "texture=" in line
    caplog.clear()
    load_model(path, texture=placeholder_texture())
    assert not _warnings(caplog)


@pytest.mark.parametrize("reference", ["../outside.mtl", "/etc/passwd"])
def test_mtllib_outside_the_folder_is_refused(tmp_path: Path, reference: str) -> None:
    _write(tmp_path, "outside.mtl", "newmtl a\n")
    obj = _write(tmp_path / "model", "m.obj", f"mtllib {reference}\n" + QUAD + "f 1 2 3\n")
    assert "refuses file reference" in str(_error(obj))


def test_texture_outside_the_folder_is_refused(tmp_path: Path) -> None:
    Image.new("RGB", (2, 2)).save(tmp_path / "secret.png")
    _write(tmp_path / "model", "m.mtl", "newmtl a\nmap_Kd ../secret.png\n")
    obj = _write(tmp_path / "model", "m.obj", "mtllib m.mtl\n" + QUAD + "usemtl a\nf 1 2 3\n")
    assert "refuses file reference '../secret.png'" in str(_error(obj))


@pytest.mark.parametrize(
    ("body", "line", "problem"),
    [
        ("f 1 2 9\n", 10, "out of range"),
        ("f 1 0 2\n", 10, "index 0"),
        ("f 1 -7 2\n", 10, "out of range"),
        ("f 1 2\n", 10, "needs 3 vertices"),
        ("f 1 2 x\n", 10, "malformed vertex index"),
        ("f 1/9 2 3\n", 10, "uv index 9 out of range"),
        ("f 1//5 2 3\n", 10, "normal index 5"),
        ("f 1/2/3/4 2 3\n", 10, "malformed face vertex"),
        ("v 1 two 3\n", 10, "malformed number"),
        ("v 1 2\n", 10, "expected 3 numbers"),
        ("vn nan 0 1\n", 10, "not finite"),
    ],
)
def test_bad_lines_name_file_and_line(tmp_path: Path, body: str, line: int, problem: str) -> None:
    path = _write(tmp_path, "bad.obj", QUAD + body)
    error = _error(path)
    assert error.path == str(path)
    assert f"line {line}:" in error.problem and problem in error.problem


def test_mtl_errors_name_the_mtl_line(tmp_path: Path) -> None:
    _write(tmp_path, "m.mtl", "# header\nKd 1 1 1\n")
    error = _error(_write(tmp_path, "m.obj", "mtllib m.mtl\n" + QUAD + "f 1 2 3\n"))
    assert error.path == str((tmp_path / "m.mtl").resolve())
    assert "line 2: Kd before any newmtl" in error.problem


def test_file_without_faces_is_empty_with_a_warning_or_strictly_refused(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    for name, text in (("empty.obj", ""), ("points.obj", QUAD)):
        path = _write(tmp_path, name, text)
        assert "holds no triangles" in str(_error(path))
        assert load_obj(path).parts == []
    assert len(_warnings(caplog)) == 2 and "holds no triangles" in _warnings(caplog)[0]


def test_loader_dispatches_and_refuses_unknown(tmp_path: Path) -> None:
    path = _write(tmp_path, "Quad.OBJ", QUAD + "f 1 2 3\n")
    assert load_model(path).triangle_count == 1
    with pytest.raises(AssetError, match=r"unknown model format '\.fbx'"):
        load_model(tmp_path / "x.fbx")
    with pytest.raises(AssetError, match="model file not found"):
        load_model(tmp_path / "missing.obj")


@pytest.mark.parametrize("name", ["fern", "lowPolyTree", "stall", "tree"])
def test_thinmatrix_models_load_sane(name: str) -> None:
    path = require_testdata() / "obj" / "thinmatrix" / f"{name}.obj"
    lines = path.read_text().splitlines()
    faces = sum(1 for line in lines if line.startswith("f "))
    model = load_obj(path)
    (part,) = model.parts
    mesh = part.mesh
    assert mesh.triangle_count == faces  # the files hold triangles only
    assert 3 <= len(mesh.positions) <= 3 * faces
    assert mesh.uvs.min() >= 0.0 and mesh.uvs.max() <= 1.0
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-3)
    assert model.bounds()[1] > 0.1


def test_fern_with_a_material_gets_its_texture(tmp_path: Path) -> None:
    source = require_testdata() / "obj" / "thinmatrix"
    shutil.copy(source / "fern.png", tmp_path / "fern.png")
    _write(tmp_path, "fern.mtl", "newmtl leaf\nmap_Kd fern.png\n")
    text = "mtllib fern.mtl\nusemtl leaf\n" + (source / "fern.obj").read_text()
    model = load_obj(_write(tmp_path, "fern.obj", text))
    texture = model.parts[0].material.texture
    assert texture is not None and texture.width == texture.height
    assert model.parts[0].mesh.triangle_count == 120


def test_a_missing_texture_is_one_warning_that_says_what_to_do(tmp_path, caplog):
    import logging

    from engine.assets.loader import load_model

    (tmp_path / "m.mtl").write_text("newmtl skin\nmap_Kd gone.png\nnewmtl hair\nmap_Kd lost.png\n")
    (tmp_path / "m.obj").write_text(
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
        "usemtl skin\nf 1/1 2/2 3/3\nusemtl hair\nf 1/1 3/3 2/2\n"
    )
    with caplog.at_level(logging.WARNING, logger="engine.assets"):
        load_model(tmp_path / "m.obj")
    warnings = [r.getMessage() for r in caplog.records]
    assert len(warnings) == 1
    assert "gone.png" in warnings[0] and "lost.png" in warnings[0]
    assert warnings[0].count("texture=") == 1 and "--texture" in warnings[0]
