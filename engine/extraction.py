"""The once-a-frame schedule: extraction systems in FRAME_STAGES order, each timed under its
own name, building the frame's queue through one FrameBuilder.

A failing system is reported once (like a failing simulation system) and the frame goes on
without its sections: what it wrote before failing is discarded, not half-applied.
"""

from __future__ import annotations

import time

from engine.frame.builder import FrameBuilder, ViewIds
from engine.frame.queue import RenderQueue
from engine.schedule import SystemList
from engine.stats import FrameStats
from engine.systems.base import FRAME_STAGES, ExtractionSystem
from engine.systems.batches import BatchSystem
from engine.systems.grass import GrassSystem
from engine.systems.gui import GuiRenderSystem, GuiSystem
from engine.systems.particle_draws import ParticleRenderSystem
from engine.systems.post import PostSystem
from engine.systems.previews import PreviewSystem
from engine.systems.shadow import ShadowSystem
from engine.systems.skinned import SkinnedSystem
from engine.systems.sky import SkySystem
from engine.systems.terrain import TerrainSystem
from engine.systems.view import ViewSystem
from engine.systems.water import WaterSystem
from engine.world import World


class ExtractionSchedule(SystemList[ExtractionSystem]):
    """Frame-rate systems; :meth:`run_input` before the fixed steps, :meth:`run` after."""

    kind = ExtractionSystem
    stages = FRAME_STAGES

    def __init__(self, systems: list[ExtractionSystem] | None = None) -> None:
        super().__init__()
        self.view_ids = ViewIds()  # kept across frames: a view keeps its culler id
        self._frame: FrameBuilder | None = None
        for system in systems or ():
            self.add(system)

    def run_input(self, world: World, stats: FrameStats | None = None, catch: bool = False) -> None:
        """The "input" stage: before the frame's fixed steps."""
        self._frame = None  # a failed input stage leaves no half-built frame behind
        frame = FrameBuilder(self.view_ids)
        self._run(world, frame, stats, catch, only_input=True)
        self._frame = frame

    def run(
        self, world: World, stats: FrameStats | None = None, catch: bool = False
    ) -> RenderQueue:
        """Every stage after "input": the frame's queue. Without ``catch`` errors propagate
        (tests); with it, a failing system is reported once and skipped."""
        frame = self._frame if self._frame is not None else FrameBuilder(self.view_ids)
        self._frame = None
        self._run(world, frame, stats, catch, only_input=False)
        self.view_ids.end_frame()
        return frame.queue

    def _run(self, world, frame: FrameBuilder, stats, catch: bool, only_input: bool) -> None:
        for system in self.systems:
            if (system.stage == "input") != only_input:
                continue
            start = time.perf_counter()
            frame.begin(system.name)
            try:
                system.extract(world, frame)
                frame.commit()
            except Exception as exc:
                frame.discard()
                if not catch:
                    raise
                self.report(system, exc, stats)
            if stats is not None:
                stats.systems_ms[system.name].append((time.perf_counter() - start) * 1000)


def default_extraction() -> ExtractionSchedule:
    """The engine's own frame systems: GUI input, view, batches, skinned, terrain, sky,
    particles, shadows, water, the GUI's layers and its preview windows."""
    return ExtractionSchedule(
        [
            GuiSystem(),
            ViewSystem(),
            PostSystem(),
            BatchSystem(),
            SkinnedSystem(),
            TerrainSystem(),
            GrassSystem(),
            SkySystem(),
            ParticleRenderSystem(),
            ShadowSystem(),
            WaterSystem(),
            GuiRenderSystem(),
            PreviewSystem(),
        ]
    )
