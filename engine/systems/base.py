"""What a system is, and the one place that names the order systems run in.

Two kinds, two rates. A :class:`System` simulates: it runs every fixed step, in its
``SIMULATION_STAGES`` place. An :class:`ExtractionSystem` runs once per rendered frame, in
its ``FRAME_STAGES`` place: the "input" stage before the frame's fixed steps (what it takes
from the Input, the controllers never see), the others after them, each reading the world
and writing its own section of the frame's queue (``engine.frame``) for the render passes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:
    from engine.frame.builder import FrameBuilder
    from engine.world import World

# Simulation stages, run in this order every fixed step. Game-script systems come first so the
# camera follows, and the Transform system sees, what they did this step.
SIMULATION_STAGES: tuple[str, ...] = (
    "game",
    "camera",
    "daynight",
    "animation",
    "particle",
    "transform",
)

# Frame stages, run in this order once per rendered frame. "input" runs before the fixed
# steps (GUI hit tests, focus and typing); the rest extract the frame after them: the view
# (camera, lights, fog) first, since every section is seen from it; whatever answers
# secondary views (batches, skinned draws, terrain, particles) before the shadow and water
# systems that ask for them; the GUI last.
FRAME_STAGES: tuple[str, ...] = (
    "input",
    "view",
    "batches",
    "skinned",
    "terrain",
    "sky",
    "particles",
    "shadow",
    "water",
    "gui",
)


class _Named:
    @property
    def name(self) -> str:
        """What stats, errors and ``App.get_system`` call it: its class's name."""
        return type(self).__name__


class System(_Named):
    """A system does one thing to the world each fixed step (``dt`` seconds).

    ``stage`` (a class attribute) is one of SIMULATION_STAGES: "game" (the default) for game
    scripts, then "camera", "daynight", "animation", "particle", "transform".
    """

    stage: ClassVar[str] = "game"

    def update(self, world: World, dt: float) -> None:
        raise NotImplementedError


class ExtractionSystem(_Named):
    """A system run once per rendered frame: it reads the world and writes its section of
    the frame's queue through ``frame`` (a FrameBuilder), never touching the GPU.

    ``stage`` (a class attribute) is one of FRAME_STAGES.
    """

    stage: ClassVar[str] = "batches"

    def extract(self, world: World, frame: FrameBuilder) -> None:
        raise NotImplementedError


def stage_index(
    system: System | ExtractionSystem, stages: tuple[str, ...] = SIMULATION_STAGES
) -> int:
    """Position of the system's stage; unknown stages are refused early, not run late."""
    try:
        return stages.index(system.stage)
    except ValueError:
        raise ValueError(
            f"{system.name}: unknown stage {system.stage!r}; expected one of {stages}"
        ) from None
