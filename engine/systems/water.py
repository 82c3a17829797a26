"""Water as plain math: the mirrored camera, clip planes, Fresnel, wave drift, and extraction.

The reflection is the scene above the surface seen by a camera mirrored below it: at
``y' = 2h - y`` with its pitch inverted. That camera's image is the true mirror image
upside down, so the surface shader samples it with the screen's y flipped. Only the part of
the screen the water covers is needed: its rectangle (padded for the waves) becomes the
reflection's scissor and a tighter frustum, so batches and terrain chunks outside it are
not drawn at all. Every tile at one height shares the reflection.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, replace

import numpy as np

from engine.components.water import WaterSurface
from engine.frame.builder import FrameBuilder
from engine.frame.queue import CameraView, RenderQueue
from engine.frame.water import WaterFrame, WaterLevel, WaterTile, height_key
from engine.math.frustum import boxes_visible, frustum_planes
from engine.quality import QualitySettings
from engine.resources import Clock, Viewport
from engine.systems.base import ExtractionSystem
from engine.world import World

# The clip planes keep a little beyond the surface, so the waves' distortion at the shore
# finds the ground continuing instead of a gap (the clear colour) along the waterline.
CLIP_OFFSET = 0.08
WATER_F0 = 0.02  # Fresnel reflectance of water looking straight down (Schlick's R0)
SCREEN_MARGIN = 0.02  # extra NDC around the water's rectangle beyond its waves' distortion
REFRACTION_MODES = ("copy", "pass")


@dataclass(slots=True)
class WaterSettings:
    """Resource: what the water costs. Framebuffer sizes are fractions of the main target.

    ``reflection_scale`` sizes the reflection per axis; ``refraction`` "copy" takes the
    refraction from the main pass (colour and depth copied before the water is drawn),
    "pass" draws it as a separate scene at ``refraction_scale``. Instances whose bounding
    sphere would span fewer than ``reflection_min_pixels`` pixels of the reflection are
    left out of it.
    """

    enabled: bool = True
    reflection_scale: float = 0.25
    refraction: str = "copy"
    refraction_scale: float = 0.5
    reflection_min_pixels: float = 2.0

    def __post_init__(self) -> None:
        for name in ("reflection_scale", "refraction_scale"):
            value = getattr(self, name)
            if not 0.0 < value <= 1.0:
                raise ValueError(f"water {name} must be in (0, 1], got {value}")
        if self.refraction not in REFRACTION_MODES:
            raise ValueError(f"water refraction must be one of {REFRACTION_MODES}")
        if self.reflection_min_pixels < 0:
            raise ValueError("water reflection_min_pixels must be >= 0")


# the math the shader and the passes share


def reflection_matrix(height: float) -> np.ndarray:
    """World -> world mirror in the plane y = height."""
    m = np.eye(4)
    m[1, 1], m[1, 3] = -1.0, 2.0 * height
    return m


_FLIP_Y = np.diag([1.0, -1.0, 1.0, 1.0])


def mirrored_camera(camera: CameraView, height: float) -> CameraView:
    """The camera mirrored below the plane y = ``height``: at y' = 2h - y, pitch inverted.

    Its view is flip_y @ view @ mirror: a proper rotation (two reflections), so triangles
    keep their winding, and its image is the mirror image upside down.
    """
    view = _FLIP_Y @ np.asarray(camera.view, np.float64) @ reflection_matrix(height)
    position = np.asarray(camera.position, np.float32).copy()
    position[1] = 2.0 * height - position[1]
    return CameraView(
        view=view.astype(np.float32),
        projection=camera.projection,
        position=position,
        near=camera.near,
        far=camera.far,
    )


def camera_pitch(view: np.ndarray) -> float:
    """Degrees above the horizon the camera of ``view`` looks (its -Z axis)."""
    forward = -np.asarray(view, np.float64)[2, :3]
    return math.degrees(math.asin(max(-1.0, min(1.0, forward[1] / np.linalg.norm(forward)))))


def reflection_clip_plane(height: float, offset: float = CLIP_OFFSET) -> np.ndarray:
    """Keeps what is above the surface (y > height - offset): (0, 1, 0, -height + offset)."""
    return np.array([0.0, 1.0, 0.0, -height + offset], dtype=np.float32)


def refraction_clip_plane(height: float, offset: float = CLIP_OFFSET) -> np.ndarray:
    """Keeps what is below the surface (y < height + offset): (0, -1, 0, height + offset)."""
    return np.array([0.0, -1.0, 0.0, height + offset], dtype=np.float32)


def fresnel(cos_theta, f0: float = WATER_F0):
    """Share of light reflected (Schlick): ``f0`` looking straight down (cos 1), 1 at grazing
    angles (cos 0). water.vert computes the same per vertex, for the flat surface; the
    fragment shader ripples it to first order with the waves' slope."""
    c = np.clip(np.abs(np.asarray(cos_theta, dtype=np.float64)), 0.0, 1.0)
    m = 1.0 - c
    return f0 + (1.0 - f0) * (m * m) * (m * m) * m


def wave_offset(speed: float, time: float) -> float:
    """How far (in map repeats, 0-1) the wave maps have drifted after ``time`` seconds."""
    return float((speed * time) % 1.0)


def water_tile(surface: WaterSurface) -> WaterTile:
    """What the passes draw of ``surface``, copied: the frame holds no live component."""
    return WaterTile(**{f.name: getattr(surface, f.name) for f in dataclasses.fields(WaterTile)})


def group_by_height(tiles: list[WaterSurface]) -> list[tuple[float, list[WaterSurface]]]:
    """Tiles grouped by height (to HEIGHT_QUANTUM), lowest first: one reflection per group."""
    groups: dict[int, list[WaterSurface]] = {}
    for tile in tiles:
        groups.setdefault(height_key(tile.height), []).append(tile)
    return [(members[0].height, members) for _, members in sorted(groups.items())]


def tile_corners(tile: WaterSurface) -> np.ndarray:
    """(4, 3) world corners of a tile, counter-clockwise seen from above."""
    x, z = tile.centre
    r = tile.size / 2.0
    return np.array(
        [[x - r, tile.height, z - r], [x - r, tile.height, z + r],
         [x + r, tile.height, z + r], [x + r, tile.height, z - r]],
    )  # fmt: skip


def screen_rect(view_projection: np.ndarray, corners: np.ndarray):
    """NDC rectangle (x0, y0, x1, y1) that a convex polygon covers, clamped to the screen,
    or None when it lies wholly behind the camera or off screen."""
    clip = np.c_[corners, np.ones(len(corners))] @ np.asarray(view_projection, np.float64).T
    kept = _clip_near(clip)
    if len(kept) == 0:
        return None
    ndc = kept[:, :2] / kept[:, 3:4]
    lo, hi = np.clip(ndc.min(axis=0), -1, 1), np.clip(ndc.max(axis=0), -1, 1)
    if np.any(hi <= lo):
        return None
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def _clip_near(points: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman against the near plane (z + w >= 0) in clip space."""
    out = []
    count = len(points)
    for i in range(count):
        a, b = points[i], points[(i + 1) % count]
        da, db = a[2] + a[3], b[2] + b[3]
        if da >= 0:
            out.append(a)
        if (da >= 0) != (db >= 0):
            out.append(a + (b - a) * (da / (da - db)))
    return np.array(out).reshape(-1, 4)


def rect_projection(rect: tuple[float, float, float, float]) -> np.ndarray:
    """NDC -> NDC map taking ``rect`` to the whole screen: left of a projection, it gives
    the frustum of that part of the screen alone."""
    x0, y0, x1, y1 = rect
    m = np.eye(4)
    m[0, 0], m[0, 3] = 2.0 / (x1 - x0), -(x1 + x0) / (x1 - x0)
    m[1, 1], m[1, 3] = 2.0 / (y1 - y0), -(y1 + y0) / (y1 - y0)
    return m


def _union(rects: list[tuple[float, ...]], pad: float) -> tuple[float, float, float, float]:
    r = np.array(rects)
    lo = np.clip(r[:, :2].min(axis=0) - pad, -1, 1)
    hi = np.clip(r[:, 2:].max(axis=0) + pad, -1, 1)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


# extraction


class WaterSystem(ExtractionSystem):
    """The water section: visible tiles by height, and each height's reflection, a
    secondary view asked of the frame builder (the batches and terrain that the mirrored
    camera sees above the surface; none where ``QualitySettings.water_reflections`` is off,
    and the water is shaded without); None when no water is in view, so no water pass
    works."""

    stage = "water"

    def extract(self, world: World, frame: FrameBuilder) -> None:
        frame.write(water=self._water(world, frame))

    def _water(self, world: World, frame: FrameBuilder) -> WaterFrame | None:
        tiles = [tile for _, tile in world.get_component(WaterSurface)]
        settings = world.try_resource(WaterSettings) or WaterSettings()
        if not tiles or not settings.enabled:
            return None
        queue = frame.queue
        view_projection = queue.camera.view_projection
        planes = frustum_planes(view_projection)
        clock = world.try_resource(Clock)
        time = clock.time if clock is not None else 0.0
        quality = world.try_resource(QualitySettings) or QualitySettings()
        levels = []
        for height, members in group_by_height(tiles):
            seen, rects, offsets = [], [], []
            for tile in members:
                rect = _tile_rect(planes, view_projection, tile)
                if rect is not None:
                    seen.append(water_tile(tile))
                    rects.append(rect)
                    offsets.append(wave_offset(tile.wave_speed, time))
            if not seen:
                continue
            pad = SCREEN_MARGIN + 2.0 * max(t.wave_strength for t in seen)
            level = WaterLevel(
                height=height,
                tiles=seen,
                screen_rect=_union(rects, pad),
                wave_offset=np.array(offsets, np.float32),
            )
            if quality.water_reflections and queue.camera.position[1] > height:
                level.reflection = reflection_queue(world, frame, level, settings)
            # Drawn in "pass" mode, or where the main target's depth cannot be copied.
            level.refraction = replace(queue, clip_plane=refraction_clip_plane(height))
            levels.append(level)
        if not levels:
            return None
        return WaterFrame(
            levels=levels,
            reflection_scale=settings.reflection_scale,
            refraction=settings.refraction,
            refraction_scale=settings.refraction_scale,
        )


def _tile_rect(planes: np.ndarray, view_projection: np.ndarray, tile: WaterSurface):
    corners = tile_corners(tile)
    lo, hi = corners.min(axis=0) - 0.05, corners.max(axis=0) + 0.05
    if not boxes_visible(planes, lo, hi)[0]:
        return None
    return screen_rect(view_projection, corners)


def reflection_queue(
    world: World, frame: FrameBuilder, level: WaterLevel, settings: WaterSettings
) -> RenderQueue:
    """What the mirrored camera draws for ``level``: what lies inside the frustum of the
    water's part of the screen and above the surface, big enough to see at the
    reflection's size; no shadows, no water."""
    camera = mirrored_camera(frame.queue.camera, level.height)
    x0, y0, x1, y1 = level.screen_rect
    narrow = rect_projection((x0, -y1, x1, -y0)) @ np.asarray(camera.projection, np.float64)
    clip = reflection_clip_plane(level.height)
    viewport = world.try_resource(Viewport) or Viewport()
    pixels_per_radian = float(camera.projection[1, 1]) * viewport.height * settings.reflection_scale
    return frame.secondary_view(
        ("water", height_key(level.height)),
        camera=camera,
        culling=replace(camera, projection=narrow.astype(np.float32)),
        planes=np.vstack([frustum_planes(narrow @ camera.view), clip.astype(np.float64)]),
        clip_plane=clip,
        pixels_per_radian=0.5 * pixels_per_radian,
        min_pixels=settings.reflection_min_pixels,
    )
