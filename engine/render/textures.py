"""Textures on the GPU, uploaded once per ImageData with mipmaps and trilinear filtering."""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.mesh import ImageData
from engine.render.context import is_software_renderer
from engine.render.mipmaps import upload_mipmaps

HARDWARE_ANISOTROPY = 8.0


def default_anisotropy(ctx: moderngl.Context) -> float:
    """8x on a GPU; off on a CPU rasteriser, where it measured 3x the main pass's cost."""
    if is_software_renderer(ctx):
        return 1.0
    return min(HARDWARE_ANISOTROPY, ctx.max_anisotropy)


GL_SRGB8_ALPHA8 = 0x8C43
# One mip level a tap, for textures drawn on a CPU rasteriser, where a trilinear tap costs
# about twice as much and noisy natural textures hide the steps between levels.
MIP_NEAREST = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)


def default_filter(ctx: moderngl.Context) -> tuple[int, int] | None:
    """Trilinear (None: as uploaded) on a GPU; MIP_NEAREST on a CPU rasteriser."""
    return MIP_NEAREST if is_software_renderer(ctx) else None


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
        upload_mipmaps(texture, pixels, internal)
        texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        texture.anisotropy = max(1.0, min(anisotropy, ctx.max_anisotropy))
    else:
        texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
    return texture


# A texture nobody asked for in this many frames is released (and re-uploaded if it returns).
IDLE_FRAMES = 120


class TextureCache:
    """One GPU texture per (ImageData, colour space), and a white one for untextured materials.

    Every pass fetches its textures through ``get``, which marks them used; ``end_frame``
    releases those idle for IDLE_FRAMES, so whatever left the scene frees its memory. An
    image given a new ``pixels`` array (a hot reload does that) is uploaded again.
    """

    def __init__(self, ctx: moderngl.Context, anisotropy: float | None = None) -> None:
        self.ctx = ctx
        self.anisotropy = default_anisotropy(ctx) if anisotropy is None else anisotropy
        self.filter = default_filter(ctx)  # what ``get`` filters with unless told otherwise
        self._textures: dict[tuple, tuple[ImageData, np.ndarray, moderngl.Texture]] = {}
        self._last_used: dict[tuple, int] = {}
        self._frame = 0
        white = ImageData(np.full((1, 1, 4), 255, dtype=np.uint8), "<white>")
        self.white = upload_image(ctx, white, mipmaps=False)

    def get(
        self, image: ImageData | None, srgb: bool = True, filter: tuple[int, int] | None = None
    ) -> moderngl.Texture:
        """The GPU copy of ``image`` (white when None); ``srgb=False`` for data maps.

        ``filter`` (min, mag) overrides the cache's ``filter`` (see default_filter); each
        filter is its own copy, as moderngl ties filtering to the texture.
        """
        if image is None:
            return self.white
        filter = self.filter if filter is None else filter
        key = (id(image), srgb, filter)
        entry = self._textures.get(key)
        if entry is None or entry[0] is not image or entry[1] is not image.pixels:
            if entry is not None:
                entry[2].release()
            texture = upload_image(self.ctx, image, anisotropy=self.anisotropy, srgb=srgb)
            if filter is not None:
                texture.filter = filter
            entry = (image, image.pixels, texture)
            self._textures[key] = entry
        self._last_used[key] = self._frame
        return entry[2]

    def end_frame(self, idle_frames: int = IDLE_FRAMES) -> None:
        """Release textures not used in the last ``idle_frames`` frames."""
        self._frame += 1
        stale = [k for k, used in self._last_used.items() if self._frame - used > idle_frames]
        for key in stale:
            self._textures.pop(key)[2].release()
            del self._last_used[key]

    @property
    def count(self) -> int:
        return len(self._textures)

    def release(self) -> None:
        for _, _, texture in self._textures.values():
            texture.release()
        self._textures.clear()
        self._last_used.clear()
        self.white.release()
