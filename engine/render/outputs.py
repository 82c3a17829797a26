"""What passes hand later passes within one frame.

The Renderer makes a fresh FrameOutputs at the start of every frame, so a pass that did not
run this frame (switched off, or nothing to draw) leaves nothing behind for the next: a
later pass finds no entry, never last frame's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    import moderngl

    from engine.frame.queue import ShadowFrame
    from engine.quality import FrameQuality


class ShadowMaps(Protocol):
    """The shadow maps drawn this frame, bound into a receiving program."""

    def bind(self, program: moderngl.Program, frame: ShadowFrame) -> None: ...


@dataclass(slots=True)
class FrameOutputs:
    """``reflections`` and ``refractions`` are by water level index (this frame's
    ``queue.water.levels``); a level missing from them was not drawn. ``water_hidden`` holds
    the height keys whose surface the depth test hid completely in the previous frame."""

    shadows: ShadowMaps | None = None
    water_hidden: set[int] = field(default_factory=set)
    reflections: dict[int, tuple[moderngl.Texture, tuple[float, float, float, float]]] = field(
        default_factory=dict
    )
    refractions: dict[int, tuple[moderngl.Texture, moderngl.Texture]] = field(default_factory=dict)
    # Preview windows' images by id() of the GUI layer that shows each (this frame's).
    previews: dict[int, moderngl.Texture] = field(default_factory=dict)
    # The 3D stages' colour when they drew below the output size or for post effects (the
    # latest effect's, once one drew), and how to bring it up (the post stage's upscale);
    # None when they drew into the output itself.
    scene: moderngl.Texture | None = None
    upscale: FrameQuality | None = None
    # The bloom pass's glow (linear light, below the render scale) for the colour pass.
    bloom: moderngl.Texture | None = None
