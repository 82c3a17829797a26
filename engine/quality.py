"""QualitySettings: the one resource holding every knob that trades looks for speed.

Systems and the App read it each frame (``world.try_resource(QualitySettings)``, the
defaults when there is none), so a game, a benchmark or a test changes a knob by writing
the resource, never by assigning a module constant. Shadows and water keep resources of
their own (``ShadowSettings``, ``WaterSettings``): each is read by one system that owns
several knobs of one feature; this one holds what cuts across the frame. The README's
quality table lists them all with what each costs.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Literal, get_args

AUTO = "auto"
RenderScale = float | Literal["auto"]
TextureFilter = Literal["auto", "trilinear", "mip_nearest"]
Upscale = Literal["sharpen", "bilinear"]
MIN_RENDER_SCALE = 0.5
MAX_RENDER_SCALE = 1.0
MIN_FIXED_SCALE = 0.125  # the least a fixed render_scale may be


@dataclass(slots=True)
class QualitySettings:
    """What the frame costs, and how it looks.

    ``render_scale``: the 3D stages render at this fraction of the output size on each axis
    and one upscale pass brings them to it (the GUI is drawn after, at output size);
    ``"auto"`` holds ``frame_budget_ms`` by moving the scale within
    [``min_render_scale``, 1] on a CPU rasteriser, and is 1.0 on a GPU. ``upscale``:
    ``"sharpen"`` (bilinear with contrast-adaptive sharpening by ``sharpness``, 0-1) or
    ``"bilinear"``.

    Level of detail (metres from the eye, beyond an instance's bounds): past
    ``lod_distance`` an instance draws its part's stand-in, past ``impostor_distance`` a
    baked billboard; within ``lod_fade_fraction`` of either edge it is drawn at both
    levels, dithered. Where more instances are in view than ``full_detail_budget`` and
    ``stand_in_budget``, both distances come nearer for that frame.

    ``texture_filter``: ``"auto"`` is one mip level a tap on a CPU rasteriser and
    trilinear on a GPU. ``ground_sharpness``: the mip bias of the terrain's layers
    (negative is sharper). ``water_reflections``: the mirrored view of the water.
    ``weather_particles``: the most rain drops (or snow flakes) alive round the camera.

    ``sway``: vegetation whose material sways bends in the world's ``Wind`` (off: still,
    the plain shaders); ``sway_shadows``: its shadows sway too, which redraws the shadow
    cascades holding swaying casters every frame instead of when something moved
    (``"auto"``: on a GPU; off on a CPU rasteriser, where the redraws measured 10 to 40 ms
    a frame at 1280x720 and still shadows under swaying trees are hard to tell);
    ``sway_distance``: batches whose nearest instance is farther (metres) draw still, where a
    lean of a few centimetres is under a pixel (inf: all; impostors, four vertices each,
    always sway).

    ``grass_density``: blades a square metre, near the camera, on terrains with a Grass
    (0: none); ``grass_distance``: metres they reach, thinning out from a quarter of it.
    The defaults suit a CPU rasteriser; a GPU takes 150 and 40 (over 200,000 blades).

    The post stage (engine.render.passes.post), each off by default so the frame is today's
    and costs nothing: ``tone_mapping`` (a filmic curve after ``exposure``), ``bloom``
    (what is brighter than ``bloom_threshold`` glows, by ``bloom_strength``),
    ``color_grading`` (a tint, saturation and contrast by the hour of the TimeOfDay),
    ``contrast`` (1: unchanged) and ``blur`` (a radius in render-scale pixels, 0: off).
    """

    render_scale: RenderScale = AUTO
    frame_budget_ms: float = 1000.0 / 30.0
    min_render_scale: float = MIN_RENDER_SCALE
    upscale: Upscale = "sharpen"
    sharpness: float = 0.5
    lod_distance: float = 45.0
    impostor_distance: float = 90.0
    lod_fade_fraction: float = 1.0 / 6.0
    full_detail_budget: int = 800
    stand_in_budget: int = 2400
    texture_filter: TextureFilter = AUTO
    ground_sharpness: float = -0.75
    water_reflections: bool = True
    weather_particles: int = 2500
    sway: bool = True
    sway_shadows: bool | Literal["auto"] = AUTO
    sway_distance: float = 60.0
    grass_density: float = 4.0
    grass_distance: float = 30.0
    tone_mapping: bool = False
    exposure: float = 1.0
    bloom: bool = False
    bloom_strength: float = 1.0
    bloom_threshold: float = 0.75
    color_grading: bool = False
    contrast: float = 1.0
    blur: float = 0.0

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Raise ValueError naming the knob that is out of range."""
        scale = self.render_scale
        if scale != AUTO and not (
            isinstance(scale, int | float) and MIN_FIXED_SCALE <= scale <= MAX_RENDER_SCALE
        ):
            raise ValueError(f"render_scale must be 'auto' or in [0.125, 1], got {scale!r}")
        if not MIN_FIXED_SCALE <= self.min_render_scale <= MAX_RENDER_SCALE:
            raise ValueError(f"min_render_scale must be in [0.125, 1], got {self.min_render_scale}")
        if not self.frame_budget_ms > 0:
            raise ValueError(f"frame_budget_ms must be positive, got {self.frame_budget_ms}")
        _one_of("upscale", self.upscale, Upscale)
        if not 0.0 <= self.sharpness <= 1.0:
            raise ValueError(f"sharpness must be in [0, 1], got {self.sharpness}")
        _one_of("texture_filter", self.texture_filter, TextureFilter)
        for name in ("lod_distance", "impostor_distance"):
            if math.isnan(getattr(self, name)) or getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0 (inf: never), got {getattr(self, name)}")
        for name in ("grass_density", "grass_distance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be a finite number >= 0, got {value}")
        if math.isnan(self.sway_distance) or self.sway_distance < 0:
            raise ValueError(f"sway_distance must be >= 0 (inf: all), got {self.sway_distance}")
        if self.sway_shadows not in (True, False, AUTO):
            raise ValueError(f"sway_shadows must be True, False or 'auto': {self.sway_shadows!r}")
        if not 0.0 <= self.lod_fade_fraction < 1.0:
            raise ValueError(f"lod_fade_fraction must be in [0, 1), got {self.lod_fade_fraction}")
        if not self.weather_particles >= 0:
            raise ValueError(f"weather_particles must be >= 0, got {self.weather_particles}")
        self._validate_post()

    def _validate_post(self) -> None:
        for name, low, high in _POST_RANGES:
            value = getattr(self, name)
            if not (isinstance(value, int | float) and low <= value <= high):
                raise ValueError(f"{name} must be a number in [{low}, {high}], got {value!r}")
        for name in ("tone_mapping", "bloom", "color_grading"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")


# The post stage's numeric knobs and their ranges (bools are switched apart).
_POST_RANGES = (
    ("exposure", 0.05, 16.0),
    ("bloom_strength", 0.0, 4.0),
    ("bloom_threshold", 0.0, 1.0),
    ("contrast", 0.25, 4.0),
    ("blur", 0.0, 64.0),
)


@dataclass(frozen=True, slots=True)
class FrameQuality:
    """What the Renderer is told of the settings for one frame (it never reads the world):
    the 3D stages at ``scale`` of the output size, brought to it sharpened (by
    ``sharpness``) or plain bilinear, and the texture filter."""

    scale: float = 1.0
    sharpen: bool = True
    sharpness: float = 0.5
    texture_filter: TextureFilter = AUTO

    @classmethod
    def of(cls, settings: QualitySettings, scale: float) -> FrameQuality:
        sharpen = settings.upscale == "sharpen"
        return cls(scale, sharpen, settings.sharpness, settings.texture_filter)


NATIVE = FrameQuality()


RENDER_SCALE_ENV = "NATURA_RENDER_SCALE"


def default_quality() -> QualitySettings:
    """The settings an App makes when its world has none: the defaults, with the render
    scale from ``$NATURA_RENDER_SCALE`` where it is set (the test suite pins 1 that way)."""
    text = os.environ.get(RENDER_SCALE_ENV)
    if not text:
        return QualitySettings()
    try:
        return QualitySettings(render_scale=parse_render_scale(text))
    except ValueError as exc:
        raise ValueError(f"${RENDER_SCALE_ENV}: {exc}") from None


def parse_render_scale(text: str) -> RenderScale:
    """A command line's ``--render-scale``: ``auto`` or a number in [0.125, 1]."""
    if text.strip().lower() == AUTO:
        return AUTO
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"--render-scale takes 'auto' or a number, got {text!r}") from None
    QualitySettings(render_scale=value)  # the range check, with its message
    return value


def _one_of(name: str, value: object, choices: object) -> None:
    """Refuse ``value`` unless it is one of the Literal type ``choices``' values."""
    allowed = get_args(choices)
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
