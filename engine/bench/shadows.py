"""``shadows``: what shadows cost a frame, off against the scene's own settings, one cascade,
and a naive reference (one map round the whole scene), A/B in interleaved blocks of one App."""

from __future__ import annotations

import dataclasses
import statistics
import time
from collections.abc import Callable, Sequence

import numpy as np

from engine.app import App
from engine.bench.core import BLOCK_FRAMES, median_difference
from engine.bench.scene import scene_app
from engine.components.terrain import Terrain
from engine.frame.queue import Batch, CameraView, ShadowCascade, ShadowFrame
from engine.stats import FrameStats
from engine.systems.shadow import (
    ShadowPlanner,
    ShadowSettings,
    ShadowSystem,
    casts_shadows,
    fit_sphere,
    light_rotation,
)

# What the shadows benchmark compares, each against shadows off: the scene's own settings
# (or the defaults), a single cascade, and the naive reference the budget is set against.
SHADOW_VARIANTS = ("off", "default", "one_cascade", "naive")
NAIVE_MAP_SIZE = 2048


class WholeScenePlanner(ShadowPlanner):
    """The naive reference for shadows: one map whose box holds the whole scene (every batch,
    and the ``terrains``), fitted to nothing the camera does, redrawn every frame (with
    :meth:`ShadowPass.invalidate`), and sampled per pixel by everything that receives."""

    def __init__(self, terrains: Sequence[Terrain] = ()) -> None:
        super().__init__()
        self._terrains = [_terrain_sphere(t) for t in terrains]

    def plan(
        self,
        camera: CameraView,
        sun_direction: np.ndarray,
        casters: list[Batch],
        settings: ShadowSettings,
        cull: object = None,
    ) -> ShadowFrame | None:
        if not casts_shadows(settings, sun_direction):
            return None
        spheres = [(np.asarray(b.centre, np.float64), float(b.radius)) for b in casters]
        spheres += self._terrains
        if not spheres:
            return None
        centres = np.array([c for c, _ in spheres])
        radii = np.array([r for _, r in spheres])
        centre = (centres.min(axis=0) + centres.max(axis=0)) / 2.0
        radius = float(np.max(np.linalg.norm(centres - centre, axis=1) + radii))
        sun = np.asarray(sun_direction, dtype=np.float64)
        rotation = light_rotation(sun / np.linalg.norm(sun))
        matrix, texel = fit_sphere(centre, radius, rotation, settings.map_size, 1)
        distance = min(settings.distance, camera.far)
        shadow_casters = [b for b in casters if b.casts_shadows]
        cascade = ShadowCascade(matrix, camera.near, distance, texel, shadow_casters)
        return ShadowFrame(
            cascades=[cascade],
            map_size=settings.map_size,
            distance=distance,
            fade=settings.fade,
            filter_taps=settings.filter_taps,
        )


def _terrain_sphere(terrain: Terrain) -> tuple[np.ndarray, float]:
    """A sphere round a terrain's box."""
    heights = np.asarray(terrain.heights)
    ox, oz = terrain.origin
    lo = np.array([ox, float(heights.min()), oz])
    hi = np.array([ox + terrain.size, float(heights.max()), oz + terrain.size])
    return (lo + hi) / 2.0, float(np.linalg.norm(hi - lo)) / 2.0


def run_shadows(
    size: tuple[int, int],
    blocks: int,
    build: Callable[[App], object] | None = None,
    moving: bool = False,
) -> dict:
    """Frame-time medians with shadows off, on, and with one cascade, measured in one App
    in interleaved blocks, so a host whose speed drifts (a shared machine) shifts all three
    alike; and the cost of each setting as its difference from off, both as a difference of
    medians and as the median over blocks of each block's difference (which a drift within
    the run moves less)."""
    app = scene_app(size, build, moving)
    try:
        own = app.world.try_resource(ShadowSettings) or ShadowSettings()
        settings = {
            "off": dataclasses.replace(own, enabled=False),
            "default": own,
            "one_cascade": dataclasses.replace(own, cascades=1),
            "naive": dataclasses.replace(own, cascades=1, map_size=NAIVE_MAP_SIZE),
        }
        terrains = [t for _, t in app.world.get_component(Terrain)]
        # Swapped through the App's schedule: the engine's own system keeps its held boxes.
        systems = {"naive": ShadowSystem(WholeScenePlanner(terrains))}
        engine_system = app.get_system(ShadowSystem)
        shadow_pass = app.renderer.pass_named("shadow")
        times: dict[str, list[float]] = {name: [] for name in SHADOW_VARIANTS}
        block_means: dict[str, list[float]] = {name: [] for name in SHADOW_VARIANTS}
        block_cpu: dict[str, list[float]] = {name: [] for name in SHADOW_VARIANTS}
        for _ in range(blocks):
            for name in SHADOW_VARIANTS:
                app.world.set_resource(settings[name])
                app.replace_system(systems.get(name, engine_system))
                app.run(1)  # the switch's own frame: maps redrawn, variants compiled
                app.stats = FrameStats()
                cpu_start = time.process_time()
                for _ in range(BLOCK_FRAMES):
                    if name == "naive":
                        shadow_pass.invalidate()
                    app.run(1)
                block_cpu[name].append((time.process_time() - cpu_start) * 1000 / BLOCK_FRAMES)
                times[name].extend(app.stats.frame_ms)
                block_means[name].append(statistics.fmean(app.stats.frame_ms))
    finally:
        app.close()
    medians = {name: statistics.median(values) for name, values in times.items()}
    cpu = {name: statistics.median(values) for name, values in block_cpu.items()}
    result = {
        "size": list(size),
        "frames_per_variant": blocks * BLOCK_FRAMES,
        "frame_ms": medians,
        "cost_ms": {name: medians[name] - medians["off"] for name in SHADOW_VARIANTS[1:]},
        "paired_cost_ms": {
            name: median_difference(block_means[name], block_means["off"])
            for name in SHADOW_VARIANTS[1:]
        },
        "cpu_ms": cpu,
        "cpu_cost_ms": {name: cpu[name] - cpu["off"] for name in SHADOW_VARIANTS[1:]},
    }
    result["share_of_naive"] = share_of_naive(result)
    return result


def share_of_naive(result: dict) -> dict[str, float]:
    """Each setting's paired cost as a share of the naive reference's: the figure to hold
    against a budget given beside a naive cost, since a shared host's speed moves both."""
    naive = result["paired_cost_ms"]["naive"]
    return {
        name: cost / naive if naive > 0 else float("nan")
        for name, cost in result["paired_cost_ms"].items()
    }


SHADOW_COLUMNS = (
    "shadows",
    "frame_ms median",
    "cost_ms",
    "paired cost_ms",
    "cpu_ms (all threads)",
    "cpu cost_ms",
    "of naive",
)


def shadow_rows(result: dict) -> list[tuple[str, ...]]:
    """The shadows benchmark as table rows: off, then each setting with its costs."""
    ms, cpu = result["frame_ms"], result["cpu_ms"]
    rows = [("off", f"{ms['off']:.2f}", "", "", f"{cpu['off']:.2f}", "", "")]
    shares = result["share_of_naive"]
    for name in SHADOW_VARIANTS[1:]:
        costs = (result["cost_ms"][name], result["paired_cost_ms"][name])
        rows.append(
            (
                name,
                f"{ms[name]:.2f}",
                *(f"{c:+.2f}" for c in costs),
                f"{cpu[name]:.2f}",
                f"{result['cpu_cost_ms'][name]:+.2f}",
                f"{shares[name]:.0%}",
            )
        )
    return rows
