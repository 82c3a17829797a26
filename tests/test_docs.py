"""``make docs``: the API reference builds from the docstrings with no warning, and lists the
public API."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_the_reference_builds_clean_and_names_every_public_name(tmp_path):
    if importlib.util.find_spec("pdoc") is None:
        pytest.skip("pdoc is not installed (make test installs the dev extra)")
    spec = importlib.util.spec_from_file_location(
        "build_reference", ROOT / "docs" / "build_reference.py"
    )
    builder = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(builder)
    assert builder.build(tmp_path) == []
    import engine

    page = (tmp_path / "engine.html").read_text()
    missing = [name for name in engine.__all__ if f'id="{name}"' not in page]
    assert missing == []
    assert 'id="carve_basin"' in (tmp_path / "engine" / "terrain.html").read_text()  # packages
