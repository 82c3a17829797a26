"""Off-screen render targets with a colour texture and a depth attachment, and the sizes
and scissor boxes of targets a fraction of another's size."""

from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np
from PIL import Image

from engine.atomic import write_atomically


class RenderTarget:
    """A framebuffer of ``size`` with an RGBA8 colour texture and a 24-bit depth texture."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], samples: int = 0) -> None:
        self.size = size
        self.color = ctx.texture(size, 4, samples=samples)
        self.depth = ctx.depth_texture(size, samples=samples)
        if not samples:  # sampled as numbers (the water's refraction copy), never compared
            self.depth.compare_func = ""
            self.depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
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


class TextureTarget:
    """A framebuffer drawing into a colour texture (linear or nearest filtered, clamped),
    with a depth texture to sample or a depth renderbuffer."""

    def __init__(
        self, ctx: moderngl.Context, size: tuple[int, int], depth_texture: bool, nearest=False
    ):
        self.size = size
        self.color = ctx.texture(size, 4)
        self.color.filter = (moderngl.NEAREST,) * 2 if nearest else (moderngl.LINEAR,) * 2
        self.color.repeat_x = self.color.repeat_y = False
        if depth_texture:
            self.depth = ctx.depth_texture(size)
            self.depth.compare_func = ""
            self.depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self.depth.repeat_x = self.depth.repeat_y = False
        else:
            self.depth = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)

    def release(self) -> None:
        self.fbo.release()
        self.color.release()
        self.depth.release()


def resized(
    ctx: moderngl.Context,
    current: TextureTarget | None,
    size: tuple[int, int],
    depth_texture: bool,
    nearest: bool = False,
) -> TextureTarget:
    """``current`` if it has ``size``, else a new target of that size (``current`` released)."""
    if current is not None and current.size == size:
        return current
    if current is not None:
        current.release()
    return TextureTarget(ctx, size, depth_texture, nearest)


def target_size(target: moderngl.Framebuffer) -> tuple[int, int]:
    """Pixels the frame covers: the viewport (a window's default framebuffer keeps its
    creation size in ``size``, while the viewport follows resizes)."""
    _, _, width, height = target.viewport
    return max(int(width), 1), max(int(height), 1)


def scaled(size: tuple[int, int], scale: float) -> tuple[int, int]:
    return max(round(size[0] * scale), 1), max(round(size[1] * scale), 1)


def scissor_box(rect: tuple[float, float, float, float], size: tuple[int, int]):
    """Whole pixels (x, y, width, height) covering an NDC rectangle on a ``size`` target."""
    x0, y0, x1, y1 = rect
    left, bottom = int(np.floor((x0 + 1) * 0.5 * size[0])), int(np.floor((y0 + 1) * 0.5 * size[1]))
    right, top = int(np.ceil((x1 + 1) * 0.5 * size[0])), int(np.ceil((y1 + 1) * 0.5 * size[1]))
    left, bottom = max(left, 0), max(bottom, 0)
    right, top = min(right, size[0]), min(top, size[1])
    return left, bottom, max(right - left, 1), max(top - bottom, 1)


def can_copy_depth(target: moderngl.Framebuffer) -> bool:
    """Whether a blit can copy ``target``'s depth into a depth texture of our own.

    A blit needs matching depth formats. Framebuffers made here have 24-bit depth like
    ours; a window's default framebuffer has whatever the driver chose (32 bits under
    Xvfb), and core profile offers no way to ask, so a window draws the refraction instead.
    """
    return target.depth_attachment is not None


def read_pixels(fbo: moderngl.Framebuffer) -> np.ndarray:
    """The framebuffer's colour as an (H, W, 3) uint8 array, top row first."""
    width, height = fbo.size
    data = fbo.read(components=3, alignment=1)
    return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3)[::-1].copy()


PNG_COMPRESSION = 1  # screenshots: ten times faster to write than the default, a little larger


def save_png(pixels: np.ndarray, path: str | Path) -> None:
    """Write ``pixels`` as a PNG, atomically (engine.atomic): never a half-written file."""
    image = Image.fromarray(pixels)
    write_atomically(path, lambda out: image.save(out, "PNG", compress_level=PNG_COMPRESSION))
