"""Sky extraction: the world's Sky component -> the frame's SkyDraw (plain math, no GL)."""

from __future__ import annotations

import math

import numpy as np

from engine.components.sky import Sky
from engine.frame.builder import FrameBuilder
from engine.frame.queue import SkyDraw
from engine.systems.base import ExtractionSystem
from engine.world import World

# A blend this small is drawn as the first map alone (one cube-map tap instead of two).
MIN_BLEND = 1e-3


def _unit(values) -> np.ndarray:
    v = np.asarray(values, dtype=np.float32).reshape(3)
    return v / max(float(np.linalg.norm(v)), 1e-9)


def pick_maps(weights, count: int) -> tuple[int, int, float]:
    """The two heaviest of ``count`` maps and the share of the second: (first, second, blend).

    Missing or negative weights count as zero; with no weight at all the first map shows.
    """
    w = np.zeros(count)
    given = np.clip(np.asarray(weights, dtype=np.float64).reshape(-1)[:count], 0.0, None)
    w[: len(given)] = given
    if w.sum() <= 0.0:
        w[0] = 1.0
    order = np.argsort(-w, kind="stable")
    first = int(order[0])
    second = int(order[1]) if count > 1 else first
    total = w[first] + w[second]
    blend = float(w[second] / total) if second != first and total > 0 else 0.0
    return first, second, (blend if blend >= MIN_BLEND else 0.0)


def extract_sky(world: World) -> SkyDraw | None:
    """The first Sky entity's draw, or None when the world has no sky (or it has no maps)."""
    found = world.get_component(Sky)
    if not found:
        return None
    sky = found[0][1]
    maps = tuple(sky.maps)
    if not maps:
        return None
    first, second, blend = pick_maps(sky.weights, len(maps))
    return SkyDraw(
        cubemaps=maps,
        first=first,
        second=second,
        blend=blend,
        rotation=math.radians(sky.rotation),
        to_sun=_unit(sky.sun_direction),
        to_moon=_unit(sky.moon_direction),
        sun_disc=np.asarray(sky.sun_disc, dtype=np.float32),
        moon_disc=np.asarray(sky.moon_disc, dtype=np.float32),
        glow=np.asarray(sky.glow, dtype=np.float32),
        overcast=min(max(float(sky.overcast), 0.0), 1.0),
    )


class SkySystem(ExtractionSystem):
    """The sky section: what the dome shows this frame (None without a Sky)."""

    stage = "sky"

    def extract(self, world: World, frame: FrameBuilder) -> None:
        frame.write(sky=extract_sky(world))
