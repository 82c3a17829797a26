"""The post stage's targets: colour-only framebuffers, and the ping-pong that takes the 3D
frame through the post effects at the render scale.

Each effect reads the frame's latest colour (``outputs.scene``) and draws into whichever
of two targets does not hold it: the 3D stages' own target (its depth is no longer needed
once the transparent stage is done) and one spare of its size, made only while some effect
is on. The upscale then brings the last of them to the output size.
"""

from __future__ import annotations

import moderngl

from engine.render.framebuffer import RenderTarget
from engine.render.outputs import FrameOutputs

# Frames the post targets are kept after their effect was last on, so switching one on and
# off (a benchmark's alternate frames, a settings menu) does not make a full-size target
# each time (some 12 ms on llvmpipe at 1280x720); past it an effect left off costs nothing.
POST_KEEP_FRAMES = 30


class ColorTarget:
    """A framebuffer drawing into one RGBA8 colour texture, linearly filtered and clamped
    (what the post passes sample between texels)."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int]) -> None:
        self.size = size
        self.color = ctx.texture(size, 4)
        self.color.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.color.repeat_x = self.color.repeat_y = False
        self.fbo = ctx.framebuffer(color_attachments=[self.color])

    def release(self) -> None:
        self.fbo.release()
        self.color.release()


def resized_targets(
    ctx: moderngl.Context, current: list[ColorTarget], sizes: list[tuple[int, int]]
) -> list[ColorTarget]:
    """``current`` where each target has its size, new ones (the old released) where not."""
    kept = []
    for i, size in enumerate(sizes):
        old = current[i] if i < len(current) else None
        if old is not None and old.size == size:
            kept.append(old)
            continue
        if old is not None:
            old.release()
        kept.append(ColorTarget(ctx, size))
    for extra in current[len(sizes) :]:
        extra.release()
    return kept


class PostTargets:
    """The ping-pong between the 3D stages' target and a spare one of its size."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._scene: RenderTarget | None = None
        self._spare: list[ColorTarget] = []

    def begin(self, scene: RenderTarget | None, keep: bool = False) -> None:
        """This frame's 3D target, or None when no post effect draws (the spare goes,
        unless ``keep``: an effect was on a moment ago)."""
        self._scene = scene
        if scene is None and keep:
            return
        sizes = [] if scene is None else [scene.size]
        self._spare = resized_targets(self.ctx, self._spare, sizes)

    def step(self, outputs: FrameOutputs) -> tuple[moderngl.Texture, moderngl.Framebuffer]:
        """The colour an effect reads and the framebuffer it draws into; ``outputs.scene``
        is the drawn colour from then on. RuntimeError outside a frame with post effects."""
        source = outputs.scene
        if self._scene is None or not self._spare or source is None:
            raise RuntimeError("a post effect drew in a frame without post targets")
        spare = self._spare[0]
        if source is spare.color:
            fbo, outputs.scene = self._scene.color_only, self._scene.color
        else:
            fbo, outputs.scene = spare.fbo, spare.color
        source.filter = (moderngl.LINEAR, moderngl.LINEAR)
        source.repeat_x = source.repeat_y = False
        return source, fbo

    def release(self) -> None:
        self.begin(None)
