"""The nature demo's interface (issue #18): stats, help, switches, a seed box, a preview.

- Top left: the stats readout (fps, frame ms, draw calls, triangles; a few updates a
  second); F3 shows or hides it. Under it the help, listing every key of the demo; H or F1
  shows or hides it, and it shows itself for the first ``help_seconds`` of the game.
- Top right: buttons saying and switching Shadows, Reflections and Particles on or off,
  the time of day with "-1 h" and "+1 h", and the "Seed" box: type a whole number and press
  Enter for a new world from it (``game.interface.reseed``); anything else says why
  not, under the box and at the bottom of the window.
- Bottom right: the player in a little window of its own, turning slowly (hidden while the
  window is too small to hold it beside the other panels).
- F12 saves a screenshot, ``out/screenshot-N.png``, and says so at the bottom.
- A click on the world (``game.interface.picking``) names the tree, rock or bush under the
  mouse at the bottom, or marks the ground there and says where it is.

While the seed box has the focus, the keys go into it (all but F1-F12): typing an "h"
there does not toggle the help, nor a "w" walk.

    interface = add_interface(app, seed=0, terrain_size=257)  # after build_scene
"""

from __future__ import annotations

from pathlib import Path

from engine.components import CharacterController
from engine.components.gui import TextLabel
from engine.resources import Clock
from engine.world import World
from game.interface.look import DIM, style
from game.interface.picking import ClickPicker
from game.interface.reseed import MAX_SEED, parse_seed, regenerate
from game.interface.switches import Switches
from game.interface.system import SEED_HINT, Interface, InterfaceSystem
from game.interface.widgets import HELP, Actions, Widgets, build_widgets
from game.scene import Population, build_scene
from game.terrain import DEFAULT_RESOLUTION

HELP_SECONDS = 10.0

__all__ = [
    "HELP",
    "MAX_SEED",
    "Interface",
    "InterfaceSystem",
    "Switches",
    "Widgets",
    "add_interface",
    "parse_seed",
    "regenerate",
]


def add_interface(
    app,
    seed: int = 0,
    terrain_size: int = DEFAULT_RESOLUTION,
    population: Population | None = None,
    help_seconds: float | None = HELP_SECONDS,
    out_dir: Path = Path("out"),
) -> Interface:
    """The interface over ``app``'s scene (built from ``seed`` at ``terrain_size``, which a
    new seed keeps): its widgets, its InterfaceSystem added to the app, an Interface
    resource. ``help_seconds``: how long the help shows at start (None: until H is
    pressed; 0: hidden)."""
    world: World = app.world
    switches = Switches(app)
    interface: Interface | None = None

    def ask_seed(text: str) -> None:
        assert interface is not None
        interface.pending_seed = text  # the system regenerates, after the GUI's clicks

    actions = Actions(
        shadows=switches.toggle_shadows,
        reflections=switches.toggle_reflections,
        particles=switches.toggle_particles,
        weather=switches.next_weather,
        earlier=lambda: switches.step_hours(-1.0),
        later=lambda: switches.step_hours(1.0),
        seed=ask_seed,
    )
    players = world.get_component(CharacterController)
    player = players[0][0] if players else None
    widgets = build_widgets(world, actions, str(seed), player)
    hint = world.component(widgets.seed_hint, TextLabel)
    hint.text, hint.style = SEED_HINT, style(DIM)
    interface = Interface(widgets, switches, seed, terrain_size, population, Path(out_dir))
    clock = world.try_resource(Clock)
    clock_time = clock.time if clock is not None else 0.0
    interface.show_help = help_seconds is None or help_seconds > 0
    if help_seconds is not None and help_seconds > 0:
        interface.help_until = clock_time + help_seconds
    world.set_resource(interface)
    system = InterfaceSystem(app, interface)
    app.add_system(system)
    app.add_system(ClickPicker(system.message))  # after the GUI: no clicks on its buttons
    return interface


def build_demo(app) -> None:
    """The whole demo as the game starts it, scene and interface: a ``--scene`` for
    ``engine.bench`` (``python -m engine.bench pass gui --scene game.interface:build_demo``)."""
    build_scene(app)
    add_interface(app, seed=0, terrain_size=DEFAULT_RESOLUTION, help_seconds=None)
