"""Statistical occlusion: far instances that nearer ones almost surely hide, left undrawn.

A dense forest is a wall: past its first few rows of trees nothing shows, yet each hidden
impostor still costs a CPU rasteriser its triangles. The screen is cut into tiles; each
instance, nearest first, adds the area its bounds sphere covers (a fraction SILHOUETTE of
the disc, at most one tile) to the tile its centre falls in, and an instance whose tile
nearer instances already covered COVERAGE_LAYERS times over is dropped. Trees are scattered
like random discs, so what shows through k layers of cover is about e^-k of the tile; the
count is conservative (a near tree covering many tiles counts in one), and only instances
drawn as impostors are ever dropped. Vectorised over all instances in view.
"""

from __future__ import annotations

import numpy as np

TILE_PIXELS = 32  # the tiles' side
SILHOUETTE = 0.5  # of its bounds disc a tree's outline covers
COVERAGE_LAYERS = 4.0  # times over a tile's area nearer instances cover it, to hide the next


def hidden_behind_nearer(
    centres: np.ndarray,
    radii: np.ndarray,
    gap: np.ndarray,
    view_projection: np.ndarray,
    focal: float,
    size: tuple[int, int],
) -> np.ndarray:
    """Which instances (bounds ``centres`` (N, 3), ``radii`` (N,), ``gap`` from the eye)
    nearer instances cover COVERAGE_LAYERS times over in their screen tile. ``focal`` is the
    projection's [1, 1] (cot of half the vertical field of view), ``size`` the target's
    pixels (width, height)."""
    count = len(gap)
    if count == 0:
        return np.zeros(0, bool)
    width, height = size
    clip = centres @ view_projection[:3, :3].T.astype(np.float64) + view_projection[:3, 3]
    w = centres @ view_projection[3, :3].astype(np.float64) + view_projection[3, 3]
    ahead = w > 1e-3
    safe_w = np.where(ahead, w, 1.0)
    px = (clip[:, 0] / safe_w * 0.5 + 0.5) * width
    py = (clip[:, 1] / safe_w * 0.5 + 0.5) * height
    on_screen = ahead & (px >= 0) & (px < width) & (py >= 0) & (py < height)
    columns = -(-width // TILE_PIXELS)
    tile = (py // TILE_PIXELS).astype(np.int64) * columns + (px // TILE_PIXELS).astype(np.int64)
    tile = np.where(on_screen, tile, -1)
    radius_px = radii * (0.5 * height * focal) / safe_w
    area = np.minimum(np.pi * radius_px**2 * SILHOUETTE, TILE_PIXELS * TILE_PIXELS)
    area = np.where(on_screen, area, 0.0)
    # One sort by tile, then gap: the tile in the key's whole part, the gap in its fraction.
    order = np.argsort(tile + np.clip(gap, 0.0, None) / (float(gap.max(initial=0.0)) + 1.0))
    sorted_tile, sorted_area = tile[order], area[order]
    running = np.cumsum(sorted_area) - sorted_area  # cover from the instances before each
    first = np.flatnonzero(np.r_[True, sorted_tile[1:] != sorted_tile[:-1]])
    group_start = np.repeat(running[first], np.diff(np.r_[first, count]))
    nearer_cover = running - group_start
    hidden = np.zeros(count, bool)
    hidden[order] = (nearer_cover >= COVERAGE_LAYERS * TILE_PIXELS * TILE_PIXELS) & (
        sorted_tile >= 0
    )
    return hidden
