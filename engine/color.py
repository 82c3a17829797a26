"""Colour encodings, defined once: the shaders' 2.2 gamma and the exact sRGB curve.

Scene colours (materials, fog, tints) are sRGB as a user picks them; lighting is done in
linear light. The shaders decode and encode with a plain 2.2 power (``shaders/color.glsl``),
so CPU code that must match them uses the gamma pair here; texture data uses the exact
piecewise curve, as the GPU's sRGB samplers do.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

GAMMA = 2.2  # as color.glsl's srgb_to_linear and encode_output
SRGB_EXPONENT = 2.4  # the exact curve's, beyond its linear toe


def gamma_decode(color) -> np.ndarray:
    """sRGB values (any shape) to linear light, as the shaders decode: a 2.2 power."""
    return np.power(np.clip(np.asarray(color, dtype=np.float64), 0.0, None), GAMMA)


def gamma_encode(color) -> np.ndarray:
    """Linear light to sRGB values, as the shaders' encode_output does."""
    return np.power(np.clip(np.asarray(color, dtype=np.float64), 0.0, None), 1.0 / GAMMA)


def srgb_to_linear(color: Iterable[float]) -> tuple[float, ...]:
    """One colour's :func:`gamma_decode` as a tuple (a 4th value, alpha, stays as it is).

    Plain floats, not numpy: done once per draw, where numpy's call overhead is more than the
    arithmetic; a pow per channel per pixel in the shader would cost a CPU rasteriser more.
    """
    values = [float(c) for c in color]
    rgb = [max(c, 0.0) ** GAMMA for c in values[:3]]
    return (*rgb, *values[3:])


def srgb_decode(values: np.ndarray) -> np.ndarray:
    """sRGB-encoded [0, 1] values to linear light (the exact curve the sampler uses)."""
    return np.where(values <= 0.04045, values / 12.92, ((values + 0.055) / 1.055) ** SRGB_EXPONENT)


def srgb_encode(values: np.ndarray) -> np.ndarray:
    """Linear light in [0, 1] to sRGB-encoded values (the exact curve)."""
    return np.where(
        values <= 0.0031308, values * 12.92, 1.055 * values ** (1.0 / SRGB_EXPONENT) - 0.055
    )
