"""The hiker read back from the asset cache is the hiker built from scratch."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.assets.cache import cache_dir
from engine.assets.mesh import MeshData
from game import character
from game.character import store

FIELDS = ("positions", "normals", "uvs", "indices", "joints", "weights")


@pytest.fixture
def fresh_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    return tmp_path


def _same_mesh(a: MeshData, b: MeshData) -> None:
    assert a.name == b.name and a.has_uvs == b.has_uvs and a.tangents is b.tangents is None
    for name in FIELDS:
        got, want = getattr(a, name), getattr(b, name)
        assert got.dtype == want.dtype and np.array_equal(got, want), name


def _same_model(a, b) -> None:
    _same_mesh(a.parts[0].mesh, b.parts[0].mesh)
    _same_mesh(a.parts[0].lod_mesh, b.parts[0].lod_mesh)
    assert [c.name for c in a.animations] == [c.name for c in b.animations]
    for clip, other in zip(a.animations, b.animations, strict=True):
        assert clip.duration == other.duration
        for one, two in zip(clip.channels, other.channels, strict=True):
            assert (one.node, one.path, one.track.interpolation, one.track.rotation) == (
                two.node,
                two.path,
                two.track.interpolation,
                two.track.rotation,
            )
            assert np.array_equal(one.track.times, two.track.times)
            assert np.array_equal(one.track.values, two.track.values)


def test_a_warm_start_reads_the_same_hiker_back(fresh_cache):
    built = character.build_character()
    assert list(cache_dir().glob("hiker-*.arrays")), "the first build writes the entry"
    _same_model(character.build_character(), built)


def test_a_broken_entry_is_rebuilt(fresh_cache):
    built = character.build_character()
    (entry,) = cache_dir().glob("hiker-*.arrays")
    entry.write_bytes(b"not an entry")
    _same_model(character.build_character(), built)


def test_the_key_covers_every_module_that_makes_the_hiker():
    folder = Path(character.__file__).parent
    makers = {path.stem for path in folder.glob("*.py")} - {"__init__", "__main__", "store"}
    assert {f".{name}" for name in makers} == set(store._MAKERS)
