"""The demo's look: the post effects it switches on in its own QualitySettings (the
engine's defaults leave them all off, so a user's scene is drawn as lit).

Bloom makes the fire, the lantern and the sun on the lake glow after dark; grading by the
hour warms dawn and dusk and cools the night. Tone mapping, contrast and blur stay off:
the lit frame is already in the displayed range, and the curve would only darken it.
"""

from __future__ import annotations

from engine.quality import QualitySettings

DEMO_POST: dict[str, object] = {
    "bloom": True,
    "bloom_strength": 1.4,
    "bloom_threshold": 0.7,
    "color_grading": True,
}


def use_demo_look(quality: QualitySettings) -> QualitySettings:
    """Switch the demo's post effects on in ``quality`` (the App's, usually)."""
    for knob, value in DEMO_POST.items():
        setattr(quality, knob, value)
    quality.validate()
    return quality
