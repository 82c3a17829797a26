"""What a system is, and the one place that names the order systems run in."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:
    from engine.world import World

# Simulation stages, run in this order every fixed step. Game-script systems come first so the
# camera follows, and the Transform system sees, what they did this step.
SIMULATION_STAGES: tuple[str, ...] = (
    "game",
    "camera",
    "daynight",
    "animation",
    "particle",
    "gui",
    "transform",
)


class System:
    """A system does one thing to the world each fixed step (``dt`` seconds)."""

    stage: ClassVar[str] = "game"

    @property
    def name(self) -> str:
        return type(self).__name__

    def update(self, world: World, dt: float) -> None:
        raise NotImplementedError


def stage_index(system: System) -> int:
    """Position of the system's stage; unknown stages are refused early, not run late."""
    try:
        return SIMULATION_STAGES.index(system.stage)
    except ValueError:
        raise ValueError(
            f"{system.name}: unknown stage {system.stage!r}; expected one of {SIMULATION_STAGES}"
        ) from None
