"""A new world from another seed, in the running app.

Every entity but the GUI's (those with a GuiNode) and the ones asked to be kept is
deleted; ``game.scene.populate`` then makes the land, its forest, the lake, the campfire,
the player, the hikers, the cameras and the sky again from the new seed. The systems stay
as they are (populate adds only the kinds the app lacks, so none), and so do the
resources: the time of day (re-applied to the new sun and sky at once), the shadow
settings, the Input. The new follow camera is made active, so the player walks on as
before on the new land.
"""

from __future__ import annotations

from collections.abc import Iterable

from engine.components import CharacterController
from engine.components.gui import GuiNode
from engine.resources import TimeOfDay
from engine.systems.daynight import set_time
from game.scene import Population, populate

MAX_SEED = 999_999_999  # nine digits: what the seed box takes


def parse_seed(text: str) -> int:
    """The seed in ``text`` (a whole number 0-MAX_SEED, spaces around allowed); a
    ValueError saying in a few words what is wrong otherwise (the seed box shows it)."""
    stripped = text.strip()
    if not stripped:
        raise ValueError("Type a seed first")
    if not stripped.isdigit():
        raise ValueError("Not a whole number")
    seed = int(stripped)
    if seed > MAX_SEED:
        raise ValueError(f"At most {MAX_SEED}")
    return seed


def regenerate(
    app,
    seed: int,
    terrain_size: int,
    population: Population | None = None,
    keep: Iterable[int] = (),
) -> int | None:
    """Rebuild ``app``'s world from ``seed`` (see the module's notes); the new player
    entity (None if the scene made none)."""
    world = app.world
    kept = set(keep)
    time = world.try_resource(TimeOfDay)
    hours = None if time is None else float(time.hours)
    for entity in world.entities():  # a copy: deleting while walking it is safe
        if entity not in kept and not world.has_component(entity, GuiNode):
            world.delete_entity(entity)
    populate(app, seed, terrain_size, population)
    if hours is not None:
        set_time(world, hours)
    players = world.get_component(CharacterController)
    return players[0][0] if players else None
