"""The campfire's meshes read back from the asset cache are the ones made from scratch."""

from __future__ import annotations

import numpy as np

from engine.assets.cache import cache_dir
from game import campfire


def test_a_warm_start_reads_the_same_campfire_back(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    made = campfire._campfire_meshes(5)
    assert list(cache_dir().glob("campfire-5-*.arrays")), "the first build writes the entry"
    read = campfire._campfire_meshes(5)
    for fresh, cached in zip(campfire._make_meshes(5), read, strict=True):
        assert cached.name == fresh.name
        for name in ("positions", "normals", "uvs", "indices"):
            got, want = getattr(cached, name), getattr(fresh, name)
            assert got.dtype == want.dtype and np.array_equal(got, want), name
    assert [m.name for m in made] == [m.name for m in read]
