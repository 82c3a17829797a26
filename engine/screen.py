"""The engine's one screen convention, conversions where another one meets it, and projecting
world points to the screen and back.

Screen pixels, everywhere (``Input.mouse_x``/``mouse_y``, ``app.pick``, the GUI's rects,
``world_to_screen``): framebuffer pixels of the output (the Viewport's size), x from the
left edge, y down from the top edge, so (0, 0) is the top-left corner and (width, height)
the bottom-right. It is how the GUI lays out, how images and screenshots store their rows,
and how most toolkits (and xdotool, Godot, the browser) count; only OpenGL and pyglet count
y up from the bottom, and they meet the engine in two places, both converted here:
the window's events (:func:`from_gl`) and clip space (:func:`to_ndc`, :func:`from_ndc`).
"""

from __future__ import annotations

import numpy as np

from engine.resources import Viewport
from engine.world import World

Point = tuple[float, float, float] | np.ndarray


def from_gl(x: float, y: float, height: float) -> tuple[float, float]:
    """A position counted up from the bottom (pyglet, ``glReadPixels``) as screen pixels
    (down from the top) of a frame ``height`` pixels high; its own inverse."""
    return float(x), float(height) - float(y)


def to_gl(x: float, y: float, height: float) -> tuple[float, float]:
    """Screen pixels as a position counted up from the bottom (the inverse of :func:`from_gl`)."""
    return from_gl(x, y, height)


def to_ndc(
    x: float | np.ndarray, y: float | np.ndarray, width: float, height: float
) -> tuple[np.ndarray, np.ndarray]:
    """Screen pixels as normalised device coordinates (-1..1, y up, as clip space counts)."""
    return 2.0 * np.asarray(x) / width - 1.0, 1.0 - 2.0 * np.asarray(y) / height


def from_ndc(
    ndc_x: float | np.ndarray, ndc_y: float | np.ndarray, width: float, height: float
) -> tuple[np.ndarray, np.ndarray]:
    """Normalised device coordinates as screen pixels (the inverse of :func:`to_ndc`)."""
    return (np.asarray(ndc_x) + 1.0) * width / 2.0, (1.0 - np.asarray(ndc_y)) * height / 2.0


def world_to_screen(world: World, point: Point, camera: int | None = None) -> np.ndarray:
    """Where world ``point`` (3,) or points (N, 3) appear on the screen, seen from
    ``camera`` (by default the active one) at the Viewport's size: screen pixels (2,) or
    (N, 2), NaN for a point behind the camera. A point outside the frame gives pixels
    outside 0..width, 0..height."""
    from engine.cameras import active_camera
    from engine.systems.view import camera_view

    if camera is None:
        camera = active_camera(world)[0]
    if camera is None:
        raise ValueError("no camera to project through: app.set_camera(entity) first")
    world.transforms.update()  # the camera as of now, even before the first frame
    view = camera_view(world, camera)
    matrix = view.projection.astype(np.float64) @ view.view.astype(np.float64)
    points = np.asarray(point, dtype=np.float64)
    flat = points.reshape(-1, 3)
    clip = np.column_stack([flat, np.ones(len(flat))]) @ matrix.T
    w = clip[:, 3]
    ahead = w > 1e-9
    safe = np.where(ahead, w, 1.0)
    viewport = world.try_resource(Viewport) or Viewport()
    sx, sy = from_ndc(clip[:, 0] / safe, clip[:, 1] / safe, viewport.width, viewport.height)
    screen = np.column_stack([sx, sy])
    screen[~ahead] = np.nan
    return screen.reshape((*points.shape[:-1], 2))


def screen_to_world(
    world: World, x: float, y: float, distance: float, camera: int | None = None
) -> np.ndarray:
    """The world point ``distance`` from the camera's eye along the ray through screen
    pixel (``x``, ``y``): the inverse of :func:`world_to_screen` given the point's distance
    (``engine.picking.screen_ray`` gives the ray itself, ``app.pick`` what it meets)."""
    from engine.picking.rays import screen_ray

    origin, direction = screen_ray(world, x, y, camera)
    return origin + direction * float(distance)
