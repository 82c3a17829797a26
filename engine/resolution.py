"""Dynamic resolution: the render scale that holds a frame-time budget.

On a CPU rasteriser the pixels are most of a frame's cost, so the scale is the lever that
holds a frame rate. The controller moves it in steps (SCALE_STEP) within
[``min_render_scale``, 1], one step at a time and no sooner than COOLDOWN frames after the
last, judging by the median of the frames drawn at the current scale. It goes down when
that median is over budget, and up only when the next scale is expected to stay under
RAISE_MARGIN of it: expected from how much slower that scale ran than this one when the
controller last moved between the two (a ratio, so it holds while the scene and the
machine's speed drift), or, never having moved between them, from the pixel count. So it
does not swing between two scales that straddle the budget.
"""

from __future__ import annotations

import math

import numpy as np

from engine.quality import AUTO, MAX_RENDER_SCALE, MIN_FIXED_SCALE, QualitySettings

SCALE_STEP = 0.125
COOLDOWN = 6  # frames measured at a scale before judging it
WINDOW = 12  # frames of the current scale whose median is judged
RAISE_MARGIN = 0.85  # the next scale up must be expected under this share of the budget
WARMUP = 3  # first frames (shader compiles, uploads, bakes) that say nothing of the scale


class DynamicResolution:
    """Feed it each frame's time with :meth:`observe`; :meth:`scale` gives the next one's."""

    def __init__(self, start: float = MAX_RENDER_SCALE) -> None:
        self.current = start
        self._frames: list[float] = []
        # (lower, higher scale) -> frame ms at higher / at lower, measured across a move
        self._ratios: dict[tuple[float, float], float] = {}
        self._left: tuple[float, float] | None = None  # the scale moved from, its median
        self._skip = WARMUP

    def scale(self, settings: QualitySettings, software: bool) -> float:
        """The scale to draw the next frame at: a fixed ``render_scale`` as it is; ``auto``
        1.0 on a GPU and the controller's on a CPU rasteriser."""
        if settings.render_scale != AUTO:  # clamped: a value set after validation holds
            return min(max(float(settings.render_scale), MIN_FIXED_SCALE), MAX_RENDER_SCALE)
        if not software:
            return MAX_RENDER_SCALE
        low = _step_floor(settings.min_render_scale)
        self.current = min(max(self.current, low), MAX_RENDER_SCALE)
        return self.current

    def observe(self, frame_ms: float, settings: QualitySettings, software: bool) -> None:
        """Take the time the last frame took; move the scale when the evidence says so."""
        if settings.render_scale != AUTO or not software or not math.isfinite(frame_ms):
            self._frames.clear()
            return
        if self._skip > 0:
            self._skip -= 1
            return
        self._frames.append(frame_ms)
        del self._frames[:-WINDOW]
        if len(self._frames) < COOLDOWN:
            return
        measured = float(np.median(self._frames))
        if self._left is not None:
            before, before_ms = self._left
            pair = sorted([(before, before_ms), (self.current, measured)])
            self._ratios[(pair[0][0], pair[1][0])] = pair[1][1] / max(pair[0][1], 1e-6)
            self._left = None
        budget = settings.frame_budget_ms
        low = _step_floor(settings.min_render_scale)
        if measured > budget and self.current > low:
            self._move(max(self.current - SCALE_STEP, low), measured)
        elif self.current < MAX_RENDER_SCALE:
            up = min(self.current + SCALE_STEP, MAX_RENDER_SCALE)
            if self.expected(up, measured) < RAISE_MARGIN * budget:
                self._move(up, measured)

    def expected(self, scale: float, measured_here: float) -> float:
        """Frame ms expected at ``scale`` when the current one takes ``measured_here``."""
        low, high = sorted((self.current, scale))
        ratio = self._ratios.get((low, high), (high / low) ** 2)
        return measured_here * (ratio if scale >= self.current else 1.0 / ratio)

    def _move(self, scale: float, measured: float) -> None:
        self._left = (self.current, measured)
        self.current = scale
        self._frames.clear()


def _step_floor(scale: float) -> float:
    """The lowest whole step at or above ``scale``."""
    return min(math.ceil(scale / SCALE_STEP - 1e-9) * SCALE_STEP, MAX_RENDER_SCALE)
