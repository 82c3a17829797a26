"""Preview windows: each GUI preview's scene drawn into an image of its own, before the
main view, for the GUI pass to show (``renderer.outputs.previews``)."""

from __future__ import annotations

import moderngl

from engine.frame.queue import RenderQueue
from engine.render.framebuffer import TextureTarget
from engine.render.passes.base import RenderPass


class PreviewPass(RenderPass):
    name = "previews"

    def __init__(self) -> None:
        self._targets: dict[int, TextureTarget] = {}

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        live = set()
        for view in queue.previews:
            live.add(view.key)
            held = self._targets.get(view.key)
            if held is None or held.size != view.size:
                if held is not None:
                    held.release()
                held = self._targets[view.key] = TextureTarget(
                    renderer.ctx, view.size, depth_texture=False
                )
            renderer.draw_scene(view.queue, held.fbo)
            renderer.outputs.previews[id(view.layer)] = held.color
        for key in [k for k in self._targets if k not in live]:
            self._targets.pop(key).release()
        target.use()

    def release(self) -> None:
        for held in self._targets.values():
            held.release()
        self._targets.clear()
