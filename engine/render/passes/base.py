"""What a render pass is: it owns its target and GL state, and reads only its section of
the queue and what earlier passes of the frame left in ``renderer.outputs``."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import moderngl

    from engine.frame.queue import RenderQueue
    from engine.render.renderer import Renderer


class RenderPass:
    """Draws one thing. It sets the GL state it needs and leaves none that the next relies on."""

    name = "pass"
    # Off, the Renderer skips the pass wherever it would run (main view and reflections):
    # a debug and benchmark switch (``python -m engine.bench pass``), not a quality setting.
    enabled = True

    def begin_frame(self, renderer: Renderer) -> None:
        """Before any pass draws: put in ``renderer.outputs`` what earlier passes of this
        frame need from this one's last frame (the water surface's occlusion results)."""

    def draw(self, renderer: Renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        raise NotImplementedError

    def release(self) -> None:
        """Free the GPU objects the pass owns (the Renderer calls this when it is released)."""
