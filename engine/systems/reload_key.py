"""The hot-reload key: F5 (``DevSettings.reload_key``) asks the App for a reload."""

from __future__ import annotations

from typing import TYPE_CHECKING

from engine.reload import DevSettings, HotReload
from engine.resources import Input
from engine.systems.base import ExtractionSystem
from engine.world import World

if TYPE_CHECKING:
    from engine.frame.builder import FrameBuilder


class ReloadKey(ExtractionSystem):
    """Reads ``DevSettings.reload_key`` (F5) with the rest of the frame's input and asks
    for a reload (``HotReload.requested``): the App does it once the fixed steps are done,
    as it holds the shaders, which systems never touch."""

    stage = "input"

    def __init__(self, hot_reload: HotReload) -> None:
        self.hot_reload = hot_reload

    def extract(self, world: World, frame: FrameBuilder) -> None:
        dev = world.try_resource(DevSettings)
        inp = world.try_resource(Input)
        if dev is not None and dev.hot_reload and inp is not None:
            self.hot_reload.requested |= dev.reload_key in inp.keys_pressed
