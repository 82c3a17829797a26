"""Cube map textures on the GPU: sRGB, linearly filtered, seamless across faces."""

from __future__ import annotations

import moderngl
import numpy as np

from engine.assets.cubemap import CubeMapData
from engine.render.textures import GL_SRGB8_ALPHA8

GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F


def upload_cubemap(ctx: moderngl.Context, cubemap: CubeMapData) -> moderngl.TextureCube:
    """An sRGB cube texture (the sampler decodes to linear); faces uploaded as stored.

    No mipmaps: a skybox is magnified on screen (a 256-texel face spans about a thousand
    pixels at 1280x720), and mipmapped cube lookups cost more on a CPU rasteriser.
    """
    size = cubemap.size
    data = np.ascontiguousarray(cubemap.to_array()).tobytes()
    texture = ctx.texture_cube((size, size), 4, data, internal_format=GL_SRGB8_ALPHA8)
    texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
    return texture


class CubeMapCache:
    """One GPU cube texture per CubeMapData object, uploaded on first use."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._textures: dict[int, tuple[CubeMapData, moderngl.TextureCube]] = {}

    def get(self, cubemap: CubeMapData) -> moderngl.TextureCube:
        entry = self._textures.get(id(cubemap))
        if entry is None or entry[0] is not cubemap:
            if entry is not None:
                entry[1].release()
            entry = (cubemap, upload_cubemap(self.ctx, cubemap))
            self._textures[id(cubemap)] = entry
        return entry[1]

    def retain(self, used: set[int]) -> None:
        """Release the textures of cube maps whose id is not in ``used``."""
        for key in [k for k in self._textures if k not in used]:
            self._textures.pop(key)[1].release()

    @property
    def count(self) -> int:
        return len(self._textures)

    def release(self) -> None:
        self.retain(set())
