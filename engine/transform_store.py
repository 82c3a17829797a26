"""Structure-of-arrays storage for every Transform in a world, and its world-matrix update.

Keeping positions, rotations and scales in contiguous arrays is what lets the Transform system
do one numpy pass per tick instead of Python per entity, and lets the renderer ask which rows
moved since it last built a batch (``changed_tick``) without looking at the others.
"""

from __future__ import annotations

import itertools

import numpy as np

from engine.components.transform import Transform

_GROW = 2
_IDENTITY = np.eye(4, dtype=np.float32)


def compose_matrices(
    pos: np.ndarray, rot: np.ndarray, scale: np.ndarray, dtype: type = np.float32
) -> np.ndarray:
    """T * R * S for arrays of positions (N,3), quaternions xyzw (N,4) and scales (N,3)."""
    n = len(pos)
    q = rot / np.maximum(np.linalg.norm(rot, axis=1, keepdims=True), 1e-12)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    m = np.zeros((n, 4, 4), dtype=dtype)
    m[:, 0, 0] = 1 - 2 * (y * y + z * z)
    m[:, 0, 1] = 2 * (x * y - z * w)
    m[:, 0, 2] = 2 * (x * z + y * w)
    m[:, 1, 0] = 2 * (x * y + z * w)
    m[:, 1, 1] = 1 - 2 * (x * x + z * z)
    m[:, 1, 2] = 2 * (y * z - x * w)
    m[:, 2, 0] = 2 * (x * z - y * w)
    m[:, 2, 1] = 2 * (y * z + x * w)
    m[:, 2, 2] = 1 - 2 * (x * x + y * y)
    m[:, :3, :3] *= scale[:, None, :]
    m[:, :3, 3] = pos
    m[:, 3, 3] = 1.0
    return m


class TransformStore:
    """Rows of transform data; a Transform component bound here reads and writes its row."""

    def __init__(self, capacity: int = 64) -> None:
        self._cap = 0
        self._entity_row: dict[int, int] = {}
        self._free: list[int] = []
        self._hierarchy_dirty = True
        self._levels: list[np.ndarray] = []
        self.tick = 0
        self._allocate(capacity)

    def _allocate(self, capacity: int) -> None:
        old = self._cap

        def grow(arr: np.ndarray | None, shape: tuple[int, ...], fill: float) -> np.ndarray:
            new = np.full((capacity, *shape), fill, dtype=np.float32 if fill != -1 else np.int64)
            if arr is not None:
                new[:old] = arr[:old]
            return new

        self.local = grow(getattr(self, "local", None), (10,), 0.0)
        self._prev = grow(getattr(self, "_prev", None), (10,), np.nan)
        self.world = grow(getattr(self, "world", None), (4, 4), 0.0)
        self.world[old:] = _IDENTITY
        self.parent = grow(getattr(self, "parent", None), (), -1)
        self.entity = grow(getattr(self, "entity", None), (), -1)
        self.parent_row = grow(getattr(self, "parent_row", None), (), -1)
        changed = np.zeros(capacity, dtype=np.int64)
        if old:
            changed[:old] = self.changed_tick[:old]
        self.changed_tick = changed
        alive = np.zeros(capacity, dtype=bool)
        if old:
            alive[:old] = self.alive[:old]
        self.alive = alive
        self._free.extend(range(capacity - 1, old - 1, -1))
        self._cap = capacity

    @property
    def position(self) -> np.ndarray:
        return self.local[:, 0:3]

    @property
    def rotation(self) -> np.ndarray:
        return self.local[:, 3:7]

    @property
    def scale(self) -> np.ndarray:
        return self.local[:, 7:10]

    def __len__(self) -> int:
        return len(self._entity_row)

    def row_of(self, entity: int) -> int:
        return self._entity_row[entity]

    def rows_of(self, entities: list[int] | np.ndarray) -> np.ndarray:
        get = self._entity_row.__getitem__
        return np.fromiter((get(e) for e in entities), dtype=np.int64, count=len(entities))

    def attach(self, entity: int, transform: Transform) -> None:
        """Bind ``transform`` to a row for ``entity``, copying its local values in."""
        if transform._store is not None:
            raise ValueError("this Transform already belongs to an entity")
        if entity in self._entity_row:
            self.detach(entity)
        if not self._free:
            self._allocate(self._cap * _GROW)
        row = self._free.pop()
        values = transform._local
        self.local[row, 0:3] = values["position"]
        self.local[row, 3:7] = values["rotation"]
        self.local[row, 7:10] = values["scale"]
        self._prev[row] = np.nan
        parent = values["parent"]
        self.parent[row] = -1 if parent is None else parent
        self.entity[row] = entity
        self.alive[row] = True
        self._entity_row[entity] = row
        transform._store, transform._row, transform._local = self, row, None
        self._hierarchy_dirty = True

    def detach(self, entity: int, transform: Transform | None = None) -> None:
        """Free the entity's row; the component keeps a local copy of its values."""
        row = self._entity_row.pop(entity, None)
        if row is None:
            return
        if transform is not None and transform._store is self:
            transform._local = {
                "position": self.position[row].copy(),
                "rotation": self.rotation[row].copy(),
                "scale": self.scale[row].copy(),
                "parent": self.parent_entity(row),
            }
            transform._store, transform._row = None, -1
        self.alive[row] = False
        self.entity[row] = -1
        self.parent[row] = -1
        self.world[row] = _IDENTITY
        self._free.append(row)
        self._hierarchy_dirty = True

    def parent_entity(self, row: int) -> int | None:
        p = int(self.parent[row])
        return None if p < 0 else p

    def set_parent(self, row: int, entity: int | None) -> None:
        self.parent[row] = -1 if entity is None else entity
        self._hierarchy_dirty = True

    def _rebuild_hierarchy(self) -> None:
        """Resolve parent entities to rows and group rows by depth, parents before children."""
        rows = np.flatnonzero(self.alive)
        self.parent_row[:] = -1
        for row in rows[self.parent[rows] >= 0]:
            parent_row = self._entity_row.get(int(self.parent[row]), -1)
            self.parent_row[row] = parent_row
        depth = np.zeros(self._cap, dtype=np.int64)
        cursor = self.parent_row[rows].copy()
        for _ in range(len(rows) + 1):
            has = cursor >= 0
            if not has.any():
                break
            depth[rows[has]] += 1
            cursor[has] = self.parent_row[cursor[has]]
        else:
            raise ValueError("Transform parents form a cycle")
        order = rows[np.argsort(depth[rows], kind="stable")]
        bounds = np.searchsorted(depth[order], np.arange(depth[rows].max(initial=0) + 2))
        self._levels = [order[a:b] for a, b in itertools.pairwise(bounds) if b > a]
        self._prev[rows] = np.nan
        self._hierarchy_dirty = False

    def update(self) -> int:
        """Recompute world matrices of rows whose local values (or an ancestor's) changed.

        Returns the number of rows recomputed.
        """
        self.tick += 1
        if self._hierarchy_dirty:
            self._rebuild_hierarchy()
        local_changed = np.any(self.local != self._prev, axis=1)
        if not local_changed.any():
            return 0
        dirty = local_changed & self.alive
        total = 0
        for level_index, rows in enumerate(self._levels):
            if level_index:
                moved = dirty[rows] | dirty[self.parent_row[rows]]
                dirty[rows] = moved
            else:
                moved = dirty[rows]
            rows = rows[moved]
            if not len(rows):
                continue
            m = compose_matrices(self.position[rows], self.rotation[rows], self.scale[rows])
            if level_index:
                m = self.world[self.parent_row[rows]] @ m
            self.world[rows] = m
            self.changed_tick[rows] = self.tick
            total += len(rows)
        self._prev[:] = self.local
        return total
