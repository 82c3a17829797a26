"""Lights for the frame: the sun, every point light, and which of them reach each batch or
terrain chunk (one selection, :func:`nearest_reaching`, for both)."""

from __future__ import annotations

import numpy as np

from engine.components.light import DirectionalLight, PointLight
from engine.components.transform import Transform
from engine.frame.queue import MAX_POINT_LIGHTS, Batch, Lights
from engine.world import World

# A light stops counting where it adds less than this to a white surface (about 1/256).
VISIBLE_LIGHT = 1.0 / 256.0


def light_range(color: np.ndarray, attenuation: np.ndarray) -> np.ndarray:
    """Distance where brightness / (c + l d + q d^2) drops to VISIBLE_LIGHT, per light."""
    brightness = np.max(np.asarray(color, dtype=np.float64).reshape(-1, 3), axis=1)
    c, lin, q = np.asarray(attenuation, dtype=np.float64).reshape(-1, 3).T
    target = brightness / VISIBLE_LIGHT - c  # solve q d^2 + lin d - target = 0
    with np.errstate(divide="ignore", invalid="ignore"):
        quadratic = (-lin + np.sqrt(lin * lin + 4 * q * np.maximum(target, 0))) / (2 * q)
        linear = np.maximum(target, 0) / lin
    d = np.where(q > 1e-9, quadratic, np.where(lin > 1e-9, linear, np.inf))
    return np.where(target > 0, d, 0.0).astype(np.float32)


def gather_lights(world: World, ambient: float) -> Lights:
    """The first sun and all point lights, with their ranges."""
    lights = Lights(ambient=ambient)
    for _, sun in world.get_component(DirectionalLight):
        d = np.asarray(sun.direction, dtype=np.float32)
        lights.sun_direction = d / max(float(np.linalg.norm(d)), 1e-9)
        lights.sun_color = np.asarray(sun.color, dtype=np.float32) * sun.intensity
        break
    points = world.get_components(Transform, PointLight)
    if points:
        lights.point_positions = np.array([t.world_position for _, (t, _) in points], np.float32)
        lights.point_colors = np.array(
            [np.multiply(p.color, p.intensity) for _, (_, p) in points], np.float32
        )
        lights.point_attenuation = np.array([p.attenuation for _, (_, p) in points], np.float32)
        lights.point_range = light_range(lights.point_colors, lights.point_attenuation)
    return lights


def nearest_reaching(gap: np.ndarray, lights: Lights) -> list[np.ndarray]:
    """Per row of ``gap`` (N, lights: how far each of N things is from each point light), the
    nearest MAX_POINT_LIGHTS lights whose range reaches it, nearest first."""
    reaches = gap < lights.point_range[None, :]
    order = np.argsort(np.where(reaches, gap, np.inf), axis=1)[:, :MAX_POINT_LIGHTS]
    return [picked[row[picked]] for row, picked in zip(reaches, order, strict=True)]


def assign_lights(batches: list[Batch], lights: Lights) -> None:
    """Give each batch the nearest point lights whose range reaches its bounding sphere."""
    count = len(lights.point_positions)
    if not batches or count == 0:
        for batch in batches:
            batch.lights = np.zeros(0, np.int64)
        return
    centres = np.array([b.centre for b in batches], dtype=np.float64)
    radii = np.array([b.radius for b in batches], dtype=np.float64)
    gap = (
        np.linalg.norm(centres[:, None, :] - lights.point_positions[None], axis=2) - radii[:, None]
    )
    for batch, picked in zip(batches, nearest_reaching(gap, lights), strict=True):
        batch.lights = picked


def box_lights(lo: np.ndarray, hi: np.ndarray, lights: Lights | None) -> list[np.ndarray]:
    """Per box (``lo``, ``hi``: (N, 3) corners), the nearest point lights whose range
    reaches it."""
    count = 0 if lights is None else len(lights.point_positions)
    if count == 0 or len(lights.point_range) != count:
        return [np.zeros(0, np.int64) for _ in range(len(lo))]
    pos = lights.point_positions.astype(np.float64)
    nearest = np.clip(pos[None, :, :], lo[:, None, :], hi[:, None, :])
    return nearest_reaching(np.linalg.norm(nearest - pos[None], axis=2), lights)
