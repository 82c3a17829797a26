"""The narrow phase for upright movers: each shape seen from above as a rounded rectangle.

A mover is an upright cylinder (a centre in x and z, a radius, feet and head heights). Each
static shape becomes, from above, a rectangle on its own two horizontal axes with rounded
corners: a box is a rectangle of its half-extents with no rounding, a sphere or an upright
capsule a point rounded by its radius; each spans heights ``bottom`` to ``top``. The
distance from a mover's centre to that footprint gives, for every candidate pair at once,
how deep the mover is in it and which way is out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.collision.shapes import BOX, WorldShapes


@dataclass(slots=True)
class Footprints:
    """Shapes from above: centre (N, 2), unit axes (N, 2, 2: rows are the two axes), half
    sizes (N, 2), rounding (N,), bottom and top heights (N,)."""

    center: np.ndarray
    axes: np.ndarray
    half: np.ndarray
    rounding: np.ndarray
    bottom: np.ndarray
    top: np.ndarray

    @classmethod
    def of(cls, shapes: WorldShapes) -> Footprints:
        box = shapes.kind == BOX
        n = len(shapes)
        flat = shapes.axes[:, [0, 2], :][:, :, [0, 2]].transpose(0, 2, 1)  # (N, axis, xz)
        length = np.linalg.norm(flat, axis=2, keepdims=True)
        axes = np.where(length > 1e-6, flat / np.maximum(length, 1e-12), np.eye(2)[None])
        half = np.where(box[:, None], shapes.half[:, [0, 2]], 0.0)
        if not box.all():
            axes[~box] = np.eye(2)
        return cls(
            center=shapes.center[:, [0, 2]],
            axes=axes.reshape(n, 2, 2),
            half=half,
            rounding=np.where(box, 0.0, shapes.radius),
            bottom=shapes.lo[:, 1],
            top=shapes.hi[:, 1],
        )


def separation(
    foot: Footprints, shape: np.ndarray, point: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """For pairs of footprint rows ``shape`` (P,) and points (P, 2): the signed distance from
    each point to its footprint's edge (negative inside) and the unit way out (P, 2)."""
    axes = foot.axes[shape]
    offset = point - foot.center[shape]
    local = np.einsum("pij,pj->pi", axes, offset)
    half = foot.half[shape]
    outside = local - np.clip(local, -half, half)
    gap = np.linalg.norm(outside, axis=1)
    inside_by = half - np.abs(local)  # how far in from each side, where the point is within
    nearest = np.argmin(inside_by, axis=1)
    within = gap <= 1e-12
    depth = inside_by[np.arange(len(shape)), nearest]
    out_local = np.where(
        within[:, None],
        np.eye(2)[nearest]
        * np.where(local[np.arange(len(shape)), nearest] < 0, -1.0, 1.0)[:, None],
        outside / np.maximum(gap, 1e-12)[:, None],
    )
    flat_point = within & (half.max(axis=1) <= 1e-12)  # on a round shape's very centre
    out_local[flat_point] = (1.0, 0.0)
    distance = np.where(within, -depth, gap) - foot.rounding[shape]
    return distance, np.einsum("pji,pj->pi", axes, out_local)


def push_out(
    foot: Footprints,
    mover: np.ndarray,
    shape: np.ndarray,
    xz: np.ndarray,
    radius: np.ndarray,
    blocking: np.ndarray,
    iterations: int = 3,
) -> np.ndarray:
    """Movers' centres (M, 2) moved out of the footprints they overlap, for candidate pairs
    (``mover``, ``shape``) where ``blocking``; pushing out along the way out slides a mover
    along what it meets. A few passes settle corners where two shapes push at once."""
    mover, shape = mover[blocking], shape[blocking]
    xz = xz.copy()
    if not len(mover):
        return xz
    count = len(xz)
    for _ in range(iterations):
        distance, out = separation(foot, shape, xz[mover])
        depth = radius[mover] - distance
        deep = depth > 1e-9
        if not deep.any():
            break
        push = out[deep] * depth[deep, None]
        xz[:, 0] += np.bincount(mover[deep], push[:, 0], count)
        xz[:, 1] += np.bincount(mover[deep], push[:, 1], count)
    return xz
