"""Hot reload: shaders, textures, models and fonts changed on disk while the game runs.

Files are polled, not watched: a few hundred ``os.stat`` calls a few times a second cost
well under a millisecond, need no thread and no extra dependency, and the App's frame drives
them, so nothing sleeps. What is watched is whatever the game loaded: every file a live
asset came from (:mod:`engine.assets.registry`) and every shader file a program was built
from (``ShaderLibrary.files``). A changed asset is loaded again into the objects made from
it (in place, so materials and components that hold them see the new data); a changed
shader recompiles each program variant built from it, and one that fails keeps the last
good program, with its error logged once and shown on screen until it compiles.

Polling is off unless the world has ``DevSettings(hot_reload=True)`` (``--dev`` on
``python -m game`` and ``engine.view``); ``App.reload()`` and F5 reload what changed at any
time.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from engine.assets import registry
from engine.assets.font import Font
from engine.assets.mesh import Model
from engine.components.animation import Animator, Skeleton
from engine.components.gui import GuiNode, TextLabel
from engine.components.mesh_renderer import MeshRenderer
from engine.errors import EngineError
from engine.frame.gui import TextStyle
from engine.gui.layout import Place
from engine.resources import Viewport
from engine.world import World

if TYPE_CHECKING:
    from engine.render.shaders import ShaderLibrary

log = logging.getLogger("engine")
Stamp = tuple[int, int] | None
RELOAD_KEY = "f5"
ERROR_STYLE = TextStyle(color=(1.0, 0.35, 0.3, 1.0), outline_width=0.15)


@dataclass(slots=True)
class DevSettings:
    """Development switches, read each frame. ``hot_reload``: poll the files the game
    loaded every ``poll_interval`` seconds of wall time and reload what changed (off by
    default: a player's game should not stat files); ``reload_key`` reloads now."""

    hot_reload: bool = False
    poll_interval: float = 0.25
    reload_key: str = RELOAD_KEY


class FileWatcher:
    """Which of the watched files changed (a new time or size, removed, or back) since the
    last look. ``poll`` looks at most once every ``interval`` seconds of the time it is
    given; ``changes`` looks now."""

    def __init__(self, interval: float = 0.25, stamp: Callable[[Path], Stamp] | None = None):
        self.interval = interval
        self._stamp = stamp or registry.file_stamp
        self._stamps: dict[Path, Stamp] = {}
        self._next = -math.inf

    def watch(self, path: Path, stamp: Stamp | bool = True) -> None:
        """Watch ``path`` from ``stamp`` (its stamp when the game read it; True: now), so a
        change made since it was read is seen at the next look. A watched path keeps its
        stamp."""
        if path not in self._stamps:
            self._stamps[path] = self._stamp(path) if stamp is True else stamp

    def forget(self, path: Path) -> None:
        self._stamps.pop(path, None)

    @property
    def paths(self) -> list[Path]:
        return list(self._stamps)

    def due(self, now: float) -> bool:
        """Whether ``interval`` has passed (at ``now``) since the last poll."""
        return now >= self._next

    def poll(self, now: float) -> list[Path]:
        """``changes()`` if ``interval`` has passed since the last poll, else nothing."""
        if not self.due(now):
            return []
        self._next = now + self.interval
        return self.changes()

    def changes(self) -> list[Path]:
        """The watched files whose stamp is not what it was at the last look."""
        changed = []
        for path, old in self._stamps.items():
            new = self._stamp(path)
            if new != old:
                self._stamps[path] = new
                changed.append(path)
        return changed


@dataclass(slots=True)
class ReloadReport:
    """What one reload did: the files loaded again, and why those that failed did."""

    reloaded: list[Path] = field(default_factory=list)
    errors: dict[Path, str] = field(default_factory=dict)


class HotReload:
    """Reloads into a world (models, their skeletons and clips) and a shader library what the
    watcher finds changed, and keeps what failed on screen as a red label until mended."""

    def __init__(self, world: World, shaders: ShaderLibrary | None = None) -> None:
        self.world = world
        self.shaders = shaders
        self.watcher = FileWatcher()
        self.errors: dict[Path, str] = {}  # a file -> why it is not (fully) loaded now
        # Called with each reload's report that loaded something again: for what a game
        # derived from an asset after loading it (the viewer makes every part two-sided).
        self.listeners: list[Callable[[ReloadReport], None]] = []
        self.requested = False  # the reload key was pressed: reload at once, poll or not
        self._label: int | None = None

    def _watch_loaded(self) -> None:
        files: dict[Path, Stamp] = dict(registry.tracked_files())
        if self.shaders is not None:
            files.update(self.shaders.files())
        for path, stamp in files.items():
            self.watcher.watch(path, stamp)
        for path in [p for p in self.watcher.paths if p not in files and p not in self.errors]:
            self.watcher.forget(path)  # nothing loaded from it is alive any more

    def poll(self, now: float, interval: float | None = None) -> ReloadReport:
        """Reload what changed, looking at most every ``interval`` (the watcher's) seconds."""
        if interval is not None:
            self.watcher.interval = interval
        if not self.watcher.due(now):
            return ReloadReport()
        self._watch_loaded()
        return self._reload(self.watcher.poll(now))

    def reload(self) -> ReloadReport:
        """Reload every watched file that changed since it was read, now."""
        self._watch_loaded()
        return self._reload(self.watcher.changes())

    def _reload(self, changed: Iterable[Path]) -> ReloadReport:
        report = ReloadReport()
        changed = list(changed)
        if not changed:
            return report
        shader_files = set(self.shaders.files()) if self.shaders is not None else set()
        shaders = [p for p in changed if p in shader_files]
        for path in (p for p in changed if p not in shader_files):
            self._reload_asset(path, report)
        if shaders:
            self._reload_shaders(shaders, report)
        self._show()
        if report.reloaded:
            for listener in self.listeners:
                listener(report)
        return report

    def _reload_asset(self, path: Path, report: ReloadReport) -> None:
        try:
            done = registry.reload_file(path)
        except (EngineError, OSError, ValueError) as exc:
            self._failed(path, f"{exc} (the last version stays in use)", report)
            return
        self.errors.pop(path, None)
        report.reloaded.append(path)
        models = [(model, before) for model, before in done if isinstance(model, Model)]
        if models:
            self._refresh_models(models)
        fonts = sum(isinstance(obj, Font) for obj, _ in done)
        log.info("reloaded %s (%d object(s), %d font(s))", path, len(done), fonts)

    def _reload_shaders(self, paths: list[Path], report: ReloadReport) -> None:
        assert self.shaders is not None
        failed = self.shaders.reload(set(paths))
        failing = {Path(e.path) for e in self.shaders.errors.values()}
        known = set(self.shaders.files())
        for path in [p for p in self.errors if p in known and p not in failing]:
            del self.errors[path]  # mended (or an include's error, mended by its includer)
        report.reloaded.extend(p for p in paths if p not in failing)
        for error in failed:
            self._failed(Path(error.path), f"{error} (the last good program stays in use)", report)

    def _failed(self, path: Path, message: str, report: ReloadReport) -> None:
        report.errors[path] = message
        if self.errors.get(path) != message:
            log.error("hot reload: %s", message)
        self.errors[path] = message

    def _refresh_models(self, models: list[tuple[Model, Model]]) -> None:
        """Entities drawing a reloaded model: their MeshRenderer given again (the render
        cache rebuilds batches on that), a Skeleton of the old skeleton made for the new one,
        an Animator of the old clips given the new ones, on the clip of the same name."""
        world = self.world
        by_id = {id(model): (model, before) for model, before in models}
        for entity, renderer in world.get_component(MeshRenderer):
            if id(renderer.model) not in by_id:
                continue
            model, before = by_id[id(renderer.model)]
            world.add_component(entity, renderer)
            skeleton = world.try_component(entity, Skeleton)
            fresh = model.skeleton
            if skeleton is not None and fresh is not None and skeleton.data is before.skeleton:
                world.add_component(entity, Skeleton(fresh))
            animator = world.try_component(entity, Animator)
            if animator is not None and model.animations and _same(animator.clips, before):
                world.add_component(entity, _animator_for(animator, model))

    def _show(self) -> None:
        """The errors as a red label at the top left (on top of the game's GUI), or none."""
        world = self.world
        text = "\n".join(f"hot reload: {message}" for message in self.errors.values())
        if self._label is not None and not world.entity_exists(self._label):
            self._label = None
        if not text:
            if self._label is not None:
                world.delete_entity(self._label)
                self._label = None
            return
        if self._label is None:
            self._label = world.create_entity(
                GuiNode(Place(8, 8, "100% - 16", "50%"), order=1e9),
                TextLabel(text, size_px=16.0, style=ERROR_STYLE),
            )
        label = world.component(self._label, TextLabel)
        label.text = text
        viewport = world.try_resource(Viewport)
        label.max_width = max(float(viewport.width) - 16.0, 64.0) if viewport else None

    @property
    def label(self) -> int | None:
        """The entity showing the errors (None while there are none)."""
        return self._label


def _same(clips, before: Model) -> bool:
    """Whether an Animator plays the clips ``before`` had (it keeps them as a tuple)."""
    old = before.animations
    return len(clips) == len(old) and all(a is b for a, b in zip(clips, old, strict=True))


def _animator_for(old: Animator, model: Model) -> Animator:
    names = [clip.name for clip in model.animations]
    current = old.clip if isinstance(old.clip, str) else _clip_name(old)
    clip: str | int = current if current in names else 0
    fields = {f.name: getattr(old, f.name) for f in dataclasses.fields(old) if f.init}
    fields.update(clips=model.animations, clip=clip, fade_from=None, fade_duration=0.0)
    return Animator(**fields)


def _clip_name(animator: Animator) -> Any:
    clips = animator.clips
    index = animator.clip
    return clips[index].name if isinstance(index, int) and 0 <= index < len(clips) else None
