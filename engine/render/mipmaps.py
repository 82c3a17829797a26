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

from engine.color import srgb_decode, srgb_encode

_GL_TEXTURE_2D = 0x0DE1
_GL_RGBA = 0x1908
_GL_UNSIGNED_BYTE = 0x1401
_GL_TEXTURE_MAX_LEVEL = 0x813D
_GL_UNPACK_ALIGNMENT = 0x0CF5
_GL_RGBA8 = 0x8058
_LIBRARIES = ("libOpenGL.so.0", "libGL.so.1")
SCRATCH_UNIT = 15  # the last unit GL 3.3 guarantees (16 combined); no pass uses it
# Linear light as 16-bit integers: fine enough that every sRGB step survives the round trip
# (the darkest one is about 20 units), so levels are averaged in integers and encoded by table.
_LINEAR_ONE = 65535


_DECODE = np.round(srgb_decode(np.arange(256) / 255.0) * _LINEAR_ONE).astype(np.uint16)
_ALPHA_SCALE = _LINEAR_ONE // 255  # alpha rides along in the same 16-bit scale, exactly


@functools.cache
def _encode_table() -> np.ndarray:
    """16-bit linear light -> sRGB bytes; built on first use, not at import."""
    linear = np.arange(_LINEAR_ONE + 1) / _LINEAR_ONE
    return np.round(srgb_encode(linear) * 255.0).astype(np.uint8)


def _lookup(table: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``table[values]``; np.take over the flat array is the fastest way numpy has."""
    return np.take(table, values.reshape(-1)).reshape(values.shape)


def _halve(a: np.ndarray) -> np.ndarray:
    """One box-filtered level, rounded, of unsigned integers (summed in 32 bits): 2x2 means
    (a side of 1 stays 1; an odd last row or column is dropped, as GL's floor(size / 2)
    levels do)."""
    h, w = a.shape[:2]
    count = 1
    if h > 1:
        a = np.add(a[0 : h - 1 : 2], a[1:h:2], dtype=np.uint32)
        count *= 2
    if w > 1:
        a = np.add(a[:, 0 : w - 1 : 2], a[:, 1:w:2], dtype=np.uint32)
        count *= 2
    return (a + count // 2) // count


def mip_chain(pixels: np.ndarray, srgb: bool) -> list[np.ndarray]:
    """Levels 1..n (down to 1x1) of an (H, W, 4) uint8 image; alpha is averaged linearly."""
    if srgb:
        texels = _lookup(_DECODE, pixels)
        texels[..., 3] = pixels[..., 3] * np.uint16(_ALPHA_SCALE)
    else:
        texels = pixels
    levels = []
    while texels.shape[0] > 1 or texels.shape[1] > 1:
        texels = _halve(texels)
        if srgb:
            level = _lookup(_encode_table(), texels)
            level[..., 3] = (texels[..., 3] + _ALPHA_SCALE // 2) // _ALPHA_SCALE
        else:
            level = texels.astype(np.uint8)
        levels.append(level)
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


def upload_mipmaps(
    texture: moderngl.Texture,
    pixels: np.ndarray,
    internal: int | None,
    max_levels: int | None = None,
    levels: list[np.ndarray] | None = None,
) -> None:
    """Give ``texture`` (level 0 already holding ``pixels``) its chain of levels: all of
    them, or the first ``max_levels`` past level 0; ``levels`` when they were made before
    (:func:`mip_chain`), else made now."""
    gl = _gl()
    if gl is None:
        texture.build_mipmaps(0, 1000 if max_levels is None else max_levels)
        return
    # Uploads happen mid-pass (textures load on first use): bind on a unit no pass samples,
    # so the textures a pass has already bound stay where they are.
    texture.use(SCRATCH_UNIT)
    gl.glPixelStorei(_GL_UNPACK_ALIGNMENT, 1)
    fmt = internal or _GL_RGBA8
    if levels is None:
        levels = mip_chain(pixels, srgb=internal is not None)
    levels = levels[:max_levels]
    for number, level in enumerate(levels, start=1):
        h, w = level.shape[:2]
        gl.glTexImage2D(
            _GL_TEXTURE_2D, number, fmt, w, h, 0, _GL_RGBA, _GL_UNSIGNED_BYTE, level.ctypes.data
        )
    gl.glTexParameteri(_GL_TEXTURE_2D, _GL_TEXTURE_MAX_LEVEL, len(levels))
