"""The post system: the frame's post section (engine.frame.post) from the world's
QualitySettings and its TimeOfDay, which colour grading follows."""

from __future__ import annotations

from engine.frame.builder import FrameBuilder
from engine.frame.post import PostSettings
from engine.quality import QualitySettings
from engine.resources import TimeOfDay
from engine.systems.base import ExtractionSystem
from engine.world import World


class PostSystem(ExtractionSystem):
    """Writes ``post``, read each frame (a setting switched on draws from the next frame)."""

    stage = "view"

    def extract(self, world: World, frame: FrameBuilder) -> None:
        quality = world.try_resource(QualitySettings) or QualitySettings()
        time = world.try_resource(TimeOfDay)
        frame.write(post=PostSettings.of(quality, None if time is None else time.hours))
