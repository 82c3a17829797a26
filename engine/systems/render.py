"""Render system: the extraction step, world -> RenderQueue, as plain math.

Batches are cached between frames: membership is rebuilt only when MeshRenderers or
Transforms are added or removed, and a batch's instance matrices only when one of its rows
moved since it was built. Entities are grouped per (mesh, material) and per spatial cell, so
a forest spread over the map still culls by region while sharing a draw call per cell.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from engine.components.camera import Camera
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.math.frustum import frustum_planes, spheres_visible
from engine.math.matrices import perspective, view_from_world
from engine.render.queue import Batch, CameraView, RenderQueue
from engine.resources import ActiveCamera, Environment, Viewport
from engine.systems.instance_culling import instance_culler
from engine.systems.lights import assign_lights, gather_lights
from engine.systems.shadow import ShadowPlanner, ShadowSettings
from engine.systems.sky import extract_sky
from engine.systems.terrain import extract_terrain
from engine.systems.water import extract_water
from engine.world import World

DEFAULT_CELL_SIZE = 64.0


class RenderSystem:
    """Builds the frame's RenderQueue; runs once per rendered frame, after the simulation."""

    name = "RenderSystem"

    def __init__(self, cell_size: float = DEFAULT_CELL_SIZE) -> None:
        self.cell_size = cell_size
        self._batches: dict[tuple, Batch] = {}
        self._generations: tuple[int, int] = (-1, -1)
        self.shadow_planner = ShadowPlanner()  # the bench swaps in its naive reference

    def extract(self, world: World) -> RenderQueue:
        camera = camera_view(world)
        self._refresh_membership(world)
        store = world.transforms
        planes = frustum_planes(camera.view_projection)
        batches = list(self._batches.values())
        for batch in batches:
            if batch.built_tick < 0 or store.changed_tick[batch.rows].max() > batch.built_tick:
                _rebuild_instances(batch, store.world, store.tick)
        visible: list[Batch] = []
        if batches:
            centres = np.array([b.centre for b in batches])
            radii = np.array([b.radius for b in batches])
            mask = spheres_visible(planes, centres, radii)
            visible = [b for b, v in zip(batches, mask, strict=True) if v]
            visible.sort(key=lambda b: float(np.sum((b.centre - camera.position) ** 2)))
        env = world.try_resource(Environment) or Environment()
        lights = gather_lights(world, env.ambient)
        assign_lights(visible, lights)
        shadow_settings = world.try_resource(ShadowSettings) or ShadowSettings()
        culler = instance_culler(world)
        culler.retain(batches)
        shadows = self.shadow_planner.plan(
            camera, lights.sun_direction, batches, shadow_settings, culler
        )
        queue = RenderQueue(
            camera=camera,
            lights=lights,
            fog_color=env.fog_color,
            fog_density=env.fog_density,
            fog_gradient=env.fog_gradient,
            batches=visible,
            live_batch_ids={b.id for b in batches},
            culled_batches=len(batches) - len(visible),
            shadows=shadows,
            terrain=extract_terrain(world, camera, lights),
            sky=extract_sky(world),
        )
        if shadows is not None:  # sub-batches drawn only into shadow maps
            queue.live_batch_ids.update(b.id for c in shadows.cascades for b in c.casters)
        queue.water = extract_water(world, queue, batches)
        return queue

    def _refresh_membership(self, world: World) -> None:
        generations = (world.generation(MeshRenderer), world.generation(Transform))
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
            for index, part in enumerate(renderer.model.parts):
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


def camera_view(world: World) -> CameraView:
    """The active camera's matrices; a default camera at the origin when there is none."""
    viewport = world.try_resource(Viewport) or Viewport()
    active = world.try_resource(ActiveCamera)
    entity = active.entity if active else None
    if entity is None:
        found = world.get_components(Transform, Camera)
        entity = found[0][0] if found else None
    if entity is None:
        cam, matrix = Camera(), np.eye(4, dtype=np.float32)
    else:
        t = world.component(entity, Transform)
        cam, matrix = world.component(entity, Camera), t.world_matrix
    return CameraView(
        view=view_from_world(matrix),
        projection=perspective(cam.fov_y, viewport.aspect, cam.near, cam.far),
        position=matrix[:3, 3].astype(np.float32).copy(),
        near=cam.near,
        far=cam.far,
    )
