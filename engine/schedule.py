"""An ordered list of systems: by stage, stable within one; found, removed or replaced by
type or name; a failing one reported once. Shared by the fixed-step SimulationSchedule and the
once-a-frame extraction schedule, so both rates behave alike."""

from __future__ import annotations

import logging
from typing import Generic, TypeVar

from engine.lookup import label, matches
from engine.stats import FrameStats
from engine.systems.base import ExtractionSystem, System, stage_index

log = logging.getLogger("engine")

S = TypeVar("S", System, ExtractionSystem)
# A system named by its type, its name, or itself.
Which = type | str | System | ExtractionSystem


class SystemList(Generic[S]):
    """Systems in their declared stage order (``stages``)."""

    kind: type = System
    stages: tuple[str, ...] = ()

    def __init__(self) -> None:
        self.systems: list[S] = []
        self._failed: set[str] = set()

    def add(self, system: S) -> S:
        if not isinstance(system, self.kind):
            raise TypeError(f"{system!r} is not a {self.kind.__name__}")
        self._index(system)
        self.systems.append(system)
        self.systems.sort(key=self._index)
        return system

    def get(self, which: Which) -> S | None:
        """The first system matching ``which`` (a type, a name or the system), or None."""
        return next((s for s in self.systems if matches(s, which)), None)

    def remove(self, which: Which) -> S:
        """Take the system out; a KeyError when there is none."""
        found = self.get(which)
        if found is None:
            raise KeyError(f"no system {label(which)} to remove")
        self.systems.remove(found)
        return found

    def replace(self, system: S, which: Which | None = None) -> S:
        """Put ``system`` where the one matching ``which`` (by default, of its own type)
        was; a KeyError when there is none."""
        old = self.get(type(system) if which is None else which)
        if old is None:
            raise KeyError(f"no system {label(which or type(system))} to replace")
        self._index(system)
        self.systems[self.systems.index(old)] = system
        self.systems.sort(key=self._index)
        return system

    def _index(self, system: S) -> int:
        return stage_index(system, self.stages)

    def report(self, system: S, exc: Exception, stats: FrameStats | None) -> None:
        """Log a failing system's full traceback (an error on the "engine" logger, which
        reaches stderr even where logging was never set up) and note it in the stats, the
        first time only: a system failing every step is reported once, not 60 times a
        second."""
        if system.name in self._failed:
            return
        log.error(
            "system %s failed (%s: %s); the game goes on without it for this %s, and later "
            "failures of it are not reported again. App(strict=True) raises instead.",
            system.name,
            type(exc).__name__,
            exc,
            "frame" if isinstance(system, ExtractionSystem) else "step",
            exc_info=exc,
        )
        self._failed.add(system.name)
        if stats is not None:
            stats.errors.append(f"{system.name}: {type(exc).__name__}: {exc}")
