"""What a system is, and the one place that names the order systems run in.

Two kinds, two rates. A :class:`System` simulates: it runs every fixed step, in its
``SIMULATION_STAGES`` place. An :class:`ExtractionSystem` runs once per rendered frame, in
its ``FRAME_STAGES`` place: the "input" stage before the frame's fixed steps (what it takes
from the Input, the controllers never see), the others after them, each reading the world
and writing its own section of the frame's queue (``engine.frame``) for the render passes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from engine.deprecation import warn_once

if TYPE_CHECKING:
    from engine.frame.builder import FrameBuilder
    from engine.world import World

# Simulation stages, run in this order every fixed step. Game-script systems come first so the
# camera follows, and the Transform system sees, what they did this step; particles come after
# the world matrices, so an emitter on a moving parent spawns where the parent is now.
SIMULATION_STAGES: tuple[str, ...] = (
    "game",
    "camera",
    "ground",
    "daynight",
    "animation",
    "transform",
    "particle",
)

# Frame stages, run in this order once per rendered frame. "input" runs before the fixed
# steps (GUI hit tests, focus and typing); the rest extract the frame after them: the view
# (camera, lights, fog) first, since every section is seen from it; whatever answers
# secondary views (batches, skinned draws, terrain, particle draws) before the shadow and water
# systems that ask for them; the GUI last.
FRAME_STAGES: tuple[str, ...] = (
    "input",
    "view",
    "batches",
    "skinned",
    "terrain",
    "grass",
    "sky",
    "particle_draws",
    "shadow",
    "water",
    "gui",
)


class Stage:
    """The stage a system runs in: where in the order it runs, named by a string.

    Set it as a plain string class attribute (``stage = "animation"``); an instance reads it
    back as that string (``system.stage == "animation"``), while ``help(MySystem.stage)``
    shows this. A :class:`System` takes one of SIMULATION_STAGES, run in this order every
    fixed step:

    - ``"game"`` (the default): game scripts, first, so everything after sees what they did;
    - ``"camera"``: the camera controllers (free-fly, orbit);
    - ``"ground"``: entities with OnTerrain put on the ground, after whatever moved them;
    - ``"daynight"``: the sun, light, ambient and fog of the hour;
    - ``"animation"``: skeletons' joint poses;
    - ``"transform"``: world matrices from positions, rotations, scales and parents;
    - ``"particle"``: emitters spawn (where this step's world matrices put them), particles
      move and age.

    An :class:`ExtractionSystem` takes one of FRAME_STAGES, run in this order once per
    rendered frame: ``"input"`` (before the frame's fixed steps: GUI hit tests and typing),
    then ``"view"``, ``"batches"`` (the default), ``"skinned"``, ``"terrain"``, ``"grass"``,
    ``"sky"``, ``"particle_draws"``, ``"shadow"``, ``"water"``, ``"gui"``. An unknown stage is
    refused when the system is added.
    """

    def __init__(self, value: str) -> None:
        self.name = value
        self.__doc__ = f"{type(self).__doc__}\n    This one: {value!r}."  # what help() shows

    def __get__(self, obj: object, owner: type | None = None) -> str | Stage:
        if obj is None:
            return self
        return getattr(obj, "__dict__", {}).get("stage", self.name)

    def __set__(self, obj: object, value: str) -> None:
        """One system's own stage (``system.stage = "camera"``), before it is added."""
        obj.__dict__["stage"] = value

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Stage):
            return self.name == other.name
        return self.name == other

    def __hash__(self) -> int:
        return hash(self.name)

    def __str__(self) -> str:
        return self.name

    def __repr__(self) -> str:
        return f"Stage({self.name!r})"


class _Named:
    def __init_subclass__(cls, **kwargs: object) -> None:
        """A subclass's ``stage = "..."`` becomes a :class:`Stage`, so ``help()`` on it
        explains stages instead of showing ``str``'s docstring."""
        super().__init_subclass__(**kwargs)
        stage = cls.__dict__.get("stage")
        if isinstance(stage, str):
            cls.stage = Stage(stage)  # type: ignore[assignment]

    @property
    def name(self) -> str:
        """What stats, errors and ``App.get_system`` call it: its class's name."""
        return type(self).__name__


class System(_Named):
    """A system does one thing to the world each fixed step: ``update(world, dt)``.

    Subclass it, set ``stage`` and write ``update``; ``app.add_system(MySystem())`` puts it
    in its stage's place. ``dt`` is the fixed step in seconds (1/60 by default, the same
    every step whatever the frame rate); ``world.resource(Clock).time`` is the simulated time
    at the *start* of this step (0.0 in the first one), so after ``n`` steps a system has
    seen times ``0, dt, ..., (n - 1) * dt`` and the clock reads ``n * dt``.

    ``stage`` (a class attribute, a string) is one of ``SIMULATION_STAGES``, run in this
    order every step: "game" (the default, for game scripts), "camera", "ground",
    "daynight", "animation", "transform", "particle". A script that moves things stays in
    "game": the "transform" stage turns what it wrote into world matrices the same step.

    A system that raises is reported once with its traceback and the game goes on without
    that step of it; ``App(strict=True)`` (and ``engine.testing.tick``) re-raise instead.
    """

    stage: ClassVar[str] = Stage("game")  # type: ignore[assignment]

    def update(self, world: World, dt: float) -> None:
        """Do this system's work for one fixed step of ``dt`` seconds."""
        raise NotImplementedError


class ExtractionSystem(_Named):
    """A system run once per rendered frame: it reads the world and writes its section of
    the frame's queue through ``frame`` (a FrameBuilder), never touching the GPU.

    ``stage`` (a class attribute, a string) is one of ``FRAME_STAGES``, run in this order:
    "input" (before the frame's fixed steps: GUI hit tests, focus and typing), then "view",
    "batches" (the default), "skinned", "terrain", "grass", "sky", "particle_draws", "shadow",
    "water", "gui".
    """

    stage: ClassVar[str] = Stage("batches")  # type: ignore[assignment]

    def extract(self, world: World, frame: FrameBuilder) -> None:
        """Write this system's sections of the frame's queue through ``frame``."""
        raise NotImplementedError


# Old stage names, accepted for one release (each warns once): "particles" differed from the
# simulation's "particle" by one letter.
RENAMED_STAGES = {"particles": "particle_draws"}


def stage_index(
    system: System | ExtractionSystem, stages: tuple[str, ...] = SIMULATION_STAGES
) -> int:
    """Position of the system's stage; unknown stages are refused early, not run late."""
    stage = system.stage
    if stage not in stages and RENAMED_STAGES.get(stage) in stages:
        warn_once(f"stage {stage!r}", repr(RENAMED_STAGES[stage]))
        stage = RENAMED_STAGES[stage]
    try:
        return stages.index(stage)
    except ValueError:
        raise ValueError(
            f"{system.name}: unknown stage {system.stage!r}; expected one of {stages}"
        ) from None
