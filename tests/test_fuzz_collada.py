"""Fuzzing the COLLADA loader: a skinned, animated three-joint chain and a textured
two-material model (the documents tests/test_collada.py builds), their XML mutated
structurally (elements and attributes dropped, repeated or given odd values) and as text.
Each case loads into a valid model or is an AssetError (see tests/fuzzing.py)."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from engine.assets.collada import load_collada
from tests.documents import dae_chain, dae_textured
from tests.fuzz_checks import check_model, check_model_in_use
from tests.fuzzing import FUZZ, mutated_bytes, mutated_xml, outcome, semantic_text


def _seeds(tmp_path_factory) -> tuple[Path, dict[str, str]]:
    folder = tmp_path_factory.getbasetemp() / "fuzz-dae"
    if not folder.is_dir():
        folder.mkdir()
        Image.new("RGB", (4, 2), (10, 20, 30)).save(folder / "skin.png")
    seeds = {
        "chain": dae_chain(folder).read_text(),
        "textured": dae_textured(folder, "skin.png").read_text(),
    }
    return folder, seeds


def test_the_seeds_load(tmp_path_factory) -> None:
    folder, seeds = _seeds(tmp_path_factory)
    for name, text in seeds.items():
        (folder / f"{name}.dae").write_text(text)
        check_model(load_collada(folder / f"{name}.dae", strict=True))


def _case(tmp_path_factory, data: st.DataObject, mutate, check=check_model) -> None:
    """One of the seeds after ``mutate(seed_text)`` (a strategy), loaded and checked."""
    folder, seeds = _seeds(tmp_path_factory)
    seed = seeds[data.draw(st.sampled_from(sorted(seeds)))]
    path = folder / "case.dae"
    path.write_bytes(data.draw(mutate(seed)))
    outcome(lambda: load_collada(path), check)


@FUZZ
@given(data=st.data())
def test_mutated_collada_xml(tmp_path_factory, data: st.DataObject) -> None:
    _case(tmp_path_factory, data, mutated_xml)


@FUZZ
@given(data=st.data())
def test_mutated_collada_bytes(tmp_path_factory, data: st.DataObject) -> None:
    _case(tmp_path_factory, data, lambda seed: mutated_bytes(seed.encode()))


@FUZZ
@given(data=st.data())
def test_semantic_values_in_collada(tmp_path_factory, data: st.DataObject) -> None:
    """Counts, strides, offsets and values set to 0, 1, -1, huge or NaN, the model used."""
    _case(tmp_path_factory, data, semantic_text, check_model_in_use)
