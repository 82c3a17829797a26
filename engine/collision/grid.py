"""The broad phase: a uniform grid over x and z, in numpy.

Each static shape is filed under every cell its world box covers (one sorted array of cell
keys, so a cell's shapes are one contiguous run); a query box looks up the cells it covers
with one ``searchsorted`` and gets back (query, shape) candidate pairs, each pair once. Built
once while the shapes stand still; a query for 100 movers among 10,000 shapes is a few dozen
numpy calls, with no Python per shape or per pair.
"""

from __future__ import annotations

import numpy as np

_SPAN = np.int64(1 << 21)  # cell keys: (ix + _SPAN) * 2 * _SPAN + (iz + _SPAN)


def _cells(lo: np.ndarray, hi: np.ndarray, cell: float) -> tuple[np.ndarray, ...]:
    ix0 = np.floor(lo[:, 0] / cell).astype(np.int64)
    iz0 = np.floor(lo[:, 2] / cell).astype(np.int64)
    ix1 = np.floor(hi[:, 0] / cell).astype(np.int64)
    iz1 = np.floor(hi[:, 2] / cell).astype(np.int64)
    return ix0, iz0, ix1 - ix0 + 1, iz1 - iz0 + 1


def _expand(lo: np.ndarray, hi: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """(owner row, cell key) for every cell each box covers."""
    ix0, iz0, nx, nz = _cells(lo, hi, cell)
    counts = nx * nz
    owner = np.repeat(np.arange(len(lo)), counts)
    first = np.cumsum(counts) - counts
    k = np.arange(int(counts.sum())) - np.repeat(first, counts)
    width = nz[owner]
    ix = ix0[owner] + k // width
    iz = iz0[owner] + k % width
    return owner, (ix + _SPAN) * (2 * _SPAN) + (iz + _SPAN)


class UniformGrid:
    """Static world boxes (lo, hi: (N, 3)) filed by ``cell``-metre cells in x and z."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray, cell: float) -> None:
        if not cell > 0:
            raise ValueError(f"grid cell size must be positive, got {cell}")
        self.cell = float(cell)
        self.lo, self.hi = lo, hi
        owner, keys = _expand(lo, hi, self.cell)
        order = np.argsort(keys, kind="stable")
        keys, self.shapes = keys[order], owner[order]
        self.keys, self.starts = np.unique(keys, return_index=True)
        self.ends = np.append(self.starts[1:], len(keys))

    def pairs(self, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(query row, shape row) for each shape whose world box overlaps query box ``lo``,
        ``hi`` (rows of (M, 3)) in x and z, each pair once."""
        if not len(self.keys) or not len(lo):
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        owner, keys = _expand(lo, hi, self.cell)
        at = np.clip(np.searchsorted(self.keys, keys), 0, len(self.keys) - 1)
        found = self.keys[at] == keys
        owner, at = owner[found], at[found]
        counts = self.ends[at] - self.starts[at]
        query = np.repeat(owner, counts)
        first = np.cumsum(counts) - counts
        k = np.arange(int(counts.sum())) - np.repeat(first, counts)
        shape = self.shapes[np.repeat(self.starts[at], counts) + k]
        overlap = (
            (self.lo[shape, 0] <= hi[query, 0])
            & (self.hi[shape, 0] >= lo[query, 0])
            & (self.lo[shape, 2] <= hi[query, 2])
            & (self.hi[shape, 2] >= lo[query, 2])
        )
        query, shape = query[overlap], shape[overlap]
        if len(query) > 1:  # a shape and a query box sharing two cells meet twice
            count = len(self.lo)
            unique = np.unique(query * count + shape)
            query, shape = unique // count, unique % count
        return query, shape


def cell_size(lo: np.ndarray, hi: np.ndarray, reach: float) -> float:
    """A cell about twice the typical shape's width (and at least twice a query's ``reach``),
    so most shapes and queries fall in one to four cells."""
    if not len(lo):
        return max(2.0 * reach, 1.0)
    width = np.maximum(hi[:, 0] - lo[:, 0], hi[:, 2] - lo[:, 2])
    return float(max(2.0 * np.median(width), 2.0 * reach, 0.5))
