"""The frame builder: how extraction systems write the frame's queue, and ask for views.

Each system writes its own sections (:meth:`FrameBuilder.write`); what it wrote reaches the
queue only when it finishes (:meth:`commit`), so a system that fails half-way leaves the
frame without its sections rather than with half of them. Secondary views (a water
reflection) are asked of the builder, which hands the request to every section that can
answer one (batches, terrain, and later particles): the asking system imports none of
their code. Culler view ids come from one namespace, kept across frames, so two views never
share an id.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Hashable
from dataclasses import dataclass

import numpy as np

from engine.frame.queue import Batch, CameraView, RenderQueue
from engine.frame.terrain import TerrainDraws

_SECTIONS = frozenset(f.name for f in dataclasses.fields(RenderQueue)) - {"live_batch_ids"}


@dataclass(frozen=True, slots=True)
class ViewRequest:
    """A secondary view: the camera it draws from, what bounds it (``planes``, (N, 4), the
    frustum and the clip plane; ``culling`` the same frustum as a camera, for sections that
    cull by camera), and how small a thing it may leave out (an instance whose sphere spans
    under ``min_pixels`` at ``pixels_per_radian``)."""

    id: int
    camera: CameraView
    culling: CameraView
    planes: np.ndarray
    clip_plane: np.ndarray
    pixels_per_radian: float = 0.0
    min_pixels: float = 0.0


# Answers a view request with the sections it fills for that view, e.g. {"terrain": ...};
# it is given the main view's queue (for its lights).
ViewProvider = Callable[[ViewRequest, RenderQueue], dict[str, object]]
# Culls instances for a secondary view, as InstanceCuller.cull: (view id, planes, batches, eye,
# pixels per radian, min pixels) -> the batches or sub-batches it sees, nearest first.
InstanceCull = Callable[[int, np.ndarray, list[Batch], np.ndarray, float, float], list[Batch]]


@dataclass(frozen=True, slots=True)
class Instances:
    """Every entity batch in the world (not only those in view) and a culler for secondary
    views: what the batches section shares with the systems after it (shadow casters)."""

    batches: list[Batch]
    cull: InstanceCull

    def joined(self, batches: list[Batch], cull: InstanceCull) -> Instances:
        """These instances and ``batches`` (culled by their owner's ``cull``) as one set:
        how a later system (skinned characters) adds its casters to the frame's."""
        mine = {b.id for b in batches}

        def both(level, planes, wanted, eye, pixels_per_radian, min_pixels) -> list[Batch]:
            ours = [b for b in wanted if b.id in mine]
            theirs = [b for b in wanted if b.id not in mine]
            seen = self.cull(level, planes, theirs, eye, pixels_per_radian, min_pixels)
            if ours:
                seen = seen + cull(level, planes, ours, eye, pixels_per_radian, min_pixels)
                seen.sort(key=lambda b: float(np.sum((b.centre - eye) ** 2)))
            return seen

        return Instances([*self.batches, *batches], both)


# A view not asked for in this many frames is forgotten (its id, and the culler's
# sub-batches for it): a water level whose height changes every frame asks for a new
# view each frame, and each used to stay for good.
STALE_VIEW_FRAMES = 120


class ViewIds:
    """Culler view ids by key (``("shadow", 0)``, ``("water", height_key)``): stable across
    frames, so a view's cached sub-batches survive, and distinct, so views never evict each
    other's. Ids are never reused: a key forgotten by :meth:`end_frame` and asked for
    again gets a new one."""

    def __init__(self) -> None:
        self._ids: dict[Hashable, int] = {}
        self._asked: dict[Hashable, int] = {}  # the frame each key was last asked for
        self._next = 0
        self._frame = 0

    def __call__(self, key: Hashable) -> int:
        self._asked[key] = self._frame
        found = self._ids.get(key)
        if found is None:
            found = self._ids[key] = self._next
            self._next += 1
        return found

    def __len__(self) -> int:
        return len(self._ids)

    def end_frame(self) -> None:
        """Forget the keys not asked for in STALE_VIEW_FRAMES frames."""
        self._frame += 1
        stale = [k for k, f in self._asked.items() if self._frame - f > STALE_VIEW_FRAMES]
        for key in stale:
            del self._ids[key], self._asked[key]


class FrameBuilder:
    """One frame's queue under construction; made by the extraction schedule each frame."""

    def __init__(self, view_ids: ViewIds | None = None) -> None:
        self.queue = RenderQueue()
        self.view_id = view_ids if view_ids is not None else ViewIds()
        self.instances: Instances | None = None
        self._providers: dict[str, ViewProvider] = {}
        self._owners: dict[str, str] = {}
        self._writer = ""
        self._pending: dict[str, object] = {}
        self._pending_live: set[int] = set()
        self._pending_providers: dict[str, ViewProvider] = {}
        self._pending_instances: Instances | None = None

    def begin(self, writer: str) -> None:
        """Start taking writes from the system named ``writer``."""
        self._writer = writer
        self.discard()

    def write(self, **sections: object) -> None:
        """Set sections of the queue (``terrain=draws``); each has one writer a frame."""
        for name, value in sections.items():
            if name not in _SECTIONS:
                raise ValueError(f"{self._writer}: the frame has no section {name!r}")
            owner = self._owners.get(name)
            if owner is not None and owner != self._writer:
                raise ValueError(f"{self._writer}: section {name!r} is written by {owner}")
            self._pending[name] = value

    def keep(self, batches: list[Batch]) -> None:
        """Keep these batches' GPU buffers this frame (drawn by a secondary view, or not in
        view but still in the world)."""
        self._pending_live.update(b.id for b in batches)

    def keep_ids(self, ids: frozenset[int] | set[int]) -> None:
        """:meth:`keep` by the batches' ids (a writer that holds them as a set already)."""
        self._pending_live.update(ids)

    def provide_view(self, section: str, provider: ViewProvider) -> None:
        """Answer secondary views' requests with ``section`` (see :meth:`secondary_view`)."""
        self._pending_providers[section] = provider

    def share_instances(self, instances: Instances) -> None:
        self._pending_instances = instances

    def secondary_view(self, key: Hashable, **request: object) -> RenderQueue:
        """The queue a secondary view draws: the main view's, seen from ``camera`` and
        clipped by ``clip_plane``, each section that answers views filled for it, and no
        shadow maps or water of its own. ``request`` holds ViewRequest's fields but ``id``."""
        view = ViewRequest(id=self.view_id(key), **request)
        sections: dict[str, object] = {"batches": [], "skinned": [], "terrain": TerrainDraws()}
        for provider in self._providers.values():
            sections.update(provider(view, self.queue))
        self.keep([*sections["batches"], *sections["skinned"]])
        return dataclasses.replace(
            self.queue,
            camera=view.camera,
            clip_plane=view.clip_plane,
            shadows=None,
            water=None,
            **sections,
        )

    def commit(self) -> None:
        """What the current system wrote goes into the queue."""
        for name, value in self._pending.items():
            setattr(self.queue, name, value)
            self._owners[name] = self._writer
        self.queue.live_batch_ids |= self._pending_live
        self._providers.update(self._pending_providers)
        if self._pending_instances is not None:
            self.instances = self._pending_instances
        self.discard()

    def discard(self) -> None:
        """Forget what the current system wrote (it failed): the frame goes on without it."""
        self._pending = {}
        self._pending_live = set()
        self._pending_providers = {}
        self._pending_instances = None
