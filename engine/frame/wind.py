"""The frame's wind section: the field's uniforms, as plain data the passes write.

Written by the view system from the world's ``Wind`` resource and ``Clock``; ``None`` in the
queue when there is no wind (no resource, a calm one, or sway turned off in the quality
settings), so every pass draws its still variant and pays nothing for it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True, slots=True)
class WindFrame:
    """What ``shaders/wind.glsl`` reads (see ``engine.wind.Wind.uniforms``) and whether the
    shadow casters sway too (``shadows``: their cascades are redrawn each frame; ``"auto"``:
    on a GPU, not on a CPU rasteriser, which the render side knows)."""

    uniforms: tuple[tuple[str, tuple[float, ...]], ...]
    shadows: bool | Literal["auto"] = "auto"
    distance: float = math.inf  # batches wholly farther than this draw still
