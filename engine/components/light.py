"""Lights: one sun and any number of point lights (the nearest are used per batch), and the
flicker a firelight's point light takes."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(slots=True)
class DirectionalLight:
    """The sun: ``direction`` is where the light travels (towards the ground)."""

    direction: tuple[float, float, float] = (-0.4, -1.0, -0.3)
    color: tuple[float, float, float] = (1.0, 0.96, 0.88)
    intensity: float = 1.0


@dataclass(slots=True)
class PointLight:
    """A lamp at its entity's position; attenuation is (constant, linear, quadratic)."""

    color: tuple[float, float, float] = (1.0, 0.8, 0.5)
    intensity: float = 1.0
    attenuation: tuple[float, float, float] = (1.0, 0.09, 0.032)


@dataclass(slots=True)
class FlickerLight:
    """How the PointLight beside it flickers around ``intensity`` and ``color``."""

    intensity: float = 2.5
    color: tuple[float, float, float] = (1.0, 0.62, 0.3)
    amount: float = 0.25  # of intensity, either way
    speed: float = 1.0  # scales the flicker's frequencies
    redden: float = 0.15  # of green and blue lost at the deepest dip
    seed: int = 0
    time: float = 0.0  # seconds this flicker has run

    def __post_init__(self) -> None:
        if not 0.0 <= self.amount <= 1.0:
            raise ValueError(f"flicker amount must be within [0, 1], got {self.amount!r}")
        if self.intensity < 0.0 or self.speed < 0.0 or not 0.0 <= self.redden <= 1.0:
            raise ValueError("flicker intensity and speed must be >= 0, redden within [0, 1]")
