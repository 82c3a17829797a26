"""TriggerEvents: which characters entered and left which triggers in this step."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(slots=True)
class TriggerEvents:
    """Resource written by the CharacterSystem every step (game stage): ``entered`` and
    ``exited`` are the (trigger entity, character entity) pairs that began or stopped
    overlapping in this step, so a system running after it in the same step (added after
    it in the game stage, or in any later stage) sees each event exactly once; ``inside``
    is every pair overlapping now. A trigger or character deleted while overlapping exits.
    """

    entered: list[tuple[int, int]] = field(default_factory=list)
    exited: list[tuple[int, int]] = field(default_factory=list)
    inside: set[tuple[int, int]] = field(default_factory=set)

    def update(self, now: set[tuple[int, int]]) -> None:
        """This step's overlaps: the events are what changed since the last step."""
        self.entered = sorted(now - self.inside)
        self.exited = sorted(self.inside - now)
        self.inside = now
