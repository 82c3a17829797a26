"""Mipmap chains built on the CPU and uploaded level by level.

glGenerateMipmap on Mesa's llvmpipe compiles a blit shader the first time each texture
format is used: about 0.1-0.16 s each, most of a warm start's first frame. A box-filtered
chain in numpy costs a few milliseconds, so where the GL library can be called directly
(libOpenGL / libGL, as on Linux), levels are built here; elsewhere build_mipmaps stays.
sRGB images are averaged in linear light, as the GL specification asks of sRGB mipmaps.
"""

from __future__ import annotations

import ctypes
import functools

import moderngl
import numpy as np

_GL_TEXTURE_2D = 0x0DE1
_GL_RGBA = 0x1908
_GL_UNSIGNED_BYTE = 0x1401
_GL_TEXTURE_MAX_LEVEL = 0x813D
_GL_UNPACK_ALIGNMENT = 0x0CF5
_GL_RGBA8 = 0x8058
_LIBRARIES = ("libOpenGL.so.0", "libGL.so.1")
SCRATCH_UNIT = 15  # the last unit GL 3.3 guarantees (16 combined); no pass uses it
_GAMMA = 2.4  # the sRGB curve's exponent, near enough for averaging texels
_DECODE = np.where(
    np.arange(256) / 255.0 <= 0.04045,
    np.arange(256) / 255.0 / 12.92,
    ((np.arange(256) / 255.0 + 0.055) / 1.055) ** _GAMMA,
).astype(np.float32)


def _encode(linear: np.ndarray) -> np.ndarray:
    c = np.clip(linear, 0.0, 1.0)
    srgb = np.where(c <= 0.0031308, c * 12.92, 1.055 * np.power(c, 1.0 / _GAMMA) - 0.055)
    return np.round(srgb * 255.0).astype(np.uint8)


def _halve(a: np.ndarray) -> np.ndarray:
    """One box-filtered level: 2x2 means (a side of 1 stays 1; an odd last row or column is
    dropped, as GL's floor(size / 2) levels do)."""
    h, w = a.shape[:2]
    if h > 1:
        a = (a[0 : h - 1 : 2] + a[1:h:2]) * 0.5
    if w > 1:
        a = (a[:, 0 : w - 1 : 2] + a[:, 1:w:2]) * 0.5
    return a


def mip_chain(pixels: np.ndarray, srgb: bool) -> list[np.ndarray]:
    """Levels 1..n (down to 1x1) of an (H, W, 4) uint8 image; alpha is averaged linearly."""
    rgba = pixels.astype(np.float32) / 255.0
    if srgb:
        rgba[..., :3] = _DECODE[pixels[..., :3]]
    levels = []
    while rgba.shape[0] > 1 or rgba.shape[1] > 1:
        rgba = _halve(rgba)
        level = np.empty(rgba.shape, dtype=np.uint8)
        level[..., :3] = _encode(rgba[..., :3]) if srgb else np.round(rgba[..., :3] * 255.0)
        level[..., 3] = np.round(rgba[..., 3] * 255.0)
        levels.append(np.ascontiguousarray(level))
    return levels


@functools.cache
def _gl() -> ctypes.CDLL | None:
    """The process's GL entry points, or None where they cannot be called directly."""
    for name in _LIBRARIES:
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            continue
        lib.glTexImage2D.argtypes = [
            ctypes.c_uint,
            ctypes.c_int,
            ctypes.c_int,
            ctypes.c_int,
            ctypes.c_int,
            ctypes.c_int,
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_void_p,
        ]
        lib.glTexParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
        lib.glPixelStorei.argtypes = [ctypes.c_uint, ctypes.c_int]
        return lib
    return None


def upload_mipmaps(texture: moderngl.Texture, pixels: np.ndarray, internal: int | None) -> None:
    """Give ``texture`` (level 0 already holding ``pixels``) its full chain of levels."""
    gl = _gl()
    if gl is None:
        texture.build_mipmaps()
        return
    # Uploads happen mid-pass (textures load on first use): bind on a unit no pass samples,
    # so the textures a pass has already bound stay where they are.
    texture.use(SCRATCH_UNIT)
    gl.glPixelStorei(_GL_UNPACK_ALIGNMENT, 1)
    fmt = internal or _GL_RGBA8
    levels = mip_chain(pixels, srgb=internal is not None)
    for number, level in enumerate(levels, start=1):
        h, w = level.shape[:2]
        gl.glTexImage2D(
            _GL_TEXTURE_2D, number, fmt, w, h, 0, _GL_RGBA, _GL_UNSIGNED_BYTE, level.ctypes.data
        )
    gl.glTexParameteri(_GL_TEXTURE_2D, _GL_TEXTURE_MAX_LEVEL, len(levels))
