"""BatchSystem: the frame's entity batches, world -> the queue's batches section.

Batches are cached between frames: membership is rebuilt only when MeshRenderers or
Transforms are added or removed, and a batch's instance matrices only when one of its rows
moved since it was built. Entities are grouped per (mesh, material) and per spatial cell, so
a forest spread over the map still culls by region while sharing a draw call per cell.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Hashable
from dataclasses import dataclass, replace

import numpy as np

from engine.assets.mesh import MeshData
from engine.assets.simplify import stand_in_for
from engine.batching.detail import split_by_detail
from engine.batching.instance_culling import InstanceCuller
from engine.batching.merge import DrawMerger, Piece
from engine.components.animation import Skeleton
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform
from engine.frame.builder import STALE_VIEW_FRAMES, FrameBuilder, Instances, ViewRequest
from engine.frame.queue import Batch, RenderQueue
from engine.lights import assign_lights
from engine.math.frustum import frustum_planes, spheres_visible
from engine.quality import QualitySettings
from engine.resources import Viewport
from engine.systems.base import ExtractionSystem
from engine.systems.shadow import ShadowSettings
from engine.systems.skinned import skinned_parts
from engine.world import World

DEFAULT_CELL_SIZE = 64.0
_IDENTITY = np.eye(4, dtype=np.float32)


class BatchSystem(ExtractionSystem):
    """The batches section: the world's MeshRenderers grouped into instanced batches (kept
    between frames), those in the camera's frustum nearest first, each with the point
    lights that reach it. It owns the instance culler that secondary views cull with, and
    shares every batch with the systems after it (shadow casters are not all in view)."""

    stage = "batches"

    def __init__(self, cell_size: float = DEFAULT_CELL_SIZE, auto_lod: bool = True) -> None:
        self.cell_size = cell_size
        self.auto_lod = auto_lod  # give parts without a LOD stand-in one of their own
        self._auto_lods: dict[int, tuple[MeshData, MeshData | None]] = {}
        self.culler = InstanceCuller()
        self._batches: dict[tuple, Batch] = {}
        self._generations: tuple[int, int, int] = (-1, -1, -1)
        self._members: tuple[bytes, bytes] | None = None  # drawn entities and their rows
        self._mergers: dict[Hashable, tuple[DrawMerger, int]] = {}  # view -> (merger, frame)
        self._flat: _Flat | None = None  # every batch's rows and bounds, per membership
        self._joined = True  # membership changed since the culler last retained
        self._lit: set[int] = set()  # ids of the batches the main view gave lights this frame

    def extract(self, world: World, frame: FrameBuilder) -> None:
        camera = frame.queue.camera
        self._refresh_membership(world)
        store = world.transforms
        batches = list(self._batches.values())
        flat = self._rebuilt(batches, store)
        planes = frustum_planes(camera.view_projection)
        visible = _in_view(planes, camera.position, batches, flat)
        viewport = world.try_resource(Viewport) or Viewport()
        size = (viewport.width, viewport.height)
        screen = (camera.view_projection, float(camera.projection[1, 1]), size)
        quality = world.try_resource(QualitySettings) or QualitySettings()
        pieces, impostors = split_by_detail(
            self.culler, visible, camera.position, quality, planes=planes, screen=screen
        )
        assign_lights(visible, frame.queue.lights)
        self._lit = {b.id for b in visible}
        lights = len(frame.queue.lights.point_positions)
        drawn = self._merged("main", pieces, camera.position, world, lights)
        self.culler.retain(batches, changed=self._joined)
        self._joined = False
        frame.write(batches=drawn, impostors=impostors, culled_batches=len(batches) - len(visible))
        frame.keep_ids(flat.ids)
        frame.keep(drawn)
        frame.share_instances(Instances(batches, self.culler.cull))
        frame.provide_view("batches", lambda view, main: self._view_batches(view, main, world))

    def _view_batches(
        self, view: ViewRequest, main: RenderQueue, world: World
    ) -> dict[str, object]:
        """What a secondary view sees: its instances one by one (a reflection's narrow
        frustum would take whole forests through a batch's wide sphere), those past the
        impostor distance from its eye as impostors, the rest merged, with stand-ins where
        the pieces are past the LOD distance. Both distances shrink with the view's pixels
        against the main view's (a thing in a quarter-size reflection looks as big as it
        would four times as far away), and nothing cross-fades (dithering a view that small
        shows as noise, and each fading instance would be drawn twice)."""
        batches = list(self._batches.values())
        eye = view.camera.position
        near = _in_view(view.planes, eye, batches, self._flat)
        assign_lights([b for b in near if b.id not in self._lit], main.lights)
        quality = world.try_resource(QualitySettings) or QualitySettings()
        viewport = world.try_resource(Viewport) or Viewport()
        main_pixels = 0.5 * float(main.camera.projection[1, 1]) * viewport.height
        ratio = min(view.pixels_per_radian / main_pixels, 1.0) if view.pixels_per_radian else 1.0
        quality = replace(
            quality,
            lod_distance=quality.lod_distance * ratio,
            impostor_distance=quality.impostor_distance * ratio,
            lod_fade_fraction=0.0,
        )
        pieces, impostors = split_by_detail(
            self.culler,
            near,
            eye,
            quality,
            lods=False,
            planes=view.planes,
            one_by_one=(view.pixels_per_radian, view.min_pixels),
        )
        for piece in pieces:
            if piece.batch.lod_mesh is not None and piece.batch.palettes is None:
                piece.gap = piece.gap if piece.gap is not None else piece.batch.gap_to(eye)
                piece.far = piece.gap > quality.lod_distance
        return {
            "batches": self._merged(view.id, pieces, eye, world, len(main.lights.point_positions)),
            "impostors": impostors,
            "culled_batches": len(batches) - len(near),
        }

    def _merged(
        self, view: Hashable, pieces: list[Piece], eye, world: World, lights: int
    ) -> list[Batch]:
        """What the view draws of ``pieces``, merged (engine.batching.merge) by its own
        merger (``lights``: the scene's point lights); mergers of views not seen for a while
        go."""
        frame = self.culler.frame
        held = self._mergers.get(view)
        merger = DrawMerger() if held is None else held[0]
        self._mergers[view] = (merger, frame)
        for key in [k for k, (_, f) in self._mergers.items() if frame - f > STALE_VIEW_FRAMES]:
            del self._mergers[key]
        settings = world.try_resource(ShadowSettings) or ShadowSettings()
        return merger.merge(self.culler, pieces, eye, settings.vertex_distance, lights)

    def _rebuilt(self, batches: list[Batch], store) -> _Flat:
        """Every batch's arrays, with the instances of those never built or with a member
        moved since they were rebuilt: one gather and one reduction over every batch's rows
        find them."""
        flat = self._flat
        if flat is None:
            flat = self._flat = _Flat.of(batches)
        if batches:
            latest = np.maximum.reduceat(store.changed_tick[flat.rows], flat.starts)
            for i in np.flatnonzero((flat.built < 0) | (latest > flat.built)).tolist():
                batch = batches[i]
                _rebuild_instances(batch, store.world, store.tick)
                flat.built[i], flat.centres[i], flat.radii[i] = (
                    batch.built_tick,
                    batch.centre,
                    batch.radius,
                )
        return flat

    def _refresh_membership(self, world: World) -> None:
        generations = (
            world.generation(MeshRenderer),
            world.generation(Transform),
            world.generation(Skeleton),
        )
        if generations == self._generations:
            return
        last, self._generations = self._generations, generations
        members = self._members_and_rows(world)
        if (generations[0], generations[2]) == (last[0], last[2]) and members == self._members:
            return  # Transforms came or went on entities that draw nothing (a one-shot sound)
        self._members = members
        self._flat = None
        self._joined = True
        fresh: dict[tuple, Batch] = {}
        for key, (part, rows, atlas) in _groups(world, self.cell_size).items():
            old = self._batches.get(key)
            lod = self._stand_in(part)
            if _same_batch(old, part, lod, rows, atlas):
                fresh[key] = old
                continue
            fresh[key] = Batch(
                part.mesh,
                part.material,
                rows,
                part.matrix,
                atlas=atlas,
                casts_shadows=key[3],
                lod_mesh=lod,
            )
        self._batches = fresh
        used = {id(b.mesh) for b in fresh.values()}
        self._auto_lods = {k: v for k, v in self._auto_lods.items() if k in used}

    @staticmethod
    def _members_and_rows(world: World) -> tuple[bytes, bytes]:
        """The drawn entities and their transform rows, as compared across a Transform
        generation move: ~1 ms for the demo's forest, where regrouping it costs ~10."""
        members = sorted(world.entities_with(MeshRenderer, Transform))
        return np.array(members, np.int64).tobytes(), world.transforms.rows_of(members).tobytes()

    def _stand_in(self, part) -> MeshData | None:
        """The part's own LOD stand-in, or one made for it (engine.assets.simplify), once
        per mesh."""
        if part.lod_mesh is not None or not self.auto_lod:
            return part.lod_mesh
        held = self._auto_lods.get(id(part.mesh))
        if held is None or held[0] is not part.mesh:
            held = (part.mesh, stand_in_for(part.mesh, part.material))
            self._auto_lods[id(part.mesh)] = held
        return held[1]


def _groups(world: World, cell_size: float) -> dict[tuple, tuple[object, np.ndarray, np.ndarray]]:
    """Every visible MeshRenderer's parts grouped per (model, part index, cell, shadows): the
    part and its members' transform rows (ascending) and atlas indices.

    Vectorised, so 100,000 instances cost tens of milliseconds, not Python per entity:
    entities are grouped by their MeshRenderer's look (model, atlas cell, shadows, visible;
    found once per distinct MeshRenderer object, one for all instances placed in bulk),
    whether they hold a Skeleton (the SkinnedSystem draws their posed parts) and their cell,
    in numpy.
    """
    entities = world.entities_with(Transform, MeshRenderer)
    if not entities:
        return {}
    store = world.transforms
    count = len(entities)
    renderers = world.components_of(entities, MeshRenderer)
    rows = store.rows_of(entities)
    ids = np.fromiter(map(id, renderers), dtype=np.int64, count=count)
    unique_ids, first, inverse = np.unique(ids, return_index=True, return_inverse=True)
    looks: dict[tuple, int] = {}
    look_renderers: list[MeshRenderer] = []
    look_of = np.empty(len(unique_ids), dtype=np.int64)
    for u, index in enumerate(first.tolist()):
        r = renderers[index]
        look = (id(r.model), r.atlas_index, r.cast_shadows, r.visible)
        found = looks.get(look)
        if found is None:
            found = looks[look] = len(look_renderers)
            look_renderers.append(r)
        look_of[u] = found
    group = look_of[inverse.reshape(-1)] * 2
    skinned = world.entities_with(Transform, MeshRenderer, Skeleton)
    if skinned:
        group += np.isin(np.array(entities, dtype=np.int64), skinned)
    pos = store.position[rows].astype(np.float64)  # cells centred on the origin
    cx = np.floor(pos[:, 0] / cell_size + 0.5).astype(np.int64)
    cz = np.floor(pos[:, 2] / cell_size + 0.5).astype(np.int64)
    order = np.lexsort((rows, cz, cx, group))
    keys = np.stack([group[order], cx[order], cz[order]], axis=1)
    starts = np.flatnonzero(np.r_[True, np.any(keys[1:] != keys[:-1], axis=1)])
    ends = np.r_[starts[1:], count]
    sorted_rows = rows[order]
    chunks: dict[tuple, list[tuple[np.ndarray, int]]] = defaultdict(list)
    parts: dict[tuple, object] = {}
    for start, end in zip(starts.tolist(), ends.tolist(), strict=True):
        g, x, z = keys[start].tolist()
        renderer = look_renderers[g // 2]
        if not renderer.visible:
            continue
        posed = set(skinned_parts(renderer)) if g % 2 else ()
        members = sorted_rows[start:end]
        for index, part in enumerate(renderer.model.parts):
            if index in posed:  # the SkinnedSystem draws it
                continue
            key = (id(renderer.model), index, (x, z), renderer.cast_shadows)
            chunks[key].append((members, renderer.atlas_index))
            parts[key] = part
    out: dict[tuple, tuple[object, np.ndarray, np.ndarray]] = {}
    for key, pieces in chunks.items():
        if len(pieces) == 1:
            members, atlas_index = pieces[0]
            atlas = np.full(len(members), atlas_index, dtype=np.float32)
        else:  # looks that differ only by atlas cell share a batch
            members = np.concatenate([m for m, _ in pieces])
            atlas = np.concatenate([np.full(len(m), a, np.float32) for m, a in pieces])
            by_row = np.argsort(members, kind="stable")
            members, atlas = members[by_row], atlas[by_row]
        out[key] = (parts[key], members, atlas)
    return out


@dataclass(slots=True)
class _Flat:
    """Every batch's rows (with each batch's start), built tick and bounding sphere as
    arrays, and their ids: made when membership changes, updated where a batch is rebuilt,
    so a frame's tests over hundreds of batches are numpy, not Python a batch."""

    rows: np.ndarray
    starts: np.ndarray
    built: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    ids: frozenset[int]

    @classmethod
    def of(cls, batches: list[Batch]) -> _Flat:
        counts = [len(b.rows) for b in batches]
        return cls(
            rows=np.concatenate([b.rows for b in batches]) if batches else np.zeros(0, np.int64),
            starts=np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64),
            built=np.array([b.built_tick for b in batches], np.int64),
            centres=np.array([b.centre for b in batches], np.float64).reshape(-1, 3),
            radii=np.array([b.radius for b in batches], np.float64),
            ids=frozenset(b.id for b in batches),
        )


def _in_view(planes: np.ndarray, eye, batches: list[Batch], flat: _Flat) -> list[Batch]:
    """The batches whose sphere meets ``planes`` (a frustum), nearest ``eye`` first."""
    if not batches:
        return []
    mask = spheres_visible(planes, flat.centres, flat.radii)
    offsets = flat.centres - np.asarray(eye, np.float64)
    distance = np.einsum("ni,ni->n", offsets, offsets)
    picked = np.flatnonzero(mask)
    return [batches[i] for i in picked[np.argsort(distance[picked], kind="stable")].tolist()]


def _same_batch(old: Batch | None, part, lod, rows: np.ndarray, atlas: np.ndarray) -> bool:
    return (
        old is not None
        and old.mesh is part.mesh
        and old.lod_mesh is lod
        and old.material is part.material
        and np.array_equal(old.rows, rows)
        and np.array_equal(old.atlas, atlas)
    )


def _rebuild_instances(batch: Batch, world_matrices: np.ndarray, tick: int) -> None:
    """The batch's instance matrices (world @ part) and bounding sphere, as one matrix
    product over all its instances (4x4 per instance as rows of one (N*4, 4) array)."""
    n = len(batch.rows)
    flat = world_matrices[batch.rows].reshape(n * 4, 4)
    part = batch.part_matrix
    if not np.array_equal(part, _IDENTITY):
        flat = flat @ part
    matrices = flat.reshape(n, 4, 4)
    batch.matrices = np.ascontiguousarray(matrices, dtype=np.float32)
    centre, radius = batch.mesh.bounds()
    centres = (flat @ np.append(centre, 1.0).astype(flat.dtype)).reshape(n, 4)[:, :3]
    basis = matrices[:, :3, :3]
    scales = np.sqrt(np.einsum("nij,nij->nj", basis, basis).max(axis=1))
    batch.centre = centres.mean(axis=0).astype(np.float32)
    batch.radius = float((np.linalg.norm(centres - batch.centre, axis=1) + radius * scales).max())
    batch.built_tick = tick
    batch.version += 1
