"""Transform: where an entity is. Its numbers live in the world's TransformStore.

A Transform created on its own keeps its values locally; once added to a World it is bound to a
row of the world's structure-of-arrays store, so ``t.position[0] += 1`` writes straight into the
arrays that the Transform system turns into world matrices in one numpy pass. The component is
still plain data to its user: read and write ``position``, ``rotation`` (quaternion x, y, z, w),
``scale`` and ``parent`` (an entity id or None).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from engine.world import TransformStore

_FIELDS = ("position", "rotation", "scale")


class Transform:
    """Position, rotation quaternion (x, y, z, w), scale and an optional parent entity."""

    __slots__ = ("_local", "_row", "_store")

    def __init__(
        self,
        position: tuple[float, float, float] | np.ndarray = (0.0, 0.0, 0.0),
        rotation: tuple[float, float, float, float] | np.ndarray = (0.0, 0.0, 0.0, 1.0),
        scale: float | tuple[float, float, float] | np.ndarray = 1.0,
        parent: int | None = None,
    ) -> None:
        scale_v = np.broadcast_to(np.asarray(scale, dtype=np.float32), (3,))
        self._local: dict[str, object] | None = {
            "position": np.array(position, dtype=np.float32).reshape(3),
            "rotation": np.array(rotation, dtype=np.float32).reshape(4),
            "scale": np.array(scale_v, dtype=np.float32),
            "parent": parent,
        }
        self._store: TransformStore | None = None
        self._row = -1

    def _get(self, name: str) -> np.ndarray:
        if self._store is None:
            return self._local[name]  # type: ignore[index,return-value]
        return getattr(self._store, name)[self._row]

    def _set(self, name: str, value: object) -> None:
        if self._store is None:
            size = 4 if name == "rotation" else 3
            arr = np.broadcast_to(np.asarray(value, dtype=np.float32), (size,))
            self._local[name] = np.array(arr)  # type: ignore[index]
        else:
            getattr(self._store, name)[self._row] = value

    @property
    def position(self) -> np.ndarray:
        return self._get("position")

    @position.setter
    def position(self, value: object) -> None:
        self._set("position", value)

    @property
    def rotation(self) -> np.ndarray:
        return self._get("rotation")

    @rotation.setter
    def rotation(self, value: object) -> None:
        self._set("rotation", value)

    @property
    def scale(self) -> np.ndarray:
        return self._get("scale")

    @scale.setter
    def scale(self, value: object) -> None:
        self._set("scale", value)

    @property
    def parent(self) -> int | None:
        if self._store is None:
            return self._local["parent"]  # type: ignore[index,return-value]
        return self._store.parent_entity(self._row)

    @parent.setter
    def parent(self, entity: int | None) -> None:
        if self._store is None:
            self._local["parent"] = entity  # type: ignore[index]
        else:
            self._store.set_parent(self._row, entity)

    def look_at(
        self,
        target: tuple[float, float, float] | np.ndarray,
        up: tuple[float, float, float] = (0.0, 1.0, 0.0),
    ) -> np.ndarray:
        """Turn to face ``target``: sets ``rotation`` so the entity's -Z (where a Camera
        looks) points from ``position`` at ``target``, its +Y leaning towards ``up``; returns
        the new rotation. Both are in the parent's space (the world's, without a parent).

        A camera's view follows from the next Transform step; a FreeFlyController takes its
        yaw and pitch from the rotation, so it flies on from where it was aimed.
        """
        from engine.math.matrices import quat_look_at

        self.rotation = quat_look_at(self.position, target, up)
        return self.rotation

    @property
    def world_matrix(self) -> np.ndarray:
        """The 4x4 world matrix as of the last Transform system tick (identity before)."""
        if self._store is None:
            return np.eye(4, dtype=np.float32)
        return self._store.world[self._row]

    @property
    def world_position(self) -> np.ndarray:
        return self.world_matrix[:3, 3]

    def __repr__(self) -> str:
        return (
            f"Transform(position={self.position.tolist()}, rotation={self.rotation.tolist()}, "
            f"scale={self.scale.tolist()}, parent={self.parent})"
        )


def bound_transforms(store: TransformStore, rows: list[int]) -> list[Transform]:
    """Transforms already bound to ``rows`` of ``store`` (which holds their values): what
    ``TransformStore.attach_many`` hands out, made without ``__init__``'s local copy."""
    new = Transform.__new__
    out = []
    append = out.append
    for row in rows:
        t = new(Transform)
        t._local = None
        t._store = store
        t._row = row
        append(t)
    return out
