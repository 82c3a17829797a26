"""Fuzzing the OBJ and MTL loader: a small textured two-material model, its OBJ and MTL text
mutated (numbers swapped for odd tokens or nudged by one, lines dropped or repeated, bytes
flipped), loaded leniently or strictly. Each case loads into a valid model or is an
AssetError (see tests/fuzzing.py)."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from engine.assets.loader import load_model
from tests.fuzz_checks import check_model, check_model_in_use
from tests.fuzzing import FUZZ, mutated_text, outcome, semantic_text

OBJ = """\
# a quad and a triangle in two materials
mtllib box.mtl
o Thing
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0.5 0.5 1.0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
vn 0 1 0
g front
usemtl painted
s 1
f 1/1/1 2/2/1 3/3/1 4/4/1
usemtl plain
f -5//2 -4//2 -1//2
f 2 3 5
l 1 2
"""
MTL = """\
newmtl painted
Kd 0.8 0.7 0.6
Ks 0.1 0.1 0.1
Ns 20
d 0.9
map_Kd -s 1 1 1 tex.png
newmtl plain
Kd 0.2
Tr 0.1
"""


def _folder(tmp_path_factory) -> Path:
    folder = tmp_path_factory.getbasetemp() / "fuzz-obj"
    if not folder.is_dir():
        folder.mkdir()
        Image.new("RGBA", (4, 4), (10, 200, 30, 255)).save(folder / "tex.png")
    return folder


def test_the_seed_loads(tmp_path_factory) -> None:
    folder = _folder(tmp_path_factory)
    (folder / "seed.obj").write_text(OBJ)
    (folder / "box.mtl").write_text(MTL)
    model = load_model(folder / "seed.obj", strict=True)
    check_model(model)
    assert [p.material.name for p in model.parts] == ["painted", "plain"]
    assert model.parts[0].material.texture is not None


@FUZZ
@given(data=st.data())
def test_mutated_obj_and_mtl(tmp_path_factory, data: st.DataObject) -> None:
    folder = _folder(tmp_path_factory)
    which = data.draw(st.sampled_from(["obj", "mtl", "both"]))
    obj = data.draw(mutated_text(OBJ)) if which != "mtl" else OBJ.encode()
    mtl = data.draw(mutated_text(MTL)) if which != "obj" else MTL.encode()
    strict = data.draw(st.booleans())
    (folder / "case.obj").write_bytes(obj)
    (folder / "box.mtl").write_bytes(mtl)
    outcome(lambda: load_model(folder / "case.obj", strict=strict), check_model)


@FUZZ
@given(data=st.data())
def test_semantic_values_in_obj_and_mtl(tmp_path_factory, data: st.DataObject) -> None:
    """Indices, colours and options set to 0, 1, -1, huge or NaN, and the model used."""
    folder = _folder(tmp_path_factory)
    obj = data.draw(semantic_text(OBJ))
    mtl = data.draw(semantic_text(MTL)) if data.draw(st.booleans()) else MTL.encode()
    (folder / "case.obj").write_bytes(obj)
    (folder / "box.mtl").write_bytes(mtl)
    outcome(lambda: load_model(folder / "case.obj"), check_model_in_use)
