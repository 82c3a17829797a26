"""Skinned extraction: posed characters -> the frame's ``skinned`` batches.

Every entity with a Transform, a MeshRenderer and a Skeleton is drawn here instead of by the
BatchSystem: its model's parts become batches whose instances carry their skin palettes as
plain arrays, one batch per (model, part) for up to MAX_INSTANCES characters sharing the
model, so a crowd draws in a few calls. Batches are kept between frames (stable ids: the GPU buffers
are rewritten, not made anew) and change version when a member moved or was posed again.
Shadows cull them with the other casters; reflections ask for them as a secondary view.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from engine.batching.instance_culling import SKINNED_BOUNDS_SCALE, InstanceCuller
from engine.components.animation import Skeleton
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.frame.builder import FrameBuilder, Instances, ViewRequest
from engine.frame.queue import Batch, RenderQueue
from engine.lights import assign_lights
from engine.math.frustum import frustum_planes
from engine.systems.base import ExtractionSystem
from engine.world import World

_IDENTITY = np.eye(4, dtype=np.float32)
# Instances a batch holds at most: its palette texture has a row per instance, and 1024 is
# the least texture size OpenGL 3.3 promises.
MAX_INSTANCES = 1024


def skinned_parts(renderer: MeshRenderer) -> list[int]:
    """The parts of a model a Skeleton poses: those whose mesh names palette slots."""
    if renderer.model.skeleton is None:
        return []
    return [i for i, p in enumerate(renderer.model.parts) if p.mesh.joints is not None]


class SkinnedSystem(ExtractionSystem):
    """The skinned section: every posed character, instanced per (model, part)."""

    stage = "skinned"

    def __init__(self) -> None:
        self.culler = InstanceCuller()
        self._batches: dict[tuple, Batch] = {}
        self._state: dict[tuple, tuple] = {}

    def extract(self, world: World, frame: FrameBuilder) -> None:
        batches = self._refresh(world)
        self.culler.retain(batches)
        camera = frame.queue.camera
        planes = frustum_planes(camera.view_projection)
        visible = self.culler.cull(
            frame.view_id("skinned"), planes, batches, camera.position, 0.0, 0.0
        )
        assign_lights(visible, frame.queue.lights)
        frame.write(skinned=visible)
        frame.keep(batches)
        frame.keep(visible)
        shared = frame.instances
        if shared is None:
            frame.share_instances(Instances(batches, self.culler.cull))
        else:
            frame.share_instances(shared.joined(batches, self.culler.cull))
        frame.provide_view("skinned", self._view)

    def _view(self, view: ViewRequest, main: RenderQueue) -> dict[str, object]:
        seen = self.culler.cull(
            view.id,
            view.planes,
            list(self._batches.values()),
            view.camera.position,
            view.pixels_per_radian,
            view.min_pixels,
        )
        lit = {b.id for b in main.skinned}
        assign_lights([b for b in seen if b.id not in lit], main.lights)
        return {"skinned": seen}

    def _refresh(self, world: World) -> list[Batch]:
        """This frame's batches: members grouped per (model, part, shadows), each batch's
        matrices and palettes rebuilt when a member moved or was posed since."""
        store = world.transforms
        groups: dict[tuple, list[tuple[int, Skeleton, int]]] = defaultdict(list)
        parts = {}
        counts: dict[tuple, int] = {}
        for entity, (_, renderer, skeleton) in world.get_components(
            Transform, MeshRenderer, Skeleton
        ):
            if not renderer.visible:
                continue
            if skeleton.data is not renderer.model.skeleton:
                raise ValueError(
                    f"entity {entity}: its Skeleton is not its model's "
                    f"({renderer.model.source}); make it with Skeleton(model.skeleton)"
                )
            for index in skinned_parts(renderer):
                group = (id(renderer.model), index, renderer.cast_shadows)
                count = counts[group] = counts.get(group, 0) + 1
                key = (*group, (count - 1) // MAX_INSTANCES)
                groups[key].append((store.row_of(entity), skeleton, renderer.atlas_index))
                parts[key] = renderer.model.parts[index]
        fresh: dict[tuple, Batch] = {}
        for key, members in groups.items():
            rows = np.array([m[0] for m in members], dtype=np.int64)
            state = (
                rows.tobytes(),
                tuple(m[1].version for m in members),
                int(store.changed_tick[rows].max()),
            )
            batch, part = self._batches.get(key), parts[key]
            if not _same_members(batch, part, rows):
                batch = Batch(
                    part.mesh,
                    part.material,
                    rows,
                    _IDENTITY,
                    casts_shadows=key[2],
                    lod_mesh=part.lod_mesh,
                )
                self._state.pop(key, None)  # a new batch is built whatever the state
            if self._state.get(key) != state:
                _rebuild(batch, store.world, members)
                self._state[key] = state
            fresh[key] = batch
        self._state = {k: v for k, v in self._state.items() if k in fresh}
        self._batches = fresh
        return list(fresh.values())


def _same_members(batch: Batch | None, part, rows: np.ndarray) -> bool:
    """Whether ``batch`` still draws ``part`` for these rows. Batches are keyed by id() of
    the model, which a new model may reuse once the old one is dropped: without the identity
    test the new model's characters drew the old mesh, and kept it alive."""
    return (
        batch is not None
        and batch.mesh is part.mesh
        and batch.material is part.material
        and batch.lod_mesh is part.lod_mesh
        and np.array_equal(batch.rows, rows)
    )


def _rebuild(batch: Batch, world_matrices: np.ndarray, members: list[tuple]) -> None:
    """Instances (entity matrices, atlas cells, palettes) and bounds from the members
    (transform row, Skeleton, atlas index)."""
    matrices = world_matrices[batch.rows]
    batch.matrices = np.ascontiguousarray(matrices, dtype=np.float32)
    batch.atlas = np.array([m[2] for m in members], dtype=np.float32)
    palettes = np.stack([m[1].palette for m in members])[:, :, :3, :]
    batch.palettes = np.ascontiguousarray(palettes, dtype=np.float32)
    centre, radius = batch.mesh.bounds()
    centres = matrices[:, :3, :3] @ centre + matrices[:, :3, 3]
    scales = np.linalg.norm(matrices[:, :3, :3], axis=1).max(axis=1)
    batch.centre = centres.mean(axis=0).astype(np.float32)
    spread = np.linalg.norm(centres - batch.centre, axis=1) + radius * scales * SKINNED_BOUNDS_SCALE
    batch.radius = float(spread.max())
    batch.version += 1
