import logging

import numpy as np

from engine.assets import cache
from engine.assets.cache import cache_path, cached_arrays
from engine.assets.mesh import MeshData


def _builder(calls, value=1.0):
    def build():
        calls.append(value)
        return {"a": np.full((2, 2), value, np.float32)}

    return build


def test_round_trip_recovery_and_pruning(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    calls = []
    first = cached_arrays("thing", (1,), _builder(calls))
    again = cached_arrays("thing", (1,), _builder(calls))
    assert calls == [1.0] and np.array_equal(first["a"], again["a"])
    assert not list(tmp_path.glob("*.tmp"))
    cache_path("thing", (1,)).write_bytes(b"not an entry")
    cached_arrays("thing", (1,), _builder(calls))
    assert calls == [1.0, 1.0]  # a broken entry is rebuilt
    cached_arrays("thing", (2,), _builder(calls, 2.0))
    assert len(list(tmp_path.glob("thing-*.arrays"))) == 1  # the older entry is pruned


def test_entries_that_fail_validation_are_rebuilt(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    calls = []
    cached_arrays("v", (), _builder(calls))
    cached_arrays("v", (), _builder(calls), valid=lambda arrays: arrays["a"].shape == (3, 3))
    assert len(calls) == 2


def test_key_follows_parameters_and_generator_source(tmp_path, monkeypatch):
    assert cache_path("n", (1,)) != cache_path("n", (2,))
    assert cache_path("n", (1,)) != cache_path("n", (1,), sources=(cache,))
    module = tmp_path / "gen.py"
    module.write_text("A = 1\n")
    fake = type("M", (), {"__file__": str(module), "__name__": "gen"})
    before = cache_path("n", (1,), sources=(fake,))
    module.write_text("A = 2\n")
    assert cache_path("n", (1,), sources=(fake,)) != before


def test_an_unwritable_cache_only_logs(tmp_path, monkeypatch, caplog):
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("NATURA_CACHE_DIR", str(blocker / "sub"))
    with caplog.at_level(logging.WARNING):
        arrays = cached_arrays("x", (), _builder([]))
    assert arrays["a"].shape == (2, 2)
    assert "cannot write the asset cache" in caplog.text


def test_disabled_cache_always_builds(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    calls = []
    cached_arrays("d", (), _builder(calls), enabled=False)
    cached_arrays("d", (), _builder(calls), enabled=False)
    assert len(calls) == 2 and not list(tmp_path.iterdir())


def test_entries_keep_every_dtype_and_shape_and_stay_writable(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    made = {
        "scalar": np.array(3.5),
        "empty": np.zeros((0, 4), np.uint16),
        "text": np.array(["ash", "log"]),
        "flags": np.array([True, False, True]),
        "strided": np.arange(24, dtype=np.int64).reshape(4, 6)[:, ::2],
        "big_endian": np.arange(5, dtype=">f8"),
    }
    cached_arrays("kinds", (), lambda: made)
    back = cached_arrays("kinds", (), lambda: {})
    assert back.keys() == made.keys()
    for name, array in made.items():
        assert back[name].dtype == array.dtype and np.array_equal(back[name], array), name
    back["strided"][0, 0] = 99  # np.load gave writable arrays; so does the cache


def test_a_truncated_entry_is_rebuilt(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    calls = []
    cached_arrays("cut", (), _builder(calls))
    entry = cache_path("cut", ())
    entry.write_bytes(entry.read_bytes()[:-60])  # into the last array's bytes
    assert cached_arrays("cut", (), _builder(calls))["a"].shape == (2, 2)
    assert calls == [1.0, 1.0]


def test_entries_of_the_former_npz_format_are_pruned(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    (tmp_path / "old-0123abcd.npz").write_bytes(b"")
    (tmp_path / "old-extra-0123abcd.npz").write_bytes(b"")  # another name's entry stays
    cached_arrays("old", (), _builder([]))
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix == ".npz") == [
        "old-extra-0123abcd.npz"
    ]


def test_an_entry_naming_an_object_dtype_is_rebuilt(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    calls = []
    cached_arrays("obj", (), _builder(calls))
    entry = cache_path("obj", ())
    entry.write_bytes(entry.read_bytes().replace(b'"<f4"', b'"|O" '))
    assert cached_arrays("obj", (), _builder(calls))["a"].dtype == np.float32
    assert calls == [1.0, 1.0]


def test_a_mesh_goes_through_a_cache_entry_unchanged_with_or_without_its_skin(
    tmp_path, monkeypatch
):
    from engine.assets.cache import mesh_arrays, mesh_from_arrays
    from engine.assets.shapes import box

    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    plain = box(1.0, 2.0, 3.0)
    n = len(plain.positions)
    joints = np.tile(np.array([0, 1, 0, 0], np.uint16), (n, 1))
    weights = np.tile(np.array([0.25, 0.75, 0, 0], np.float32), (n, 1))
    skinned = MeshData(
        plain.positions, plain.normals, plain.uvs, plain.indices, "arm", joints, weights
    )
    entry = cached_arrays(
        "mesh-round-trip", 1, lambda: mesh_arrays(plain, "a") | mesh_arrays(skinned, "b")
    )
    entry = cached_arrays("mesh-round-trip", 1, lambda: {})  # read back from disk
    for prefix, mesh in (("a", plain), ("b", skinned)):
        back = mesh_from_arrays(entry, prefix)
        assert back.name == mesh.name
        for field in ("positions", "normals", "uvs", "indices", "joints", "weights"):
            want, got = getattr(mesh, field), getattr(back, field)
            assert (want is None and got is None) or np.array_equal(want, got), field
