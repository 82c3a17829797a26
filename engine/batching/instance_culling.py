"""Which instances a secondary view draws (a shadow cascade; the water reflection culls
the same way inside engine.batching.detail): culled one by one, not batch by batch.

Batches group a model's instances per map cell, so a batch's bounding sphere is tens of
metres wide and a narrow view (a lake's reflection, the near shadow cascade) would draw
whole forests through it. Here each instance's own sphere is tested (and dropped when it
would cover under a pixel or so of the view); a batch with only some instances left is drawn as a
sub-batch, kept between frames while its instances and their selection stay the same, so
its instance buffer is uploaded only when the selection changes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.frame.builder import STALE_VIEW_FRAMES
from engine.frame.impostors import impostor_rows
from engine.frame.queue import Batch
from engine.math.frustum import spheres_visible

# How much further than its bind pose a skinned instance may reach (arms out, a stride).
SKINNED_BOUNDS_SCALE = 1.5


@dataclass(slots=True)
class _Spheres:
    version: int
    centres: np.ndarray  # (N, 3)
    radii: np.ndarray  # (N,)


@dataclass(slots=True)
class InstanceCuller:
    """Per-instance spheres of batches, and each view's sub-batches (a view is named by
    ``level``: an id from the frame builder's ViewIds, distinct per view). Owned by the
    BatchSystem; secondary views cull through the frame builder. A view's sub-batches go
    with their batch, or once the view has not culled for STALE_VIEW_FRAMES frames."""

    spheres: dict[int, _Spheres] = field(default_factory=dict)
    subsets: dict[tuple[int, int], tuple[int, bytes, Batch]] = field(default_factory=dict)
    frame: int = 0  # counted by retain
    culled: dict[int, int] = field(default_factory=dict)  # the frame each level last culled
    # Each batch's impostor rows (engine.frame.impostors.impostor_rows), kept per version.
    impostor_rows: dict[int, tuple[int, np.ndarray]] = field(default_factory=dict)

    def cull(
        self,
        level: int,
        planes: np.ndarray,
        batches: list[Batch],
        eye: np.ndarray,
        pixels_per_unit_angle: float,
        min_pixels: float,
    ) -> list[Batch]:
        """The batches (or sub-batches) whose instances lie inside ``planes`` and look at
        least ``min_pixels`` in radius from ``eye``; nearest first."""
        eye = np.asarray(eye, np.float64)
        self.culled[level] = self.frame
        if not batches:
            return []
        coarse = spheres_visible(
            planes, np.array([b.centre for b in batches]), np.array([b.radius for b in batches])
        )
        near = [b for b, c in zip(batches, coarse, strict=True) if c and b.instance_count > 0]
        spheres = [self._spheres(b) for b in near]
        picked: list[Batch] = []
        live_keys = set()
        if near:
            # Every instance of every batch near the view in one test: a numpy call per
            # batch cost more than the tests themselves.
            centres = np.concatenate([s.centres for s in spheres])
            radii = np.concatenate([s.radii for s in spheres])
            mask = spheres_visible(planes, centres, radii)
            if min_pixels > 0:
                dist = np.linalg.norm(centres - eye, axis=1)
                mask &= radii / np.maximum(dist, 1e-6) * pixels_per_unit_angle >= min_pixels
            starts = np.cumsum([0] + [len(s.radii) for s in spheres[:-1]])
            counts = np.add.reduceat(mask.astype(np.int64), starts).tolist()
            for batch, sphere, start, count in zip(near, spheres, starts, counts, strict=True):
                if count == 0:
                    continue
                if count == len(sphere.radii):
                    picked.append(batch)
                    continue
                key = (level, batch.id)
                live_keys.add(key)
                picked.append(
                    self._subset(key, batch, mask[start : start + len(sphere.radii)], sphere)
                )
        for key in [k for k in self.subsets if k[0] == level and k not in live_keys]:
            del self.subsets[key]
        if not picked:
            return picked
        offsets = np.array([b.centre for b in picked], dtype=np.float64) - eye
        order = np.argsort(np.einsum("ij,ij->i", offsets, offsets), kind="stable")
        return [picked[i] for i in order.tolist()]

    def retain(self, batches: list[Batch], changed: bool = True) -> None:
        """Forget what batches that left the world held, and views that stopped culling
        (call once a frame with all batches; ``changed`` False: the same batches as last
        time, so only stale views are looked for)."""
        self.frame += 1
        stale = {v for v, f in self.culled.items() if self.frame - f > STALE_VIEW_FRAMES}
        for level in stale:
            del self.culled[level]
        if not (changed or stale):
            return
        live = {b.id for b in batches}
        for key in [k for k in self.spheres if k not in live]:
            del self.spheres[key]
        for key in [k for k in self.impostor_rows if k not in live]:
            del self.impostor_rows[key]
        for key in [k for k in self.subsets if k[1] not in live or k[0] in stale]:
            del self.subsets[key]

    def impostor_rows_of(self, batch: Batch) -> np.ndarray:
        """The batch's instances as impostor rows, (N, 5), made once a batch version."""
        cached = self.impostor_rows.get(batch.id)
        if cached is None or cached[0] != batch.version:
            cached = (batch.version, impostor_rows(batch.matrices))
            self.impostor_rows[batch.id] = cached
        return cached[1]

    def spheres_of(self, batch: Batch) -> _Spheres:
        """Each instance's bounding sphere (centres (N, 3), radii (N,)), kept per version."""
        return self._spheres(batch)

    def _spheres(self, batch: Batch) -> _Spheres:
        cached = self.spheres.get(batch.id)
        if cached is not None and cached.version == batch.version:
            return cached
        centre, radius = batch.mesh.bounds()  # worked out once a positions array
        m = batch.matrices.astype(np.float64)
        centres = m[:, :3, :3] @ centre + m[:, :3, 3]
        scales = np.linalg.norm(m[:, :3, :3], axis=1).max(axis=1)
        if batch.palettes is not None:  # a posed limb reaches past the bind pose's sphere
            radius *= SKINNED_BOUNDS_SCALE
        cached = _Spheres(batch.version, centres, radius * scales)
        self.spheres[batch.id] = cached
        return cached

    def _subset(self, key, batch: Batch, mask: np.ndarray, spheres: _Spheres) -> Batch:
        """The sub-batch of ``batch``'s instances under ``mask``; when the same instances are
        picked again after the batch changed (a character moved), the same sub-batch is
        refreshed in place, so its GPU buffers are rewritten rather than made anew."""
        self.culled[key[0]] = self.frame
        signature = np.packbits(mask).tobytes()
        cached = self.subsets.get(key)
        if cached is not None and cached[0] == batch.version and cached[1] == signature:
            return cached[2]
        picked = np.flatnonzero(mask)
        centres, radii = spheres.centres[picked], spheres.radii[picked]
        centre = centres.mean(axis=0)
        fields = dict(
            rows=batch.rows[picked],
            matrices=np.ascontiguousarray(batch.matrices[picked]),
            atlas=batch.atlas[picked],
            palettes=None if batch.palettes is None else batch.palettes[picked],
            centre=centre.astype(np.float32),
            radius=float((np.linalg.norm(centres - centre, axis=1) + radii).max()),
            built_tick=batch.built_tick,
        )
        if cached is not None and cached[1] == signature:
            sub = cached[2]
            for name, value in fields.items():
                setattr(sub, name, value)
            sub.version += 1
        else:
            sub = Batch(
                batch.mesh,
                batch.material,
                fields.pop("rows"),
                batch.part_matrix,
                casts_shadows=False,
                lod_mesh=batch.lod_mesh,
                **fields,
            )
        self.subsets[key] = (batch.version, signature, sub)
        return sub
