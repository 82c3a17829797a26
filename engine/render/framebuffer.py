"""Off-screen render targets with a colour texture and a depth attachment."""

from __future__ import annotations

import moderngl
import numpy as np
from PIL import Image


class RenderTarget:
    """A framebuffer of ``size`` with an RGBA8 colour texture and a 24-bit depth texture."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], samples: int = 0) -> None:
        self.size = size
        self.color = ctx.texture(size, 4, samples=samples)
        self.depth = ctx.depth_texture(size, samples=samples)
        self.fbo = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)
        # The same colour without depth: a blit source whose depth format cannot clash with
        # the destination's (a window's depth bits are the driver's choice).
        self.color_only = ctx.framebuffer(color_attachments=[self.color])
        self.ctx = ctx

    def release(self) -> None:
        """Unbind before deleting, or the context keeps a dead framebuffer as its current one."""
        if self.ctx.fbo in (self.fbo, self.color_only):
            fallback = self.ctx.screen or self.ctx.detect_framebuffer(0)
            fallback.use()
        self.color_only.release()
        self.fbo.release()
        self.color.release()
        self.depth.release()


def read_pixels(fbo: moderngl.Framebuffer) -> np.ndarray:
    """The framebuffer's colour as an (H, W, 3) uint8 array, top row first."""
    width, height = fbo.size
    data = fbo.read(components=3, alignment=1)
    return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3)[::-1].copy()


PNG_COMPRESSION = 1  # screenshots: ten times faster to write than the default, a little larger


def save_png(pixels: np.ndarray, path: str) -> None:
    Image.fromarray(pixels).save(path, compress_level=PNG_COMPRESSION)
