"""What a loaded asset must be, whatever file it came from: the validators the fuzz tests run
on every result a mutated file loads into. A loader that lets through an index out of range,
a NaN or an array of the wrong shape fails here rather than deep inside a render pass."""

from __future__ import annotations

import numpy as np

from engine.assets.cubemap import CubeMapData
from engine.assets.font import Font
from engine.assets.mesh import ImageData, Material, MeshData, Model


def _finite(array: np.ndarray, what: str) -> None:
    assert np.isfinite(array).all(), f"{what} holds NaN or infinity"


def _rows(array: np.ndarray, count: int, width: int, what: str) -> None:
    assert array.shape == (count, width), f"{what} is {array.shape}, expected ({count}, {width})"


def check_image(image: ImageData) -> None:
    pixels = image.pixels
    assert isinstance(pixels, np.ndarray) and pixels.dtype == np.uint8
    assert pixels.ndim == 3 and pixels.shape[2] == 4, f"image is {pixels.shape}"
    assert pixels.shape[0] >= 1 and pixels.shape[1] >= 1
    assert isinstance(image.source, str)


def check_mesh(mesh: MeshData) -> None:
    n = len(mesh.positions)
    _rows(mesh.positions, n, 3, "positions")
    _rows(mesh.normals, n, 3, "normals")
    _rows(mesh.uvs, n, 2, "uvs")
    for name, array in (("positions", mesh.positions), ("normals", mesh.normals)):
        _finite(array, name)
    _finite(mesh.uvs, "uvs")
    assert mesh.indices.ndim == 1 and len(mesh.indices) % 3 == 0
    if len(mesh.indices):
        assert int(mesh.indices.max()) < n, "an index is out of range"
    if mesh.joints is not None or mesh.weights is not None:
        assert mesh.joints is not None and mesh.weights is not None
        _rows(mesh.joints, n, 4, "joints")
        _rows(mesh.weights, n, 4, "weights")
        _finite(mesh.weights, "weights")
    if mesh.tangents is not None:
        _rows(mesh.tangents, n, 4, "tangents")
        _finite(mesh.tangents, "tangents")


def check_material(material: Material) -> None:
    _finite(np.asarray(material.base_color, np.float64), "base_color")
    assert len(material.base_color) == 4
    assert np.isfinite([material.shine_damper, material.reflectivity]).all()
    for image in (material.texture, material.normal_map, material.specular_map):
        if image is not None:
            check_image(image)


def check_model(model: Model) -> None:
    """Every part's mesh, material and matrix, and the skeleton and clips it indexes."""
    assert isinstance(model, Model)
    for part in model.parts:
        check_mesh(part.mesh)
        if part.lod_mesh is not None:
            check_mesh(part.lod_mesh)
        check_material(part.material)
        assert part.matrix.shape == (4, 4)
        _finite(part.matrix, "a part's matrix")
    skeleton = model.skeleton
    if skeleton is None:
        assert not model.animations, "clips without a skeleton to move"
        return
    count = len(skeleton.names)
    for name, array, width in (
        ("translations", skeleton.translations, 3),
        ("rotations", skeleton.rotations, 4),
        ("scales", skeleton.scales, 3),
    ):
        _rows(array, count, width, name)
        _finite(array, name)
    assert ((skeleton.parents >= -1) & (skeleton.parents < np.arange(count))).all()
    palette = len(skeleton.joint_nodes)
    assert ((skeleton.joint_nodes >= 0) & (skeleton.joint_nodes < count)).all()
    _finite(skeleton.inverse_binds, "inverse binds")
    for part in model.parts:
        if part.mesh.joints is not None and len(part.mesh.joints):
            assert int(part.mesh.joints.max()) < palette, "a joint is out of the palette"
    for clip in model.animations:
        assert np.isfinite(clip.duration) and clip.duration >= 0
        for channel in clip.channels:
            assert 0 <= channel.node < count
            _finite(channel.track.times, "key times")
            _finite(channel.track.values, "key values")


def check_model_in_use(model: Model) -> None:
    """A loaded model must also be usable: its bounds (what the viewer frames and culling
    reads) finite, and each clip's poses at its ends."""
    from engine.animation.posing import pose_at

    check_model(model)
    centre, radius = model.bounds()
    assert np.isfinite(centre).all() and np.isfinite(radius)
    for index, clip in enumerate(model.animations):
        for time in (0.0, clip.duration):
            world, palette = pose_at(model.skeleton, model.animations, index, time)
            assert world.shape[1:] == (4, 4) and palette.shape[1:] == (4, 4)


def check_font_in_use(font: Font) -> None:
    """A loaded font must also lay out and show: text at a few sizes, and the viewer's
    scene (the size=0 font loaded fine and then divided by zero there)."""
    from engine.font_viewer import build_font_scene
    from engine.gui.text_layout import layout_text
    from engine.testing import make_world

    check_font(font)
    for size in (12.0, 48.0):
        rects, _, _, bounds = layout_text(font, "AB BA\nAB", size, max_width=40.0)
        assert np.isfinite(rects).all() and np.isfinite([bounds.width, bounds.height]).all()

    class Viewer:
        world = make_world()

    build_font_scene(Viewer, font, "AB")


def check_font(font: Font) -> None:
    assert isinstance(font, Font)
    for page in font.pages:
        check_image(page)
    for glyph in font.glyphs.values():
        assert 0 <= glyph.page < len(font.pages)
        page = font.pages[glyph.page]
        assert glyph.x + glyph.width <= page.width and glyph.y + glyph.height <= page.height
        assert min(glyph.x, glyph.y, glyph.width, glyph.height) >= 0
    assert np.isfinite(font.distance_range) and font.distance_range >= 0


def check_heights(heights: np.ndarray, low: float, high: float) -> None:
    assert heights.dtype == np.float32 and heights.ndim == 2
    assert heights.shape[0] == heights.shape[1] >= 2
    _finite(heights, "heights")
    assert heights.min() >= low - 1e-4 and heights.max() <= high + 1e-4


def check_cubemap(cube: CubeMapData) -> None:
    assert len(cube.faces) == 6
    for face in cube.faces:
        check_image(face)
        assert face.width == face.height == cube.size
