"""Cube maps on the CPU: loading six images, generated faces that meet without seams, caching."""

import numpy as np
import pytest
from PIL import Image

from engine.assets.cubemap import FACE_ALIASES, FACE_NAMES, CubeMapData, load_cubemap
from engine.assets.mesh import ImageData
from engine.errors import AssetError
from engine.sky import generate
from engine.sky.generate import (
    direction_to_texel,
    face_directions,
    face_vector,
    generate_sky_maps,
    sky_cubemaps,
)

SEAM_SIZE = 32


def _write_faces(folder, names, size=4, odd=None):
    folder.mkdir(exist_ok=True)
    for i, name in enumerate(names):
        shape = odd[1] if odd and odd[0] == name else (size, size)
        Image.new("RGB", shape, (i * 40, 10, 200)).save(folder / f"{name}.png")


# loading


def test_loads_six_named_faces_in_gl_order(tmp_path):
    _write_faces(tmp_path / "sky", FACE_NAMES)
    cube = load_cubemap(tmp_path / "sky")
    assert cube.size == 4
    assert [int(f.pixels[0, 0, 0]) for f in cube.faces] == [0, 40, 80, 120, 160, 200]
    assert cube.faces[2].source.endswith("top.png")


def test_accepts_px_nx_names_and_jpegs(tmp_path):
    folder = tmp_path / "sky"
    _write_faces(folder, FACE_ALIASES)
    (folder / "pz.png").unlink()
    Image.new("RGB", (4, 4)).save(folder / "pz.jpg")
    assert load_cubemap(folder).faces[4].source.endswith("pz.jpg")


def test_missing_face_is_named(tmp_path):
    folder = tmp_path / "sky"
    _write_faces(folder, [n for n in FACE_NAMES if n != "top"])
    with pytest.raises(AssetError, match="face 'top' not found") as info:
        load_cubemap(folder)
    assert info.value.path == str(folder)


def test_faces_of_different_sizes_are_refused_naming_the_file(tmp_path):
    folder = tmp_path / "sky"
    _write_faces(folder, FACE_NAMES, size=8, odd=("back", (16, 16)))
    with pytest.raises(AssetError, match=r"'back' is 16x16 but 'right' .* is 8x8") as info:
        load_cubemap(folder)
    assert info.value.path.endswith("back.png")


def test_non_square_ambiguous_and_missing_folder_are_refused(tmp_path):
    folder = tmp_path / "sky"
    _write_faces(folder, FACE_NAMES, odd=("right", (8, 4)))
    with pytest.raises(AssetError, match="not square"):
        load_cubemap(folder)
    _write_faces(folder, FACE_NAMES)
    Image.new("RGB", (4, 4)).save(folder / "px.png")
    with pytest.raises(AssetError, match=r"'right' is ambiguous: px\.png, right\.png"):
        load_cubemap(folder)
    with pytest.raises(AssetError, match="folder not found"):
        load_cubemap(tmp_path / "nowhere")
    with pytest.raises(AssetError, match="needs 6 faces"):
        CubeMapData((ImageData(np.zeros((2, 2, 4), np.uint8)),))


# face geometry and seams


def test_every_texel_direction_maps_back_to_its_own_texel():
    size = 16
    dirs = face_directions(size)
    face, row, col = direction_to_texel(dirs, size)
    expect_face, expect_row, expect_col = np.indices((6, size, size))
    assert np.array_equal(face, expect_face)
    assert np.array_equal(row, expect_row)
    assert np.array_equal(col, expect_col)
    right = face_directions(2)[0].reshape(-1, 3)
    assert (right[:, 0] > 0.8).all() and np.allclose(right[:, 1:].mean(axis=0), 0.0)


def _edge_pairs(size: int):
    """(this texel, the texel across the edge) index arrays for every edge of every face.

    The neighbour is found by continuing the face's plane half a texel past its edge and
    asking which texel that direction lands on, so no adjacency table is assumed.
    """
    centres = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    beyond = 1.0 + 1.0 / size
    index, first, last = np.arange(size), np.zeros(size, int), np.full(size, size - 1)
    sources, targets = [], []
    for face in range(6):
        for sc, tc, row, col in (
            (centres, -beyond, first, index),  # top row
            (centres, beyond, last, index),  # bottom row
            (-beyond, centres, index, first),  # left column
            (beyond, centres, index, last),  # right column
        ):
            sc, tc = np.broadcast_arrays(sc, tc)
            other = direction_to_texel(face_vector(face, sc, tc), size)
            assert (other[0] != face).all(), f"face {face} stepped onto itself"
            sources.append((np.full(size, face), row, col))
            targets.append(other)
    merge = lambda parts: tuple(np.concatenate(p) for p in zip(*parts, strict=True))  # noqa: E731
    return merge(sources), merge(targets)


@pytest.fixture(scope="module")
def sky_maps():
    return generate_sky_maps(SEAM_SIZE, seed=5)


def look_maps():
    """128-texel faces: stars are smaller than a texel of the tiny seam-test maps."""
    return generate_sky_maps(128, seed=5)


def _seam_and_interior(pixels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Colour differences across face edges, and between neighbours inside the faces."""
    src, dst = _edge_pairs(pixels.shape[1])
    across = np.abs(pixels[src] - pixels[dst])
    inside = np.abs(np.diff(pixels, axis=2)).reshape(-1, 3)
    return across, inside


def test_generated_faces_meet_without_seams(sky_maps):
    for cube in sky_maps:
        across, inside = _seam_and_interior(cube.to_array()[..., :3].astype(float))
        # Across an edge the colour changes no more than between neighbours inside a face.
        assert across.mean() <= inside.mean() * 1.5 + 1.0, cube.source
        assert np.percentile(across, 90) <= np.percentile(inside, 90) * 1.5 + 2, cube.source


def test_the_seam_check_catches_faces_that_do_not_match(sky_maps):
    pixels = sky_maps[2].to_array()[..., :3].astype(float)
    pixels[0] = pixels[0][::-1]  # the right face upside down
    across, inside = _seam_and_interior(pixels)
    assert across.mean() > inside.mean() * 1.5 + 1.0


def test_generated_maps_look_like_their_times():
    night, dawn, day, dusk = (m.to_array()[..., :3].astype(float) for m in look_maps())
    top = 2  # the +Y face
    assert day[top].mean(axis=(0, 1))[2] > day[top].mean(axis=(0, 1))[0] + 40  # blue
    assert night[top].mean() < 50  # dark
    assert (night[top].max(axis=2) > 120).sum() >= 5  # with stars
    assert (day[top].min(axis=2) > 200).any()  # white clouds
    side = 0  # +X, the rows just above the horizon
    mid = night.shape[1] // 2
    for warm in (dawn, dusk):
        rgb = warm[side, mid - 4 : mid].mean(axis=(0, 1))
        assert rgb[0] > rgb[2] + 30


def test_generation_is_deterministic_and_seeded():
    a, b = generate_sky_maps(8, seed=1), generate_sky_maps(8, seed=1)
    c = generate_sky_maps(8, seed=2)
    assert np.array_equal(a[2].to_array(), b[2].to_array())
    assert not np.array_equal(a[2].to_array(), c[2].to_array())
    with pytest.raises(ValueError, match="at least 4"):
        generate_sky_maps(2)


# the disk cache


def test_sky_maps_are_read_back_from_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("NATURA_CACHE_DIR", str(tmp_path))
    first = sky_cubemaps(8, seed=4)
    assert len(list(tmp_path.glob("sky-8-4-*.arrays"))) == 1
    calls = []
    monkeypatch.setattr(generate, "generate_sky_maps", lambda *a: calls.append(a) or first)
    again = sky_cubemaps(8, seed=4)
    assert not calls  # read back, not regenerated
    for old, new in zip(first, again, strict=True):
        assert np.array_equal(old.to_array(), new.to_array())
    sky_cubemaps(8, seed=5)
    assert calls == [(8, 5)]  # another seed is another entry
