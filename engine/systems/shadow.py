"""Shadow planning as plain math: cascade splits, light boxes fitted to the view, casters.

Each cascade's box is the bounding sphere of its slice of the camera frustum, seen from the
sun: a sphere's size does not change when the camera turns, and its centre is snapped to
whole shadow-map texels in light space, so shadow edges stay still while the camera moves.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from engine.frame.builder import FrameBuilder
from engine.frame.queue import Batch, CameraView, ShadowCascade, ShadowFrame
from engine.math.frustum import frustum_planes
from engine.math.matrices import orthographic
from engine.systems.base import ExtractionSystem
from engine.world import World

MAX_CASCADES = 4
# Slack (texels) between a box and its slice: the box moves in steps of this many texels,
# and only once its slice drifts out, so a walking or turning camera redraws a map every so
# often. Far cascades, costly to redraw (every tree in a wide box), get more slack.
SNAP_TEXELS = 16
FAR_SNAP_TEXELS = 48
# How far towards the sun a box reaches beyond its slice, so casters outside the view
# (a tree behind the camera, a hill) still throw their shadow into it.
CASTER_REACH = 80.0
# A held box is refitted once its slice comes nearer its rim than this: receivers must not
# sample past the map's edge (filter taps and normal offset reach 3 texels).
HELD_MARGIN_TEXELS = 4
TALLEST_CASTER = 15.0  # metres: trees; whose shadow moving by a texel means a redraw
# Picks a cascade's casters instance by instance: (cascade index, its box's planes, batches).
CascadeCull = Callable[[int, np.ndarray, list[Batch]], list[Batch]]


@dataclass(slots=True)
class ShadowSettings:
    """Resource: shadow quality and cost knobs; ``enabled`` can be flipped at run time."""

    enabled: bool = True
    map_size: int = 1024
    distance: float = 60.0
    cascades: int = 2
    split_lambda: float = 0.7
    filter_taps: int | None = None  # 1, 4 or 9; None: the renderer's choice (1 on a CPU)
    fade: float = 0.15  # last fraction of ``distance`` over which shadows fade out
    # Batches wholly this far away receive per vertex: their triangles are a few pixels
    # across there, where per-pixel taps cost a CPU rasteriser several times their pixels.
    vertex_distance: float = 30.0

    def __post_init__(self) -> None:
        if not 1 <= self.cascades <= MAX_CASCADES:
            raise ValueError(f"shadow cascades must be 1..{MAX_CASCADES}, got {self.cascades}")
        if self.map_size < 16 or self.distance <= 0:
            raise ValueError("shadow map_size must be >= 16 and distance positive")
        if self.filter_taps not in (None, 1, 4, 9):
            raise ValueError("shadow filter_taps must be 1, 4 or 9")
        if not self.vertex_distance >= 0:
            raise ValueError("shadow vertex_distance must be >= 0")


def cascade_splits(near: float, distance: float, count: int, blend: float) -> np.ndarray:
    """Split depths (count + 1 values from ``near`` to ``distance``): a blend of logarithmic
    (sharp near the eye) and uniform (even far away) spacing."""
    i = np.arange(count + 1) / count
    log = near * (distance / near) ** i
    uniform = near + (distance - near) * i
    return blend * log + (1 - blend) * uniform


def light_rotation(direction: np.ndarray) -> np.ndarray:
    """World -> light space rotation (4x4) looking along ``direction``; no translation, so
    snapping in light space is snapping to a fixed world grid."""
    forward = np.asarray(direction, dtype=np.float64)
    forward = forward / np.linalg.norm(forward)
    up = np.array([0.0, 1.0, 0.0]) if abs(forward[1]) < 0.99 else np.array([0.0, 0.0, 1.0])
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = right, true_up, -forward
    return m


def fit_sphere(
    centre: np.ndarray, radius: float, rotation: np.ndarray, map_size: int, snap_texels: int
) -> tuple[np.ndarray, float]:
    """Orthographic light matrix (and its texel size) around a sphere, snapped to texels.

    The box's centre moves in steps of ``snap_texels`` texels (x, y and depth), inside a
    margin of that many texels, so when it moves, shadow edges land on the same texel grid
    (no shimmering).
    """
    radius = steady_radius(radius)
    texel = 2.0 * radius / (map_size - 2 * snap_texels)
    half = radius + snap_texels * texel  # = texel * map_size / 2
    step = snap_texels * texel
    light_centre = (rotation @ np.append(centre, 1.0))[:3]
    light_centre = np.round(light_centre / step) * step
    x, y, z = light_centre
    projection = orthographic(
        x - half, x + half, y - half, y + half, -(z + half + CASTER_REACH), -(z - half)
    )
    return (projection.astype(np.float64) @ rotation).astype(np.float32), texel


def steady_radius(radius: float) -> float:
    """The radius a box is sized for: rounded up to 1/16 m."""
    return math.ceil(radius * 16.0) / 16.0


def box_holds(view_projection: np.ndarray, centre: np.ndarray, radius: float, margin: float):
    """Whether a cascade's box holds the sphere with ``margin`` (clip units) to spare in x and
    y: receivers sample a cascade without checking its bounds, so whatever its depth range
    selects must lie inside, filter taps included."""
    m = view_projection.astype(np.float64)
    clip = m[:3, :3] @ centre + m[:3, 3]
    scale = np.linalg.norm(m[:3, :3], axis=1)
    reach = radius * scale + np.array([margin, margin, 0.0])
    return bool(np.all(np.abs(clip) + reach <= 1.0))


def _box_touches(view_projection: np.ndarray, batches: list[Batch]) -> list[Batch]:
    """Batches whose bounding sphere overlaps the cascade's box (in its clip space)."""
    if not batches:
        return []
    centres = np.array([b.centre for b in batches], dtype=np.float64)
    radii = np.array([b.radius for b in batches], dtype=np.float64)
    clip = centres @ view_projection[:3, :3].T.astype(np.float64) + view_projection[:3, 3]
    scale = np.abs(np.diag(view_projection[:3, :3] @ view_projection[:3, :3].T)) ** 0.5
    reach = radii[:, None] * scale[None, :]
    inside = np.all(np.abs(clip) <= 1.0 + reach, axis=1)
    return [b for b, keep in zip(batches, inside, strict=True) if keep]


def sun_step(texel: float, sun: np.ndarray, map_size: int) -> float:
    """How far (radians) the sun may turn before a cascade with ``texel`` must be redrawn.

    A turn of d moves the shadow of something h tall by about h * d / sin(elevation)^2 on
    the ground, so the tallest casters' shadows move by one texel at texel * sin^2 / h; and
    never less than a texel's angle at the box's rim (2 / map_size), below which a low sun
    would redraw every frame.
    """
    elevation_sin = max(-float(sun[1]), 0.0)
    return max(2.0 / map_size, texel * elevation_sin**2 / TALLEST_CASTER)


def casts_shadows(settings: ShadowSettings, sun_direction: np.ndarray) -> bool:
    """Whether the sun casts shadows this frame: they are on, and it is above the horizon
    (by a little: at the horizon every shadow would stretch without end)."""
    return settings.enabled and sun_direction[1] < -0.02


@dataclass(slots=True)
class _HeldBox:
    """A cascade's box as last fitted, and what it was fitted for."""

    matrix: np.ndarray
    texel: float
    radius: float
    sun: np.ndarray
    map_size: int


class ShadowPlanner:
    """Plans each frame's cascades, holding back changes too small or too far to see.

    Each cascade keeps its box while its region of the view stays inside (receivers sample
    with the same matrix, so shadows stay correct) and until the sun has turned far enough
    to move a shadow by one of its texels (:func:`sun_step`), so a day/night cycle redraws
    the coarse far maps less often than the near one; then it is refitted and redrawn.
    """

    def __init__(self) -> None:
        self._held: list[_HeldBox] = []
        self._picked: dict[int, tuple[tuple, list[Batch]]] = {}

    def plan(
        self,
        camera: CameraView,
        sun_direction: np.ndarray,
        casters: list[Batch],
        settings: ShadowSettings,
        cull: CascadeCull | None = None,
    ) -> ShadowFrame | None:
        """Cascades for this frame, or None when shadows are off or the sun is down.

        With ``cull``, casters are picked instance by instance (sub-batches), so the near
        cascade draws the few trees around the camera, not every batch its box touches.
        """
        if not casts_shadows(settings, sun_direction):
            self._held = []
            return None
        sun = np.asarray(sun_direction, dtype=np.float64)
        sun = sun / np.linalg.norm(sun)
        if len(self._held) != settings.cascades or self._held[0].map_size != settings.map_size:
            self._held = []
        distance = min(settings.distance, camera.far)
        splits = cascade_splits(camera.near, distance, settings.cascades, settings.split_lambda)
        still = [b for b in casters if b.casts_shadows and b.palettes is None]
        moving = [b for b in casters if b.casts_shadows and b.palettes is not None]
        world_state = tuple((b.id, b.version) for b in still)
        cascades = []
        for index, (near, far) in enumerate(itertools.pairwise(splits)):
            box = self._box(index, camera, float(far), sun, settings)
            touching = self._casters(index, box.matrix, still, world_state, cull)
            movers = _pick(index, box.matrix, moving, cull) if moving else []
            cascades.append(
                ShadowCascade(box.matrix, float(near), float(far), box.texel, touching, movers)
            )
        return ShadowFrame(
            cascades=cascades,
            map_size=settings.map_size,
            distance=distance,
            fade=settings.fade,
            filter_taps=settings.filter_taps,
            vertex_distance=settings.vertex_distance,
        )

    def _casters(
        self,
        index: int,
        view_projection: np.ndarray,
        casters: list[Batch],
        world_state: tuple,
        cull: CascadeCull | None,
    ) -> list[Batch]:
        """What cascade ``index`` draws; the last answer while its box and the batches stay
        the same (most frames, boxes being snapped), since culling costs Python per batch."""
        key = (view_projection.tobytes(), world_state)
        held = self._picked.get(index)
        if held is not None and held[0] == key:
            return held[1]
        picked = _pick(index, view_projection, casters, cull)
        self._picked[index] = (key, picked)
        return picked

    def _box(self, index, camera, far, sun, settings) -> _HeldBox:
        """Receivers pick cascades by distance from the eye, so each cascade's box is fitted
        round the ball of radius ``far`` about the eye: that holds every pixel it is picked
        for, is tighter than the sphere round the view's slice on a wide screen (10.7 m
        against 13.7 m for the demo's near cascade), and does not move as the camera turns,
        so turning never redraws a map."""
        centre, radius = np.asarray(camera.position, dtype=np.float64), far
        if index < len(self._held):
            held = self._held[index]
            margin = 2.0 * HELD_MARGIN_TEXELS / settings.map_size
            turned = math.acos(min(float(np.dot(sun, held.sun)), 1.0))
            if (
                held.radius == steady_radius(radius)
                and turned <= sun_step(held.texel, sun, settings.map_size)
                and box_holds(held.matrix, centre, radius, margin)
            ):
                return held
        snap = SNAP_TEXELS if index == 0 else FAR_SNAP_TEXELS
        matrix, texel = fit_sphere(centre, radius, light_rotation(sun), settings.map_size, snap)
        box = _HeldBox(matrix, texel, steady_radius(radius), sun, settings.map_size)
        if index < len(self._held):
            self._held[index] = box
        else:
            self._held.append(box)
        return box


class ShadowSystem(ExtractionSystem):
    """The shadows section: the sun's cascades and what each draws, planned by ``planner``
    (which holds boxes between frames; swap it for another planner, or remove the system
    to render without shadows). Reads ShadowSettings, the view's sun, and every batch."""

    stage = "shadow"

    def __init__(self, planner: ShadowPlanner | None = None) -> None:
        self.planner = planner or ShadowPlanner()

    def extract(self, world: World, frame: FrameBuilder) -> None:
        settings = world.try_resource(ShadowSettings) or ShadowSettings()
        instances = frame.instances
        casters = instances.batches if instances is not None else []
        eye = np.zeros(3)

        def cull(index: int, planes: np.ndarray, batches: list[Batch]) -> list[Batch]:
            return instances.cull(frame.view_id(("shadow", index)), planes, batches, eye, 0, 0)

        queue = frame.queue
        shadows = self.planner.plan(
            queue.camera,
            queue.lights.sun_direction,
            casters,
            settings,
            cull if instances is not None else None,
        )
        frame.write(shadows=shadows)
        if shadows is not None:  # sub-batches drawn only into shadow maps
            for cascade in shadows.cascades:
                frame.keep([*cascade.casters, *cascade.movers])


def _pick(
    index: int, view_projection: np.ndarray, casters: list[Batch], cull: CascadeCull | None
) -> list[Batch]:
    """The casters (or sub-batches) cascade ``index``'s box touches."""
    if cull is None:
        return _box_touches(view_projection, casters)
    return cull(index, frustum_planes(view_projection), casters)


def plan_shadows(
    camera: CameraView, sun_direction: np.ndarray, casters: list[Batch], settings: ShadowSettings
) -> ShadowFrame | None:
    """A one-off plan with nothing held back (for tests and tools)."""
    return ShadowPlanner().plan(camera, sun_direction, casters, settings)
