"""Colour grading by the hour: a small table of looks through the day, blended between its
hours, so the frame turns warm at dawn and dusk and cool and muted at night the way the
sky and light do (engine.sky.cycle). Pure numpy; the post stage's colour pass applies it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.sky.cycle import HOURS_PER_DAY


@dataclass(frozen=True, slots=True)
class Grade:
    """A multiply on the linear colour (``tint``), then ``saturation`` about the luma and
    ``contrast`` about mid grey of the displayed colour (1: unchanged)."""

    tint: tuple[float, float, float] = (1.0, 1.0, 1.0)
    saturation: float = 1.0
    contrast: float = 1.0


# (hour, tint, saturation, contrast), by hour; the day wraps from the last row to the first.
GRADES: tuple[tuple[float, tuple[float, float, float], float, float], ...] = (
    (0.0, (0.96, 0.98, 1.10), 0.85, 1.0),  # night: moonlit blue, muted
    (4.5, (0.96, 0.97, 1.06), 0.88, 1.0),  # before dawn
    (6.0, (1.05, 0.99, 0.93), 1.03, 1.02),  # sunrise: warm
    (9.0, (1.02, 1.00, 0.97), 1.05, 1.03),
    (12.0, (1.00, 1.00, 1.00), 1.06, 1.04),  # noon: as lit, a little richer
    (16.0, (1.03, 1.00, 0.95), 1.06, 1.03),
    (18.0, (1.06, 0.98, 0.90), 1.02, 1.03),  # sunset: golden, not more orange
    (20.0, (0.98, 0.96, 1.06), 0.9, 1.0),  # dusk: the blue hour
)
_HOURS = np.array([row[0] for row in GRADES])
_VALUES = np.array([(*row[1], row[2], row[3]) for row in GRADES])


def grade_at(hours: float) -> Grade:
    """The table's look at ``hours`` (any number: folded into the day), blended linearly
    between the rows either side."""
    hour = float(hours) % HOURS_PER_DAY
    wrapped = np.append(_HOURS, _HOURS[0] + HOURS_PER_DAY)
    values = np.vstack([_VALUES, _VALUES[:1]])
    i = int(np.searchsorted(wrapped, hour, side="right")) - 1
    t = (hour - wrapped[i]) / (wrapped[i + 1] - wrapped[i])
    v = values[i] * (1.0 - t) + values[i + 1] * t
    return Grade((float(v[0]), float(v[1]), float(v[2])), float(v[3]), float(v[4]))
