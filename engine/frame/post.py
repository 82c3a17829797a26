"""The frame's post section: which post effects draw and with what numbers, as plain data.

The post passes read only the queue, so the settings (``QualitySettings``) and the hour
the grading follows (the ``TimeOfDay``) travel here, written each frame by
:class:`engine.systems.post.PostSystem`. The default draws nothing: a frame without the
section is today's frame, at no cost.
"""

from __future__ import annotations

from dataclasses import dataclass

from engine.quality import QualitySettings
from engine.sky.grading import Grade, grade_at


@dataclass(frozen=True, slots=True)
class PostSettings:
    """``exposure``: None for no tone mapping; ``bloom``: its strength (0: off);
    ``grade``: None for no grading; ``contrast`` 1 and ``blur`` 0 are off."""

    exposure: float | None = None
    bloom: float = 0.0
    bloom_threshold: float = 0.75
    grade: Grade | None = None
    contrast: float = 1.0
    blur: float = 0.0

    @classmethod
    def of(cls, quality: QualitySettings, hours: float | None) -> PostSettings:
        """What ``quality`` switches on; grading needs an hour (None: a world without a
        TimeOfDay is graded as at noon)."""
        grade = grade_at(12.0 if hours is None else hours) if quality.color_grading else None
        return cls(
            exposure=quality.exposure if quality.tone_mapping else None,
            bloom=quality.bloom_strength if quality.bloom else 0.0,
            bloom_threshold=quality.bloom_threshold,
            grade=grade,
            contrast=quality.contrast,
            blur=quality.blur,
        )

    @property
    def colour(self) -> bool:
        """Whether the colour pass draws (tone mapping, bloom's composite, grading, contrast)."""
        return (
            self.exposure is not None
            or self.bloom > 0
            or self.grade is not None
            or self.contrast != 1.0
        )

    @property
    def active(self) -> bool:
        """Whether any post effect draws: the 3D frame then goes to a target of its own."""
        return self.colour or self.blur > 0
