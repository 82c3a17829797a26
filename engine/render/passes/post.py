"""The post stage's effects on the 3D frame, at the render scale, before the upscale:
the colour pass (bloom's composite, exposure and tone mapping, grading by the hour,
contrast) and the blur. Each draws only while ``queue.post`` switches it on; with all of
them off the 3D stages draw into the output as they always did, and nothing here runs.
"""

from __future__ import annotations

import moderngl

from engine.frame.queue import RenderQueue
from engine.render.framebuffer import target_size
from engine.render.fullscreen import FullscreenTriangle
from engine.render.passes.base import RenderPass
from engine.render.passes.bloom import LEVELS
from engine.render.passes.common import set_uniform
from engine.render.post_targets import POST_KEEP_FRAMES, ColorTarget, resized_targets

SCENE_UNIT, BLOOM_UNIT = 0, 1


class ColorPass(RenderPass):
    """One full-screen pass for every colour effect that is on (a shader variant each).
    At scale 1 with no blur after it, it draws into the output itself (the upscale then has
    nothing to copy)."""

    name = "color"

    def __init__(self) -> None:
        self._triangle = FullscreenTriangle()

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        post = queue.post
        if not post.colour or renderer.outputs.scene is None:
            return
        bloom = renderer.outputs.bloom if post.bloom > 0 else None
        defines = {
            "BLOOM": bloom is not None,
            "TONE_MAP": post.exposure is not None,
            "GRADE": post.grade is not None,
            "CONTRAST": post.contrast != 1.0,
        }
        defines = {key: 1 for key, on in defines.items() if on}
        if not defines:
            return  # bloom on but its pass switched off (a benchmark): nothing to add
        program = renderer.shaders.get("post_color", **defines)
        ctx = renderer.ctx
        source = renderer.outputs.scene
        if post.blur <= 0 and (source.width, source.height) == target_size(target):
            # The last effect at scale 1: straight into the output, so no copy follows.
            fbo, renderer.outputs.scene = target, None
        else:
            source, fbo = renderer.post.step(renderer.outputs)
        fbo.use()
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        source.use(SCENE_UNIT)
        set_uniform(program, "u_scene", SCENE_UNIT)
        if bloom is not None:
            bloom.use(BLOOM_UNIT)
            set_uniform(program, "u_bloom", BLOOM_UNIT)
            set_uniform(program, "u_bloom_strength", float(post.bloom) / LEVELS)
        if post.exposure is not None:
            set_uniform(program, "u_exposure", float(post.exposure))
        if post.grade is not None:
            set_uniform(program, "u_tint", tuple(float(v) for v in post.grade.tint))
            set_uniform(program, "u_saturation", float(post.grade.saturation))
            set_uniform(program, "u_grade_contrast", float(post.grade.contrast))
        set_uniform(program, "u_contrast", float(post.contrast))
        self._triangle.draw(ctx, program)
        renderer.count_draw(1, 3)

    def release(self) -> None:
        self._triangle.release()


class BlurPass(RenderPass):
    """A gaussian blur of the whole frame by ``queue.post.blur`` render-scale pixels (a
    pause menu's backdrop), at half size: it leaves a half-size frame, which the upscale
    brings to the output size, so it is the stage's last effect."""

    name = "blur"

    def __init__(self) -> None:
        self._triangle = FullscreenTriangle()
        self._targets: list[ColorTarget] = []
        self._idle = 0  # frames since it last drew: its targets go after POST_KEEP_FRAMES

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        source = renderer.outputs.scene
        if queue.post.blur <= 0 or source is None:
            self._idle += 1
            if self._idle >= POST_KEEP_FRAMES:
                self._targets = resized_targets(renderer.ctx, self._targets, [])
            return
        self._idle = 0
        ctx = renderer.ctx
        half = (max(source.width // 2, 1), max(source.height // 2, 1))
        self._targets = resized_targets(ctx, self._targets, [half, half])
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND | moderngl.CULL_FACE)
        source.filter = (moderngl.LINEAR, moderngl.LINEAR)
        first, second = self._targets
        # The 9-tap kernel spans 4 texels either side: stretched to the radius at half size.
        spread = max(float(queue.post.blur) * 0.5 / 4.0, 0.5)
        self._step(renderer, 0, source, first, (0.0, 0.0))
        self._step(renderer, 1, first.color, second, (spread / half[0], 0.0))
        self._step(renderer, 1, second.color, first, (0.0, spread / half[1]))
        renderer.outputs.scene = first.color

    def _step(self, renderer, step: int, source, into: ColorTarget, along) -> None:
        program = renderer.shaders.get("blur", STEP=step)
        into.fbo.use()
        source.use(SCENE_UNIT)
        set_uniform(program, "u_source", SCENE_UNIT)
        set_uniform(program, "u_step", along)
        self._triangle.draw(renderer.ctx, program)
        renderer.count_draw(1, 3)

    def release(self) -> None:
        for t in self._targets:
            t.release()
        self._targets = []
        self._triangle.release()
