"""Frame statistics: collected every frame, summarised as medians for --stats and benchmarks.

Each timing keeps only its last HISTORY values, in a ring allocated once: a game running for
hours must not grow by a float a frame per system (lists did, about 0.5 KiB a frame).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

import numpy as np

# Values kept per timing: a minute at 60 fps, more than any benchmark measures in one go.
HISTORY = 3600


class Series:
    """The last ``capacity`` values of one timing, oldest first, in a preallocated numpy
    ring, so its memory is fixed from the first value on. It reads like the list it
    replaced (``len``, iteration, indexing, ``np.median``); ``total`` counts every value
    ever appended, and :meth:`since` gives those appended after an earlier ``total``."""

    __slots__ = ("_values", "total")

    def __init__(self, values: Iterable[float] = (), capacity: int = HISTORY) -> None:
        if capacity < 1:
            raise ValueError(f"a series keeps at least one value, got capacity {capacity}")
        self._values = np.zeros(capacity, dtype=np.float64)
        self.total = 0
        self.extend(values)

    def append(self, value: float) -> None:
        self._values[self.total % len(self._values)] = value
        self.total += 1

    def extend(self, values: Iterable[float]) -> None:
        for value in values:
            self.append(value)

    def __len__(self) -> int:
        return min(self.total, len(self._values))

    def array(self) -> np.ndarray:
        """The kept values, oldest first (a copy)."""
        capacity = len(self._values)
        if self.total <= capacity:
            return self._values[: self.total].copy()
        start = self.total % capacity
        return np.concatenate([self._values[start:], self._values[:start]])

    def since(self, total: int) -> list[float]:
        """The values appended after ``total`` had been reached (as many as are kept)."""
        count = min(max(self.total - total, 0), len(self))
        return self.array()[len(self) - count :].tolist()

    def __iter__(self) -> Iterator[float]:
        return iter(self.array().tolist())

    def __getitem__(self, index: int | slice) -> float | list[float]:
        values = self.array()[index]
        return values.tolist() if isinstance(index, slice) else float(values)

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        values = self.array()
        return values if dtype is None else values.astype(dtype)

    def __repr__(self) -> str:
        return f"Series({self.array().tolist()!r}, total={self.total})"


def _median(values: Series) -> float:
    return float(np.median(np.asarray(values, dtype=np.float64))) if len(values) else 0.0


@dataclass(slots=True)
class FrameStats:
    frame_ms: Series = field(default_factory=Series)
    cpu_ms: Series = field(default_factory=Series)
    render_scale: Series = field(default_factory=Series)  # of each frame's 3D stages
    systems_ms: dict[str, Series] = field(default_factory=lambda: defaultdict(Series))
    passes_ms: dict[str, Series] = field(default_factory=lambda: defaultdict(Series))
    draw_calls: int = 0
    triangles: int = 0
    vertices: int = 0
    culled_batches: int = 0
    grass_blades: int = 0  # blades drawn in the last frame
    errors: list[str] = field(default_factory=list)

    @property
    def frames(self) -> int:
        """Frames run (the medians cover the last HISTORY of them)."""
        return self.frame_ms.total

    def summary(self, size: tuple[int, int]) -> dict:
        """The JSON shape of ``--stats``: medians (and p95 frame time) over the last HISTORY
        frames run."""
        frame_median = _median(self.frame_ms)
        result = {
            "frames": self.frames,
            "size": list(size),
            "frame_ms": {
                "median": frame_median,
                "p95": float(np.percentile(np.asarray(self.frame_ms), 95)) if self.frames else 0.0,
            },
            "fps": 1000.0 / frame_median if frame_median > 0 else 0.0,
            "cpu_ms": {"median": _median(self.cpu_ms)},
            "render_scale": {
                "median": _median(self.render_scale),
                "last": self.render_scale[-1] if len(self.render_scale) else 1.0,
            },
            "draw_calls": self.draw_calls,
            "triangles": self.triangles,
            "vertices": self.vertices,
            "culled_batches": self.culled_batches,
            "grass_blades": self.grass_blades,
            "systems_ms": {name: _median(v) for name, v in self.systems_ms.items()},
            "errors": list(self.errors),
        }
        if self.passes_ms:
            result["passes_ms"] = {name: _median(v) for name, v in self.passes_ms.items()}
        return result
