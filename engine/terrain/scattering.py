"""Scattering: N places on a terrain by seed, kept or refused by slope, height and blend map.

Candidates are drawn in vectorised rounds from a seeded generator and filtered all at once, so
the same seed and rule give the same places every run. Trees keep off cliffs with
``max_slope`` and out of the lake with ``min_height`` or by avoiding the lake bed's channel.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from engine.assets.mesh import Model
from engine.components.mesh_renderer import MeshRenderer
from engine.components.terrain import LAYER_NAMES, Terrain
from engine.terrain.queries import blend_weights_at, height_at, normal_at
from engine.world import World

_ROUNDS = 16
Where = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True, slots=True)
class ScatterRule:
    """Where things may stand. Layers are named as in LAYER_NAMES (background, red, green,
    blue): ``on`` needs each named layer's blend weight >= ``min_weight``; ``avoid`` needs each
    named layer's weight < ``max_avoid_weight``. ``margin`` keeps away from the terrain's edge.
    """

    max_slope: float = 90.0
    min_slope: float = 0.0
    min_height: float = -math.inf
    max_height: float = math.inf
    on: tuple[str, ...] = ()
    min_weight: float = 0.5
    avoid: tuple[str, ...] = ()
    max_avoid_weight: float = 0.3
    margin: float = 0.0
    where: Where | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not 0.0 <= self.min_slope <= self.max_slope <= 90.0:
            raise ValueError(
                f"slopes must satisfy 0 <= min_slope <= max_slope <= 90, got "
                f"{self.min_slope}, {self.max_slope}"
            )
        if self.min_height > self.max_height:
            raise ValueError(f"min_height {self.min_height} is above max_height {self.max_height}")
        for name in (*self.on, *self.avoid):
            if name not in LAYER_NAMES:
                raise ValueError(f"unknown blend layer {name!r}; expected one of {LAYER_NAMES}")
        if not (0.0 <= self.min_weight <= 1.0 and 0.0 <= self.max_avoid_weight <= 1.0):
            raise ValueError("blend weights must lie in [0, 1]")
        if self.margin < 0:
            raise ValueError(f"margin must be >= 0, got {self.margin}")

    def accepts(self, terrain: Terrain, x: np.ndarray, z: np.ndarray) -> np.ndarray:
        """True where the rule lets something stand at world (x, z)."""
        h = height_at(terrain, x, z)
        ny = normal_at(terrain, x, z)[..., 1]
        slope = np.degrees(np.arccos(np.clip(ny, -1.0, 1.0)))
        ok = (h >= self.min_height) & (h <= self.max_height)
        ok &= (slope >= self.min_slope) & (slope <= self.max_slope)
        if self.on or self.avoid:
            weights = blend_weights_at(terrain, x, z)
            for name in self.on:
                ok &= weights[..., LAYER_NAMES.index(name)] >= self.min_weight
            for name in self.avoid:
                ok &= weights[..., LAYER_NAMES.index(name)] < self.max_avoid_weight
        if self.where is not None:
            ok &= np.asarray(self.where(x, z), dtype=bool)
        return ok


@dataclass(slots=True)
class Scatter:
    """Places found: world positions on the ground (N, 3) and the ground normals there."""

    positions: np.ndarray
    normals: np.ndarray

    def __len__(self) -> int:
        return len(self.positions)


def scatter(
    terrain: Terrain, count: int, seed: int = 0, rule: ScatterRule | None = None
) -> Scatter:
    """Up to ``count`` places on ``terrain`` that ``rule`` accepts, the same for the same seed.

    Fewer come back only when the rule leaves too little ground to find them in a few rounds.
    """
    if isinstance(count, bool) or int(count) != count or count < 0:
        raise ValueError(f"count must be a non-negative integer, got {count!r}")
    rule = rule or ScatterRule()
    if 2 * rule.margin >= terrain.size:
        raise ValueError(f"margin {rule.margin} leaves no room on a terrain of {terrain.size}")
    rng = np.random.default_rng(seed)
    ox, oz = terrain.origin
    lo, hi = rule.margin, terrain.size - rule.margin
    found: list[np.ndarray] = []
    total = 0
    for _ in range(_ROUNDS):
        if total >= count:
            break
        batch = max(64, 4 * (count - total))
        x = ox + rng.uniform(lo, hi, batch)
        z = oz + rng.uniform(lo, hi, batch)
        keep = rule.accepts(terrain, x, z)
        points = np.stack([x[keep], z[keep]], axis=1)
        found.append(points)
        total += len(points)
    xz = np.vstack(found)[:count] if found else np.zeros((0, 2))
    y = height_at(terrain, xz[:, 0], xz[:, 1])
    positions = np.stack([xz[:, 0], np.asarray(y, dtype=np.float64), xz[:, 1]], axis=1)
    return Scatter(positions.reshape(-1, 3), normal_at(terrain, xz[:, 0], xz[:, 1]).reshape(-1, 3))


def scatter_entities(
    world: World,
    terrain: Terrain,
    models: Sequence[Model],
    count: int,
    seed: int = 0,
    rule: ScatterRule | None = None,
    scale: tuple[float, float] = (1.0, 1.0),
    sink: float = 0.0,
) -> list[int]:
    """Create up to ``count`` entities standing on ``terrain``: a random model of ``models``,
    yaw and uniform scale in ``scale`` each, their origin ``sink`` below the ground. Made in
    bulk (``World.create_entities``): the same entities as one by one, a tenth of the time."""
    if not models:
        raise ValueError("scatter_entities needs at least one model")
    if not 0 < scale[0] <= scale[1]:
        raise ValueError(f"scale must be (low, high) with 0 < low <= high, got {scale}")
    places = scatter(terrain, count, seed, rule)
    rng = np.random.default_rng([seed, 1])
    n = len(places)
    yaws = rng.uniform(0.0, 2.0 * math.pi, n)
    scales = rng.uniform(scale[0], scale[1], n)
    picks = rng.integers(0, len(models), n)
    positions = places.positions.copy()
    positions[:, 1] -= sink * scales
    half = 0.5 * yaws
    zeros = np.zeros(n)
    rotations = np.stack([zeros, np.sin(half), zeros, np.cos(half)], axis=1)
    renderers = [MeshRenderer(model) for model in models]  # frozen: shared by their instances
    column = [renderers[pick] for pick in picks.tolist()]
    entities = world.create_entities(
        n, column, positions=positions, rotations=rotations, scales=scales
    )
    return entities.tolist()
