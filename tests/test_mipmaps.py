"""CPU-built mipmap chains: sizes, linear-light averaging, and a match with GL's own."""

import numpy as np
import pytest

from engine.render.mipmaps import mip_chain


def test_chain_halves_down_to_one_texel():
    levels = mip_chain(np.zeros((64, 16, 4), np.uint8), srgb=False)
    assert [lv.shape[:2] for lv in levels] == [(32, 8), (16, 4), (8, 2), (4, 1), (2, 1), (1, 1)]
    assert all(lv.dtype == np.uint8 for lv in levels)


def test_srgb_texels_are_averaged_in_linear_light():
    checker = np.zeros((2, 2, 4), np.uint8)
    checker[0, 0] = checker[1, 1] = (255, 255, 255, 255)
    checker[0, 1, 3] = checker[1, 0, 3] = 255
    (srgb,) = mip_chain(checker, srgb=True)
    (data,) = mip_chain(checker, srgb=False)
    assert srgb[0, 0, 0] == pytest.approx(188, abs=1)  # half of white in linear light, encoded
    assert data[0, 0, 0] == pytest.approx(128, abs=1)  # data maps average as numbers
    assert srgb[0, 0, 3] == 255


VERT = (
    "#version 330 core\nin vec2 p;\nout vec2 uv;\n"
    "void main() { uv = p * 0.5 + 0.5; gl_Position = vec4(p, 0, 1); }\n"
)
FRAG = (
    "#version 330 core\nuniform sampler2D t;\nuniform float lod;\nin vec2 uv;\nout vec4 c;\n"
    "void main() { c = textureLod(t, uv, lod); }\n"
)


def _level(ctx, texture, level: int) -> np.ndarray:
    """A mip level as the sampler sees it (moderngl cannot read levels it did not build)."""
    import moderngl

    from engine.render.framebuffer import RenderTarget

    size = max(64 >> level, 1)
    program = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], np.float32).tobytes())
    vao = ctx.vertex_array(program, [(quad, "2f", "p")])
    target = RenderTarget(ctx, (size, size))
    target.fbo.use()
    texture.filter = (moderngl.NEAREST_MIPMAP_NEAREST, moderngl.NEAREST)
    texture.use(0)
    program["lod"].value = float(level)
    vao.render(moderngl.TRIANGLE_STRIP)
    pixels = np.frombuffer(target.fbo.read(components=4), np.uint8).astype(int)
    for obj in (target, vao, quad, program):
        obj.release()
    return pixels


@pytest.mark.gl
def test_uploaded_levels_match_what_gl_would_build(ctx):
    from engine.render.mipmaps import upload_mipmaps

    rng = np.random.default_rng(3)
    pixels = rng.integers(0, 256, (64, 64, 4), dtype=np.uint8)
    ours = ctx.texture((64, 64), 4, pixels.tobytes(), internal_format=0x8C43)
    upload_mipmaps(ours, pixels, 0x8C43)
    theirs = ctx.texture((64, 64), 4, pixels.tobytes(), internal_format=0x8C43)
    theirs.build_mipmaps()
    for level in (1, 3, 6):
        difference = np.abs(_level(ctx, ours, level) - _level(ctx, theirs, level))
        assert difference.max() <= 3, level
    ours.release()
    theirs.release()
