"""Frame statistics: collected every frame, summarised as medians for --stats and benchmarks."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field

import numpy as np


def _median(values: list[float]) -> float:
    return float(np.median(values)) if values else 0.0


@dataclass(slots=True)
class FrameStats:
    frame_ms: list[float] = field(default_factory=list)
    cpu_ms: list[float] = field(default_factory=list)
    systems_ms: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    passes_ms: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    draw_calls: int = 0
    triangles: int = 0
    culled_batches: int = 0
    errors: list[str] = field(default_factory=list)

    @property
    def frames(self) -> int:
        return len(self.frame_ms)

    def summary(self, size: tuple[int, int]) -> dict:
        """The JSON shape of ``--stats``: medians (and p95 frame time) over the frames run."""
        frame_median = _median(self.frame_ms)
        result = {
            "frames": self.frames,
            "size": list(size),
            "frame_ms": {
                "median": frame_median,
                "p95": float(np.percentile(self.frame_ms, 95)) if self.frame_ms else 0.0,
            },
            "fps": 1000.0 / frame_median if frame_median > 0 else 0.0,
            "cpu_ms": {"median": _median(self.cpu_ms)},
            "draw_calls": self.draw_calls,
            "triangles": self.triangles,
            "culled_batches": self.culled_batches,
            "systems_ms": {name: _median(v) for name, v in self.systems_ms.items()},
            "errors": list(self.errors),
        }
        if self.passes_ms:
            result["passes_ms"] = {name: _median(v) for name, v in self.passes_ms.items()}
        return result
