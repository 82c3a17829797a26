"""Procedural textures: RGBA8 of the asked size, deterministic, seamless when tiled, varied
rather than flat, roughly the right colour, and quick enough to build at start-up."""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets import textures
from engine.assets.mesh import ImageData

GENERATORS = {
    "grass": textures.grass_texture,
    "dirt": textures.dirt_texture,
    "rock": textures.rock_texture,
    "bark": textures.bark_texture,
    "leaves": textures.leaves_texture,
    "wood": textures.wood_texture,
}


@pytest.fixture(scope="module")
def images() -> dict[str, ImageData]:
    return {name: make(256, 0) for name, make in GENERATORS.items()}


def _rgb(image: ImageData) -> np.ndarray:
    return image.pixels[..., :3].astype(np.float64)


@pytest.mark.parametrize("name", GENERATORS)
def test_texture_is_opaque_rgba8_of_the_asked_size(name, images):
    img = images[name]
    assert img.pixels.shape == (256, 256, 4) and img.pixels.dtype == np.uint8
    assert np.all(img.pixels[..., 3] == 255)
    assert GENERATORS[name](64, 0).pixels.shape == (64, 64, 4)


@pytest.mark.parametrize("name", GENERATORS)
def test_texture_is_deterministic_per_seed(name, images):
    np.testing.assert_array_equal(GENERATORS[name](256, 0).pixels, images[name].pixels)
    other = GENERATORS[name](256, 1).pixels
    assert np.abs(other.astype(int) - images[name].pixels).mean() > 2.0


@pytest.mark.parametrize("name", GENERATORS)
def test_texture_is_not_a_flat_colour(name, images):
    rgb = _rgb(images[name])
    luminance = rgb @ [0.299, 0.587, 0.114]
    assert luminance.std() > 6.0
    # Variation at several scales: both between 16 px blocks and within them.
    blocks = luminance.reshape(16, 16, 16, 16).mean(axis=(1, 3))
    assert blocks.std() > 2.0
    assert np.abs(np.diff(luminance, axis=1)).mean() > 1.0


def _seam_score(rgb: np.ndarray, axis: int) -> float:
    """Colour step across the wrapped edge relative to the 99th percentile of inner steps.

    Lines are first smoothed along the edge, so pixel-scale speckle does not hide a seam in
    the broader pattern. A tiling image scores below 1; a cut one above.
    """
    along = 1 - axis
    smooth = sum(np.roll(rgb, k, axis=along) for k in range(-4, 5)) / 9.0
    steps = np.abs(np.diff(smooth, axis=axis)).mean(axis=(along, 2))
    seam = np.abs(np.take(smooth, 0, axis=axis) - np.take(smooth, -1, axis=axis)).mean()
    return float(seam / np.percentile(steps, 99))


@pytest.mark.parametrize("name", GENERATORS)
@pytest.mark.parametrize("axis", [0, 1])
def test_texture_tiles_without_a_visible_seam(name, axis, images):
    assert _seam_score(_rgb(images[name]), axis) < 1.0


@pytest.mark.parametrize("name", GENERATORS)
@pytest.mark.parametrize("axis", [0, 1])
def test_seam_check_would_catch_a_non_tiling_image(name, axis, images):
    rgb = _rgb(images[name])
    kept = np.r_[128:256, 0:100]  # cut a strip out, so the wrapped edge no longer matches
    assert _seam_score(np.take(rgb, kept, axis=axis), axis) > 1.0


def test_textures_have_their_natural_hues(images):
    means = {name: _rgb(img).mean(axis=(0, 1)) for name, img in images.items()}
    for name in ("grass", "leaves"):
        r, g, b = means[name]
        assert g > r > b, name
    for name in ("dirt", "bark", "wood"):
        r, g, b = means[name]
        assert r > g > b, name
    rock = means["rock"]
    assert rock.max() - rock.min() < 0.1 * rock.mean(), "rock should be near grey"
    assert means["leaves"].mean() < means["grass"].mean() + 10  # foliage is no brighter


def test_checker_texture_has_exact_cells_and_colours():
    a, b = (255, 0, 0, 255), (0, 0, 255)
    img = textures.checker_texture(64, 4, a, b)
    assert img.pixels.shape == (64, 64, 4)
    np.testing.assert_array_equal(img.pixels[0, 0], a)
    np.testing.assert_array_equal(img.pixels[0, 16], (0, 0, 255, 255))
    np.testing.assert_array_equal(img.pixels[16, 16], a)
    np.testing.assert_array_equal(img.pixels[15, 15], a)
    colours = np.unique(img.pixels.reshape(-1, 4), axis=0)
    assert len(colours) == 2
    assert np.count_nonzero(np.all(img.pixels == a, axis=-1)) == 64 * 64 // 2
