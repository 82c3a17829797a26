"""Merged draws: what a view draws of its batches, joined where it would draw alike.

Batches are per map cell (so culling is by region) and levels of detail split them again,
so a forest in view is a hundred or more pieces of a couple of dozen meshes. On a CPU
rasteriser each draw costs the main thread its Python, its GL calls and its vertex setup,
so after culling and detail every piece of one (mesh, material, level, fade band, shadow
band) is drawn as one batch: its pieces' instances gathered, nearest the eye first, lit by
every point light that reaches any of them (a light past its range adds less than a visible
step, so the far pieces look the same; where the scene has more lights than a draw takes,
pieces merge only with the same lights). A merged batch is kept between frames under its
key and rebuilt in place only when a piece changes (a camera walking moves a few instances
across a level's edge), so its instance buffer is rewritten, never made anew.
"""

from __future__ import annotations

import math
from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np

from engine.batching.instance_culling import InstanceCuller
from engine.frame.queue import MAX_POINT_LIGHTS, Batch


@dataclass(slots=True)
class Piece:
    """What a view draws of one batch: the instances under ``mask`` (None: all of them),
    at one level of detail (``near``, ``far``, ``fade`` as on Batch), whose nearest bounds
    are ``gap`` from the eye (None: measure the batch's sphere)."""

    batch: Batch
    mask: np.ndarray | None = None
    near: bool = False
    far: bool = False
    fade: tuple[float, float] | None = None
    gap: float | None = None


@dataclass(slots=True)
class _Held:
    signature: tuple
    batch: Batch
    frame: int


def _bits(mask: np.ndarray | None) -> bytes | None:
    return None if mask is None else np.packbits(mask).tobytes()


def shadow_band(gap: float, vertex_distance: float) -> int:
    """0 nearer than ``vertex_distance`` (per-pixel shadows, as the entity pass picks them),
    1 past it (per vertex, or none past the shadow distance, where the fade has made every
    tap 1 and the two look the same): pieces merge only within a band, so a far tree never
    pays for the near ones' per-pixel taps."""
    return 0 if gap <= vertex_distance else 1


class DrawMerger:
    """Merges one view's pieces (see the module docstring); one per view, kept by its
    owner, so each view's merged batches keep their ids and instance buffers while they are
    drawn frame after frame."""

    def __init__(self) -> None:
        self._held: dict[Hashable, _Held] = {}
        self._frame = 0

    def merge(
        self,
        culler: InstanceCuller,
        pieces: list[Piece],
        eye,
        vertex_distance: float,
        lights: int,
    ) -> list[Batch]:
        """The batches to draw for ``pieces`` (nearest first): a piece that is a whole batch
        alone under its key is drawn as that batch, every other group as one merged batch
        where its first piece stood. Skinned batches are never merged. ``lights``: how
        many point lights the scene has."""
        self._frame += 1
        by_lights = lights > MAX_POINT_LIGHTS
        eye = np.asarray(eye, np.float64)
        groups: dict[Hashable, list[Piece]] = {}
        order: list[Hashable | Batch] = []
        for piece in pieces:
            batch = piece.batch
            if batch.palettes is not None:
                order.append(batch)
                continue
            if piece.gap is None:
                piece.gap = math.dist(batch.centre.tolist(), eye.tolist()) - batch.radius
            key = (
                id(batch.mesh),
                id(batch.lod_mesh),
                id(batch.material),
                piece.near,
                piece.far,
                piece.fade,
                tuple(sorted(batch.lights.tolist())) if by_lights else (),
                shadow_band(piece.gap, vertex_distance),
            )
            members = groups.get(key)
            if members is None:
                groups[key] = [piece]
                order.append(key)
            else:
                members.append(piece)
        out = []
        for entry in order:
            if isinstance(entry, Batch):
                out.append(entry)
                continue
            members = groups[entry]
            lone = members[0]
            if len(members) == 1 and lone.mask is None and _as_drawn(lone):
                out.append(lone.batch)
            else:
                out.append(self._merged(culler, entry, members, eye))
        # What this frame did not draw goes (the renderer lets its buffers go too), so a
        # regenerated world's meshes and materials are not held past its last frame.
        self._held = {k: h for k, h in self._held.items() if h.frame == self._frame}
        return out

    def _merged(
        self, culler: InstanceCuller, key: tuple, members: list[Piece], eye: np.ndarray
    ) -> Batch:
        lights = sorted({int(i) for p in members for i in p.batch.lights})
        signature = (
            tuple(lights),
            *((p.batch.id, p.batch.version, _bits(p.mask)) for p in members),
        )
        held = self._held.get(key)
        if held is not None:
            held.frame = self._frame
            if held.signature == signature:
                return held.batch
        picks = [slice(None) if p.mask is None else np.flatnonzero(p.mask) for p in members]
        spheres = [culler.spheres_of(p.batch) for p in members]
        centres = np.concatenate([s.centres[i] for s, i in zip(spheres, picks, strict=True)])
        radii = np.concatenate([s.radii[i] for s, i in zip(spheres, picks, strict=True)])
        offsets = centres - eye
        nearest = np.argsort(np.einsum("ni,ni->n", offsets, offsets), kind="stable")
        centres, radii = centres[nearest], radii[nearest]
        centre = centres.mean(axis=0)

        def gathered(name: str) -> np.ndarray:
            parts = [getattr(p.batch, name)[i] for p, i in zip(members, picks, strict=True)]
            return np.ascontiguousarray(np.concatenate(parts)[nearest])

        first = members[0]
        fields = dict(
            rows=gathered("rows"),
            matrices=gathered("matrices"),
            atlas=gathered("atlas"),
            centre=centre.astype(np.float32),
            radius=float((np.linalg.norm(centres - centre, axis=1) + radii).max()),
            lights=np.array(lights, dtype=np.int64),
            built_tick=max(p.batch.built_tick for p in members),
            gap=min(p.gap for p in members),
        )
        if held is None:
            batch = Batch(
                first.batch.mesh,
                first.batch.material,
                fields.pop("rows"),
                first.batch.part_matrix,
                casts_shadows=False,
                lod_mesh=first.batch.lod_mesh,
                near=first.near,
                far=first.far,
                fade=first.fade,
                **fields,
            )
            self._held[key] = _Held(signature, batch, self._frame)
            return batch
        batch = held.batch
        for name, value in fields.items():
            setattr(batch, name, value)
        batch.version += 1
        held.signature = signature
        return batch


def _as_drawn(piece: Piece) -> bool:
    """Whether a whole piece's batch already says the level the piece was given (a
    secondary view marks whole batches far by its own, nearer, LOD distance)."""
    batch = piece.batch
    return (piece.near, piece.far, piece.fade) == (batch.near, batch.far, batch.fade)
