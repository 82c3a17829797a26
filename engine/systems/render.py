"""Render system: the frame's entity batches, world -> the queue's batches section.

Batches are cached between frames: membership is rebuilt only when MeshRenderers or
Transforms are added or removed, and a batch's instance matrices only when one of its rows
moved since it was built. Entities are grouped per (mesh, material) and per spatial cell, so
a forest spread over the map still culls by region while sharing a draw call per cell.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from engine.components.animation import Skeleton
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.frame.builder import FrameBuilder, Instances, ViewRequest
from engine.frame.queue import Batch, CameraView, RenderQueue
from engine.math.frustum import frustum_planes, spheres_visible
from engine.systems.base import ExtractionSystem
from engine.systems.instance_culling import InstanceCuller
from engine.systems.lights import assign_lights
from engine.systems.skinned import skinned_parts
from engine.world import World

DEFAULT_CELL_SIZE = 64.0


class RenderSystem(ExtractionSystem):
    """The batches section: the world's MeshRenderers grouped into instanced batches (kept
    between frames), those in the camera's frustum nearest first, each with the point
    lights that reach it. It owns the instance culler that secondary views cull with, and
    shares every batch with the systems after it (shadow casters are not all in view)."""

    stage = "batches"

    def __init__(self, cell_size: float = DEFAULT_CELL_SIZE) -> None:
        self.cell_size = cell_size
        self.culler = InstanceCuller()
        self._batches: dict[tuple, Batch] = {}
        self._generations: tuple[int, int] = (-1, -1)

    def extract(self, world: World, frame: FrameBuilder) -> None:
        camera = frame.queue.camera
        self._refresh_membership(world)
        store = world.transforms
        batches = list(self._batches.values())
        for batch in batches:
            if batch.built_tick < 0 or store.changed_tick[batch.rows].max() > batch.built_tick:
                _rebuild_instances(batch, store.world, store.tick)
        visible = _in_view(camera, batches)
        assign_lights(visible, frame.queue.lights)
        self.culler.retain(batches)
        frame.write(batches=visible, culled_batches=len(batches) - len(visible))
        frame.keep(batches)
        frame.share_instances(Instances(batches, self.culler.cull))
        frame.provide_view("batches", self._view_batches)

    def _view_batches(self, view: ViewRequest, main: RenderQueue) -> dict[str, object]:
        """What a secondary view sees: its instances one by one (a reflection's narrow
        frustum would take whole forests through a batch's wide sphere)."""
        batches = list(self._batches.values())
        seen = self.culler.cull(
            view.id,
            view.planes,
            batches,
            view.camera.position,
            view.pixels_per_radian,
            view.min_pixels,
        )
        lit = {b.id for b in main.batches}
        assign_lights([b for b in seen if b.id not in lit], main.lights)
        return {"batches": seen, "culled_batches": len(batches) - len(seen)}

    def _refresh_membership(self, world: World) -> None:
        generations = (
            world.generation(MeshRenderer),
            world.generation(Transform),
            world.generation(Skeleton),
        )
        if generations == self._generations:
            return
        self._generations = generations
        store = world.transforms
        groups: dict[tuple, list[tuple[int, int]]] = defaultdict(list)
        casts: dict[tuple, bool] = {}
        parts: dict[tuple, tuple] = {}
        for entity, (_, renderer) in world.get_components(Transform, MeshRenderer):
            if not renderer.visible:
                continue
            row = store.row_of(entity)
            pos = store.position[row]
            cell = _cell(pos, self.cell_size)
            posed = set(skinned_parts(renderer)) if world.has_component(entity, Skeleton) else ()
            for index, part in enumerate(renderer.model.parts):
                if index in posed:  # the SkinnedSystem draws it
                    continue
                key = (id(renderer.model), index, cell, renderer.cast_shadows)
                groups[key].append((row, renderer.atlas_index))
                parts[key] = part
                casts[key] = renderer.cast_shadows
        fresh: dict[tuple, Batch] = {}
        for key, members in groups.items():
            rows = np.array([m[0] for m in members], dtype=np.int64)
            atlas = np.array([m[1] for m in members], dtype=np.float32)
            old = self._batches.get(key)
            part = parts[key]
            if _same_batch(old, part, rows, atlas):
                fresh[key] = old
                continue
            fresh[key] = Batch(
                part.mesh,
                part.material,
                rows,
                part.matrix,
                atlas=atlas,
                casts_shadows=casts[key],
                lod_mesh=part.lod_mesh,
            )
        self._batches = fresh


def _in_view(camera: CameraView, batches: list[Batch]) -> list[Batch]:
    """The batches whose sphere meets the camera's frustum, nearest first."""
    if not batches:
        return []
    centres = np.array([b.centre for b in batches])
    radii = np.array([b.radius for b in batches])
    mask = spheres_visible(frustum_planes(camera.view_projection), centres, radii)
    visible = [b for b, v in zip(batches, mask, strict=True) if v]
    visible.sort(key=lambda b: float(np.sum((b.centre - camera.position) ** 2)))
    return visible


def _cell(position: np.ndarray, size: float) -> tuple[int, int]:
    """Grid cell of a position; cells are centred on the origin so small scenes share one."""
    return (math.floor(position[0] / size + 0.5), math.floor(position[2] / size + 0.5))


def _same_batch(old: Batch | None, part, rows: np.ndarray, atlas: np.ndarray) -> bool:
    return (
        old is not None
        and old.mesh is part.mesh
        and old.lod_mesh is part.lod_mesh
        and old.material is part.material
        and np.array_equal(old.rows, rows)
        and np.array_equal(old.atlas, atlas)
    )


def _rebuild_instances(batch: Batch, world_matrices: np.ndarray, tick: int) -> None:
    matrices = world_matrices[batch.rows] @ batch.part_matrix
    batch.matrices = np.ascontiguousarray(matrices, dtype=np.float32)
    centre, radius = batch.mesh.bounds()
    centres = (matrices[:, :3, :3] @ centre) + matrices[:, :3, 3]
    scales = np.linalg.norm(matrices[:, :3, :3], axis=1).max(axis=1)
    batch.centre = centres.mean(axis=0).astype(np.float32)
    batch.radius = float((np.linalg.norm(centres - batch.centre, axis=1) + radius * scales).max())
    batch.built_tick = tick
    batch.version += 1
