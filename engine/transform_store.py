"""Structure-of-arrays storage for every Transform in a world, and its world-matrix update.

Keeping positions, rotations and scales in contiguous arrays is what lets the Transform system
do one numpy pass per tick instead of Python per entity, and lets the renderer ask which rows
moved since it last built a batch (``changed_tick``) without looking at the others.
"""

from __future__ import annotations

import itertools

import numpy as np

from engine.components.transform import Transform, bound_transforms
from engine.math.transforms import compose_matrices

_GROW = 2
_IDENTITY = np.eye(4, dtype=np.float32)


def transform_arrays(
    count: int,
    positions: object,
    rotations: object | None = None,
    scales: object | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``count`` positions (N, 3), rotations (N, 4; None: identity) and scales (N, 3 or N;
    None: 1) as float32 arrays; a ValueError names the array with the wrong shape."""
    pos = _float_array("positions", positions, count, (3,))
    if rotations is None:
        rot = np.zeros((count, 4), dtype=np.float32)
        rot[:, 3] = 1.0
    else:
        rot = _float_array("rotations", rotations, count, (4,))
    if scales is None:
        scale = np.ones((count, 3), dtype=np.float32)
    else:
        scale = _float_array("scales", scales, None, None)
        if scale.ndim == 0:  # one scale for all
            scale = np.full((count, 3), scale, dtype=np.float32)
        elif scale.ndim == 1:  # uniform per instance
            scale = np.repeat(_float_array("scales", scale, count, ())[:, None], 3, axis=1)
        scale = _float_array("scales", scale, count, (3,))
    return pos, rot, scale


def _float_array(
    name: str, values: object, count: int | None, row: tuple[int, ...] | None
) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=np.float32)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of numbers: {exc}") from None
    if count is None or row is None:
        return arr
    want = (count, *row)
    shape = "(N,)" if not row else f"(N, {row[0]})"
    if arr.ndim != len(want) or arr.shape[1:] != want[1:]:
        raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
    if arr.shape[0] != count:
        raise ValueError(f"{name} has {arr.shape[0]} rows, expected {count}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} holds NaN or infinite values")
    return arr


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
        if isinstance(entities, np.ndarray):
            entities = entities.tolist()
        get = self._entity_row.__getitem__
        return np.fromiter(map(get, entities), dtype=np.int64, count=len(entities))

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

    def attach_many(
        self,
        entities: np.ndarray,
        positions: np.ndarray,
        rotations: np.ndarray | None = None,
        scales: np.ndarray | None = None,
    ) -> list[Transform]:
        """Rows for ``entities`` (none of them bound yet) written from arrays in one go, and the
        Transforms bound to them: what ``attach`` does for each, without Python per value.

        ``positions`` is (N, 3); ``rotations`` (N, 4) quaternions xyzw or None (identity);
        ``scales`` (N, 3), (N,) or None (1). Rows are taken in the order ``attach`` would take
        them, so placing in bulk and one by one give the same rows.
        """
        entities = np.asarray(entities, dtype=np.int64).reshape(-1)
        n = len(entities)
        pos, rot, scale = transform_arrays(n, positions, rotations, scales)
        if n == 0:
            return []
        entity_list = entities.tolist()
        distinct = bool(np.all(entities[1:] > entities[:-1])) or len(set(entity_list)) == n
        if not distinct or not self._entity_row.keys().isdisjoint(entity_list):
            raise ValueError("attach_many: entities must be distinct and not bound yet")
        taken = self._free[::-1][:n]  # the rows attach would pop, in its order
        del self._free[len(self._free) - len(taken) :]
        if len(taken) < n:  # then the grown ones, as attach's doublings would give them
            capacity = self._cap
            while capacity - self._cap < n - len(taken):
                capacity *= _GROW
            self._allocate(capacity)
            rest = n - len(taken)
            taken += self._free[::-1][:rest]
            del self._free[len(self._free) - rest :]
        rows = np.array(taken, dtype=np.int64)
        self.local[rows, 0:3] = pos
        self.local[rows, 3:7] = rot
        self.local[rows, 7:10] = scale
        self._prev[rows] = np.nan
        self.parent[rows] = -1
        self.entity[rows] = entities
        self.alive[rows] = True
        row_list = rows.tolist()
        self._entity_row.update(zip(entity_list, row_list, strict=True))
        self._hierarchy_dirty = True
        return bound_transforms(self, row_list)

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
        """Resolve parent entities to rows and group rows by depth, parents before children;
        a row whose parent row changed is recomputed at the next update."""
        rows = np.flatnonzero(self.alive)
        before = self.parent_row.copy()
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
        # Only rows whose parent changed need their world matrix again (their children follow
        # in update); marking every row made one entity made or deleted rebuild every batch.
        self._prev[rows[self.parent_row[rows] != before[rows]]] = np.nan
        self._hierarchy_dirty = False

    def update(self) -> int:
        """Recompute world matrices of rows whose local values (or an ancestor's) changed.

        Returns the number of rows recomputed.
        """
        self.tick += 1
        if self._hierarchy_dirty:
            self._rebuild_hierarchy()
        if np.array_equal(self.local, self._prev):  # a still world: one pass, no temporaries
            return 0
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
