"""Bloom: what is brighter than the threshold glows (the fire, the lantern, the sun on
water at night). A bright pass into a half-size target, halved three times more, and
added back up the chain; the colour pass (engine.render.passes.post) adds the result to
the frame in linear light. Every level is a quarter of the one above, so the chain costs
about one full-screen bilinear tap a frame.
"""

from __future__ import annotations

import moderngl

from engine.frame.queue import RenderQueue
from engine.render.fullscreen import FullscreenTriangle
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform
from engine.render.post_targets import POST_KEEP_FRAMES, ColorTarget, resized_targets

LEVELS = 4  # 1/2, 1/4, 1/8 and 1/16 of the render scale: a glow some 30 pixels wide
BRIGHT, HALVE, ADD_UP = 0, 1, 2  # the shader's STEPs
SOURCE_UNIT = 0


def level_sizes(size: tuple[int, int], levels: int = LEVELS) -> list[tuple[int, int]]:
    """Each level's size, halving ``size`` (at least a pixel)."""
    sizes, (w, h) = [], size
    for _ in range(levels):
        w, h = max(w // 2, 1), max(h // 2, 1)
        sizes.append((w, h))
    return sizes


class BloomPass(RenderPass):
    """Leaves the glow in ``renderer.outputs.bloom``, summed over the levels (the colour
    pass divides by ``LEVELS``); draws nothing while ``queue.post.bloom`` is 0."""

    name = "bloom"

    def __init__(self) -> None:
        self._triangle = FullscreenTriangle()
        self._levels: list[ColorTarget] = []
        self._idle = 0  # frames since it last drew: its levels go after POST_KEEP_FRAMES

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        source = renderer.outputs.scene
        if queue.post.bloom <= 0 or source is None:
            self._idle += 1
            if self._idle >= POST_KEEP_FRAMES:
                self._levels = resized_targets(renderer.ctx, self._levels, [])
            return
        self._idle = 0
        ctx = renderer.ctx
        self._levels = resized_targets(
            ctx, self._levels, level_sizes((source.width, source.height))
        )
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        source.filter = (moderngl.LINEAR, moderngl.LINEAR)
        threshold = float(queue.post.bloom_threshold)
        self._step(renderer, BRIGHT, source, self._levels[0], threshold)
        for above, below in zip(self._levels, self._levels[1:], strict=False):
            self._step(renderer, HALVE, above.color, below)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        for below, above in zip(self._levels[:0:-1], self._levels[-2::-1], strict=True):
            self._step(renderer, ADD_UP, below.color, above)
        ctx.disable(moderngl.BLEND)
        ctx.blend_func = moderngl.DEFAULT_BLENDING
        renderer.outputs.bloom = self._levels[0].color

    def _step(self, renderer, step: int, source, into: ColorTarget, threshold: float = 0.0):
        program = renderer.shaders.get("bloom", STEP=step)
        into.fbo.use()
        source.use(SOURCE_UNIT)
        set_uniform(program, "u_source", SOURCE_UNIT)
        set_uniform(program, "u_texel", (1.0 / source.width, 1.0 / source.height))
        set_uniform(program, "u_threshold", threshold)
        self._triangle.draw(renderer.ctx, program)
        renderer.count_draw(1, 3)

    def release(self) -> None:
        for level in self._levels:
            level.release()
        self._levels = []
        self._triangle.release()
