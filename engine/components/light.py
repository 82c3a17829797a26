"""Lights: one sun and any number of point lights (the nearest are used per batch)."""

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
