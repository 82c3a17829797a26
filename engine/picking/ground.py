"""Where a ray meets a terrain's heights: a march along the ray, then bisection.

The ray is first clipped to the terrain's box (its square in x and z, its lowest to highest
vertex in y), so a ray that misses the land costs nothing and one that crosses it samples only
the stretch above it. Along that stretch the height above ground is sampled every half vertex
spacing in one numpy call; the first sample at or below the ground brackets the crossing, and
bisection narrows it to well under a millimetre. The surface is the one drawn (``height_at``'s
triangles); a ridge thinner than half a spacing between two samples can be passed through. A
ray that starts under the ground (or enters the box through the land's side) hits it there.
"""

from __future__ import annotations

import numpy as np

from engine.components.terrain import Terrain
from engine.terrain.queries import height_at, normal_at

BISECTIONS = 24
STEPS_PER_SPACING = 2.0


def clip_to_box(
    origin: np.ndarray, direction: np.ndarray, lo: np.ndarray, hi: np.ndarray, far: float
) -> tuple[float, float] | None:
    """The ray's (enter, leave) distances inside the box ``lo``..``hi``, within 0..``far``;
    None when it misses."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = 1.0 / direction
        t1, t2 = (lo - origin) * inverse, (hi - origin) * inverse
    near = np.where(np.isnan(t1), -np.inf, np.minimum(t1, t2))
    away = np.where(np.isnan(t2), np.inf, np.maximum(t1, t2))
    # A zero component: inside that slab for ever, or never.
    flat = direction == 0.0
    outside = flat & ((origin < lo) | (origin > hi))
    if outside.any():
        return None
    near, away = np.where(flat, -np.inf, near), np.where(flat, np.inf, away)
    enter, leave = max(float(near.max()), 0.0), min(float(away.min()), far)
    return (enter, leave) if enter <= leave else None


def _above(terrain: Terrain, origin: np.ndarray, direction: np.ndarray, t: np.ndarray):
    points = origin + t[..., None] * direction
    return points[..., 1] - height_at(terrain, points[..., 0], points[..., 2])


def hit_terrain(
    terrain: Terrain, origin: np.ndarray, direction: np.ndarray, far: float
) -> tuple[float, np.ndarray, np.ndarray] | None:
    """(distance, point, normal) where the ray from ``origin`` along unit ``direction`` first
    meets ``terrain`` within ``far``, or None."""
    lo_h, hi_h = terrain.height_range
    ox, oz = terrain.origin
    lo = np.array([ox, lo_h, oz])
    hi = np.array([ox + terrain.size, hi_h, oz + terrain.size])
    span = clip_to_box(origin, direction, lo, hi, far)
    if span is None:
        return None
    enter, leave = span
    step = terrain.spacing / STEPS_PER_SPACING
    t = np.append(np.arange(enter, leave, step), leave)
    above = ~(_above(terrain, origin, direction, t) <= 0.0)  # NaN, off the edge: above
    changed = np.flatnonzero(above != above[0])
    if above[0] and not len(changed):
        return None
    if not above[0]:  # starting at or under the ground: it is hit where the ray starts
        distance = float(t[0])
    else:
        k = int(changed[0])
        a, b = float(t[k - 1]), float(t[k])
        for _ in range(BISECTIONS):
            mid = 0.5 * (a + b)
            if not float(_above(terrain, origin, direction, np.array(mid))) <= 0.0:
                a = mid
            else:
                b = mid
        distance = b
    point = origin + distance * direction
    normal = np.asarray(normal_at(terrain, point[0], point[2]), dtype=np.float64).reshape(3)
    return distance, point, normal
