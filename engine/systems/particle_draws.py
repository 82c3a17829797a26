"""Particle extraction: each emitter's live particles -> one instanced draw for the frame.

The rows are built in numpy from the emitter's arrays: size and colour from its curves at
each particle's fraction of life, the atlas frame and the blend towards the next. An emitter
whose particles' bounds miss the view is left out; alpha-blended particles are sorted back
to front, and the draws are ordered back to front by their particles' centre. Water
reflections ask again with their own camera, so their order is theirs.
"""

from __future__ import annotations

import math

import numpy as np

from engine.components.particles import Emitter
from engine.frame.builder import FrameBuilder, ViewRequest
from engine.frame.particles import INSTANCE_WIDTH, ParticleDraw
from engine.frame.queue import RenderQueue
from engine.math.frustum import frustum_planes, spheres_visible
from engine.systems.base import ExtractionSystem
from engine.world import World


def particle_rows(emitter: Emitter) -> np.ndarray:
    """The emitter's live particles as instance rows (N, INSTANCE_WIDTH), in birth order."""
    state = emitter.state
    n = state.count
    rows = np.empty((n, INSTANCE_WIDTH), dtype=np.float32)
    if n == 0:
        return rows
    fraction = np.minimum(state.alive("age") / state.alive("life"), 1.0)
    rows[:, 0:3] = state.alive("position")
    rows[:, 3] = state.alive("size") * emitter.size_over_life.at(fraction)[:, 0]
    rows[:, 4] = np.radians(state.alive("rotation"))
    rows[:, 5:9] = emitter.color_over_life.at(fraction)
    frame, blend = atlas_frames(fraction, emitter.frames)
    rows[:, 9] = frame
    rows[:, 10] = blend
    return rows


def atlas_frames(fraction: np.ndarray, frames: int) -> tuple[np.ndarray, np.ndarray]:
    """(frame index, blend towards the next) at life ``fraction``: all ``frames`` play once
    over a life, the last held at the end."""
    position = np.asarray(fraction, dtype=np.float64) * frames
    index = np.minimum(np.floor(position), frames - 1)
    blend = np.where(index >= frames - 1, 0.0, position - index)
    return index, blend


def back_to_front(rows: np.ndarray, eye: np.ndarray) -> np.ndarray:
    """Rows ordered farthest from ``eye`` first."""
    offset = rows[:, 0:3] - np.asarray(eye, dtype=np.float32)
    distance = np.einsum("ij,ij->i", offset, offset)
    return rows[np.argsort(-distance, kind="stable")]


class ParticleRenderSystem(ExtractionSystem):
    """The particles section: one draw per emitter in view."""

    stage = "particle_draws"

    def __init__(self) -> None:
        self._rows: list[tuple[Emitter, np.ndarray, np.ndarray, float]] = []

    def extract(self, world: World, frame: FrameBuilder) -> None:
        self._rows = []
        for _, emitter in world.get_component(Emitter):
            rows = particle_rows(emitter)
            if len(rows) == 0:
                continue
            low, high = rows[:, 0:3].min(axis=0), rows[:, 0:3].max(axis=0)
            centre = (low + high) / 2.0
            radius = float(np.linalg.norm(high - low)) / 2.0 + float(rows[:, 3].max())
            self._rows.append((emitter, rows, centre, radius))
        camera = frame.queue.camera
        planes = frustum_planes(camera.view_projection)
        frame.write(particles=self._draws(planes, camera.position))
        frame.provide_view("particles", self._view)

    def _view(self, view: ViewRequest, main: RenderQueue) -> dict[str, object]:
        return {"particles": self._draws(view.planes, view.camera.position)}

    def _draws(self, planes: np.ndarray, eye: np.ndarray) -> list[ParticleDraw]:
        if not self._rows:
            return []
        centres = np.array([c for _, _, c, _ in self._rows])
        radii = np.array([r for _, _, _, r in self._rows])
        seen = spheres_visible(planes, centres, radii)
        draws = []
        for (emitter, rows, centre, _), visible in zip(self._rows, seen, strict=True):
            if not visible:
                continue
            additive = emitter.blend == "additive"
            ordered = rows if additive else back_to_front(rows, eye)
            distance = math.dist(centre, eye)
            draws.append(
                ParticleDraw(
                    emitter.texture, emitter.atlas, additive, emitter.lit, ordered, distance
                )
            )
        draws.sort(key=lambda d: -d.distance)
        return draws
