"""Textures on the GPU, uploaded once per ImageData with mipmaps and trilinear filtering."""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.mesh import ImageData

HARDWARE_ANISOTROPY = 8.0
_SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast")


def default_anisotropy(ctx: moderngl.Context) -> float:
    """8x on a GPU; off on a CPU rasteriser, where it measured 3x the main pass's cost."""
    renderer = str(ctx.info.get("GL_RENDERER", "")).lower()
    if any(name in renderer for name in _SOFTWARE_RENDERERS):
        return 1.0
    return min(HARDWARE_ANISOTROPY, ctx.max_anisotropy)


GL_SRGB8_ALPHA8 = 0x8C43


def upload_image(
    ctx: moderngl.Context,
    image: ImageData,
    mipmaps: bool = True,
    anisotropy: float = 1.0,
    srgb: bool = True,
) -> moderngl.Texture:
    """RGBA8 texture; rows flipped so that UV v=0 is the bottom of the image, as GL expects.

    Colour images are sRGB-encoded, so the sampler decodes them to linear light (and filters
    and mipmaps in linear); data maps (normals, DuDv, heights, masks) pass ``srgb=False``.
    """
    pixels = np.ascontiguousarray(image.pixels[::-1])
    internal = GL_SRGB8_ALPHA8 if srgb else None
    texture = ctx.texture(
        (image.width, image.height), 4, pixels.tobytes(), internal_format=internal
    )
    if mipmaps:
        texture.build_mipmaps()
        texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        texture.anisotropy = max(1.0, min(anisotropy, ctx.max_anisotropy))
    else:
        texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
    return texture


class TextureCache:
    """One GPU texture per ImageData object, and a white texture for untextured materials."""

    def __init__(self, ctx: moderngl.Context, anisotropy: float | None = None) -> None:
        self.ctx = ctx
        self.anisotropy = default_anisotropy(ctx) if anisotropy is None else anisotropy
        self._textures: dict[int, tuple[ImageData, moderngl.Texture]] = {}
        white = ImageData(np.full((1, 1, 4), 255, dtype=np.uint8), "<white>")
        self.white = upload_image(ctx, white, mipmaps=False)

    def get(self, image: ImageData | None, srgb: bool = True) -> moderngl.Texture:
        """The GPU copy of ``image`` (white when None); ``srgb=False`` for data maps."""
        if image is None:
            return self.white
        entry = self._textures.get(id(image))
        if entry is None or entry[0] is not image:
            texture = upload_image(self.ctx, image, anisotropy=self.anisotropy, srgb=srgb)
            entry = (image, texture)
            self._textures[id(image)] = entry
        return entry[1]

    def retain(self, used: set[int]) -> None:
        """Release textures whose image id is not in ``used``."""
        for key in [k for k in self._textures if k not in used]:
            self._textures.pop(key)[1].release()

    @property
    def count(self) -> int:
        return len(self._textures)

    def release(self) -> None:
        for _, texture in self._textures.values():
            texture.release()
        self._textures.clear()
        self.white.release()
