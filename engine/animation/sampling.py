"""Key-frame sampling as glTF 2.0 animation samplers define it (STEP, LINEAR, CUBICSPLINE).

The unit of work is ``sample_batch``: many tracks that share one key-time array (every channel
of a glTF clip usually reads the same input accessor) sampled at many times in one numpy pass,
so posing J joints of N characters is one searchsorted and a few gathers, not J*N Python calls.
``Track`` and ``sample`` are the one-channel view over the same code.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.animation.quaternions import quat_normalize, slerp

INTERPOLATIONS = ("STEP", "LINEAR", "CUBICSPLINE")


def _check_times(times: np.ndarray) -> np.ndarray:
    times = np.asarray(times, dtype=np.float64)
    if times.ndim != 1 or times.shape[0] == 0:
        raise ValueError(f"key times must be a non-empty 1-D array, got shape {times.shape}")
    if not np.isfinite(times).all():
        raise ValueError("key times must be finite (found NaN or infinity)")
    if np.any(np.diff(times) <= 0.0):
        raise ValueError("key times must be strictly increasing (glTF 2.0 requires it)")
    return times


def _check_interpolation(interpolation: str) -> None:
    if interpolation not in INTERPOLATIONS:
        raise ValueError(
            f"unknown interpolation {interpolation!r}, expected one of {INTERPOLATIONS}"
        )


def _check_values(
    values: np.ndarray, keys: int, interpolation: str, rotation: bool, lead: int
) -> None:
    """``values`` must be (*lead, K, C), or (*lead, K, 3, C) for CUBICSPLINE."""
    cubic = interpolation == "CUBICSPLINE"
    want = "(..., K, 3, C)" if cubic else "(..., K, C)"
    ndim = lead + (3 if cubic else 2)
    if values.ndim != ndim or values.shape[lead] != keys or (cubic and values.shape[-2] != 3):
        raise ValueError(
            f"values shape {values.shape} does not fit {interpolation} with {keys} keys: "
            f"expected {want} with {lead} leading axes"
        )
    if rotation and values.shape[-1] != 4:
        raise ValueError(
            f"rotation values must be quaternions (x, y, z, w), got C={values.shape[-1]}"
        )


@dataclass(slots=True)
class Track:
    """One animated channel: key ``times`` (K,) and ``values`` (K, C), or (K, 3, C) holding
    (in-tangent, value, out-tangent) for CUBICSPLINE. glTF's flat (3K, C) cubic layout is
    accepted and reshaped. ``rotation`` marks unit quaternions (x, y, z, w): LINEAR then means
    slerp and CUBICSPLINE results are renormalised."""

    times: np.ndarray
    values: np.ndarray
    interpolation: str = "LINEAR"
    rotation: bool = False

    def __post_init__(self) -> None:
        _check_interpolation(self.interpolation)
        self.times = _check_times(self.times)
        values = np.asarray(self.values, dtype=np.float64)
        keys = self.times.shape[0]
        if self.interpolation == "CUBICSPLINE" and values.ndim == 2 and len(values) == 3 * keys:
            values = values.reshape(keys, 3, values.shape[1])
        _check_values(values, keys, self.interpolation, self.rotation, lead=0)
        self.values = values


def sample(track: Track, t: float) -> np.ndarray:
    """Value (C,) of ``track`` at time ``t``, held at the first/last key outside the key range."""
    return _sample(
        track.times,
        track.values[None],
        np.asarray([t], dtype=np.float64),
        track.interpolation,
        track.rotation,
    )[0, 0]


def sample_batch(
    times: np.ndarray,
    values: np.ndarray,
    t: np.ndarray,
    interpolation: str = "LINEAR",
    rotation: bool = False,
) -> np.ndarray:
    """Sample J tracks sharing key ``times`` (K,) at times ``t`` (N,): returns (N, J, C).

    ``values`` is (J, K, C), or (J, K, 3, C) for CUBICSPLINE. Times outside the key range clamp
    to the first/last key; a single key is returned for every t.
    """
    _check_interpolation(interpolation)
    times = _check_times(times)
    values = np.asarray(values, dtype=np.float64)
    _check_values(values, times.shape[0], interpolation, rotation, lead=1)
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    if t.ndim != 1:
        raise ValueError(f"sample times must be a scalar or 1-D array, got shape {t.shape}")
    return _sample(times, values, t, interpolation, rotation)


def _sample(times, values, t, interpolation: str, rotation: bool) -> np.ndarray:
    """The unchecked core: inputs are validated float64 arrays."""
    if not np.isfinite(t).all():
        raise ValueError("sample times must be finite (found NaN or infinity)")
    cubic = interpolation == "CUBICSPLINE"
    keyed = np.moveaxis(values, 1, 0)  # (K, J, ...): one gather per key index picks all joints
    if cubic:
        in_tan, value, out_tan = keyed[:, :, 0], keyed[:, :, 1], keyed[:, :, 2]
    else:
        value = keyed
    n_keys = times.shape[0]
    if n_keys == 1:
        return np.broadcast_to(value[0], (t.shape[0], *value.shape[1:])).copy()

    t = np.clip(t, times[0], times[-1])
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, n_keys - 2)
    td = times[k + 1] - times[k]
    s = (t - times[k]) / td  # (N,), in [0, 1]

    if interpolation == "STEP":
        return value[np.where(s >= 1.0, k + 1, k)]
    v0, v1 = value[k], value[k + 1]  # (N, J, C)
    if interpolation == "LINEAR":
        if rotation:
            return slerp(v0, v1, s[:, None])
        return v0 + s[:, None, None] * (v1 - v0)

    s = s[:, None, None]
    s2, s3 = s * s, s * s * s
    tdc = td[:, None, None]
    out = (
        (2 * s3 - 3 * s2 + 1) * v0
        + (s3 - 2 * s2 + s) * tdc * out_tan[k]
        + (-2 * s3 + 3 * s2) * v1
        + (s3 - s2) * tdc * in_tan[k + 1]
    )
    return quat_normalize(out) if rotation else out
