"""Placing many instances of a model at once, from numpy arrays.

    from engine.instances import place_instances
    trees = place_instances(world, tree, positions, rotations, scales)  # (N,3), (N,4), (N,)

Each instance is still an entity with a Transform and a MeshRenderer, so everything that works
on one placed by ``create_entity`` works on these: systems, picking, moving or deleting one
tree, the render system's batches per model part and map cell. What is bulk is the making:
N transform rows written from the arrays in one go, the esper entities made with a dict each,
and one MeshRenderer shared by all instances with the same atlas index (it is frozen, so
sharing is safe: changing one instance's look is replacing its MeshRenderer).
"""

from __future__ import annotations

import warnings

import numpy as np

from engine.assets.mesh import Model
from engine.components.mesh_renderer import MeshRenderer
from engine.world import World


def place_instances(
    world: World,
    model: Model,
    positions: np.ndarray,
    rotations: np.ndarray | None = None,
    scales: np.ndarray | float | None = None,
    atlas_index: np.ndarray | int | None = None,
    cast_shadows: bool = True,
    *,
    atlas: np.ndarray | int | None = None,
) -> np.ndarray:
    """Entities drawing ``model`` at ``positions`` (N, 3), turned by ``rotations`` (N, 4
    quaternions x, y, z, w; None: unturned), sized by ``scales`` (N, 3 or N, or one number;
    None: 1), each showing atlas cell ``atlas_index`` (N whole numbers or one; None: 0), the
    keyword MeshRenderer has (``atlas=`` is its deprecated old name, for this release).

    The same entities as ``world.create_entity(Transform(...), MeshRenderer(model, ...))``
    for each row, in row order; returns their ids (int64, N). A ValueError names the array
    whose shape, length or values do not fit (a TypeError, what is not a Model or not
    numbers), and nothing is created then.
    """
    if not isinstance(model, Model):
        raise TypeError(f"model must be a Model, got {type(model).__name__}")
    if atlas is not None:
        if atlas_index is not None:
            raise TypeError("place_instances takes atlas_index= (atlas= is its old name), not both")
        warnings.warn(
            "place_instances(atlas=) is deprecated and goes in the next release: pass "
            "atlas_index=, as MeshRenderer takes it",
            DeprecationWarning,
            stacklevel=2,
        )
        atlas_index = atlas
    pos = np.asarray(positions)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {pos.shape}")
    count = len(pos)
    renderers = _renderers(model, atlas_index, count, bool(cast_shadows))
    return world.create_entities(
        count, renderers, positions=pos, rotations=rotations, scales=scales
    )


def _renderers(model: Model, atlas, count: int, cast_shadows: bool) -> list[MeshRenderer]:
    """One MeshRenderer per instance, shared between instances with the same atlas cell."""
    if atlas is None or np.ndim(atlas) == 0:
        index = 0 if atlas is None else _atlas_int(np.asarray(atlas).reshape(1))[0]
        return [MeshRenderer(model, int(index), cast_shadows)] * count
    values = _atlas_int(np.asarray(atlas))
    if values.ndim != 1:
        raise ValueError(f"atlas_index must have shape (N,), got {values.shape}")
    if len(values) != count:
        raise ValueError(f"atlas_index has {len(values)} rows, expected {count}")
    cells, inverse = np.unique(values, return_inverse=True)
    shared = np.empty(len(cells), dtype=object)
    shared[:] = [MeshRenderer(model, int(c), cast_shadows) for c in cells.tolist()]
    return shared[inverse.reshape(-1)].tolist()


def _atlas_int(values: np.ndarray) -> np.ndarray:
    if values.dtype.kind not in "biuf":  # strings, objects: not numbers at all
        raise TypeError(f"atlas_index must hold integers, got dtype {values.dtype}")
    whole = values.dtype.kind in "iu" or (
        values.dtype.kind == "f" and np.all(np.isfinite(values)) and np.all(values % 1 == 0)
    )
    if not whole:
        raise ValueError(f"atlas_index must hold whole numbers, got dtype {values.dtype}")
    out = values.astype(np.int64)
    if len(out.reshape(-1)) and out.min() < 0:
        raise ValueError("atlas_index values must be >= 0")
    return out
