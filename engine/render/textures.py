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


def upload_image(
    ctx: moderngl.Context, image: ImageData, mipmaps: bool = True, anisotropy: float = 1.0
) -> moderngl.Texture:
    """RGBA8 texture; rows flipped so that UV v=0 is the bottom of the image, as GL expects."""
    pixels = np.ascontiguousarray(image.pixels[::-1])
    texture = ctx.texture((image.width, image.height), 4, pixels.tobytes())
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

    def get(self, image: ImageData | None) -> moderngl.Texture:
        if image is None:
            return self.white
        entry = self._textures.get(id(image))
        if entry is None or entry[0] is not image:
            entry = (image, upload_image(self.ctx, image, anisotropy=self.anisotropy))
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
