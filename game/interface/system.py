"""The interface's system: its keys, its texts, its messages, the regeneration it asks.

``InterfaceSystem`` runs in the "input" stage once a rendered frame, after the GuiSystem
(which has run the clicks and the typing by then, and taken the keys while the seed box has
the focus, all but F1-F12). It takes its own keys from the Input once handled, so a frame
without a fixed step does not see them twice:

- F3 shows or hides the stats; H or F1 the help; F12 saves a screenshot into ``out/``.

Then it keeps the texts up to date: the buttons say what they switch and its state, the
time label the hour and the clock's speed, the stats a few times a second (wall-clock
time: fps over the frames since the last update, their mean frame time, the last frame's
draw calls and triangles); the help shown at start hides itself after its seconds, a
message after its own (the simulation's Clock times both). A panel shows only where the
window has room for it beside the button column (``InterfaceSystem._arrange``): a small
window keeps the buttons and drops the rest.
"""

from __future__ import annotations

import logging
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

from engine.assets.bmfont import default_font
from engine.components.gui import GuiButton, GuiNode, PreviewWindow, TextBox, TextLabel
from engine.gui.layout import Rect
from engine.gui.text_layout import layout_text
from engine.resources import Clock, Input, TimeOfDay, Viewport
from engine.stats import Series
from engine.systems.base import ExtractionSystem
from engine.world import World
from game.interface.look import DIM, WARN, style
from game.interface.reseed import MAX_SEED, parse_seed, regenerate
from game.interface.switches import Switches
from game.interface.widgets import Widgets
from game.scene import Population

log = logging.getLogger("game")

STATS_KEY = "f3"
HELP_KEYS = frozenset({"h", "f1"})
SCREENSHOT_KEY = "f12"
STATS_INTERVAL = 0.25  # seconds of wall-clock time between stats updates
MESSAGE_SECONDS = 3.0
SEED_HINT = "Enter: a new world"


@dataclass(eq=False, slots=True)
class Interface:
    """Resource: the demo's interface (its widgets, switches and the world's seed)."""

    widgets: Widgets
    switches: Switches
    seed: int
    terrain_size: int
    population: Population | None = None
    out_dir: Path = Path("out")
    show_stats: bool = True  # what F3 and H ask for; shown where the window has room
    show_help: bool = True
    help_until: float | None = None  # Clock time the help shown at start hides at
    message_until: float = 0.0
    pending_seed: str | None = None
    screenshots: list[Path] = field(default_factory=list)  # saved by F12, in order
    shot_number: int = 0  # the last screenshot's N (the next is past it and past any file)
    regenerations: int = 0


class InterfaceSystem(ExtractionSystem):
    """Runs the interface (see the module's notes). ``wall`` is the stats' clock."""

    stage = "input"

    def __init__(self, app, interface: Interface, wall: Callable[[], float] = time.perf_counter):
        self.app = app
        self.interface = interface
        self.wall = wall
        self._stats_at: float | None = None
        self._stats_frames = 0
        self._help_top = _node(app.world, interface.widgets.help_panel).place.y

    def extract(self, world: World, frame) -> None:
        ui = self.interface
        clock = world.try_resource(Clock)
        now = clock.time if clock is not None else 0.0
        inp = world.try_resource(Input)
        if inp is not None:
            self._keys(world, inp, now)
        if ui.pending_seed is not None:
            text, ui.pending_seed = ui.pending_seed, None
            self._regenerate(world, text, now)
        if ui.help_until is not None and now >= ui.help_until:
            ui.help_until, ui.show_help = None, False
        message = _node(world, ui.widgets.message_panel)
        if message.visible and now >= ui.message_until:
            message.visible = False
        self._labels(world)
        shown = self._arrange(world)
        if shown["stats"]:
            self._stats(world)

    # keys

    def _keys(self, world: World, inp: Input, now: float) -> None:
        ui = self.interface
        pressed = inp.keys_pressed
        if STATS_KEY in pressed:
            ui.show_stats = not ui.show_stats
            self._stats_at = None  # fresh numbers when they show again
        if pressed & HELP_KEYS:
            ui.show_help, ui.help_until = not ui.show_help, None
            if ui.show_help and not self._arrange(world)["help"]:
                self.message(world, "The window is too small for the help", now, warn=True)
        if SCREENSHOT_KEY in pressed:
            self._screenshot(world, now)
        pressed.difference_update({STATS_KEY, SCREENSHOT_KEY, *HELP_KEYS})

    def _screenshot(self, world: World, now: float) -> None:
        ui = self.interface
        shoot = getattr(self.app, "screenshot", None)
        if shoot is None:
            self.message(world, "No screenshots without a renderer", now, warn=True)
            return
        n = ui.shot_number + 1
        while (ui.out_dir / f"screenshot-{n}.png").exists():
            n += 1
        try:
            path = Path(shoot(ui.out_dir / f"screenshot-{n}.png"))
        except OSError as exc:
            self.message(world, f"Screenshot failed: {exc.strerror or exc}", now, warn=True)
            return
        ui.screenshots.append(path)
        ui.shot_number = n
        self.message(world, f"Saved {path}", now)

    # the seed

    def _regenerate(self, world: World, text: str, now: float) -> None:
        ui, w = self.interface, self.interface.widgets
        hint = world.component(w.seed_hint, TextLabel)
        try:
            seed = parse_seed(text)
        except ValueError as exc:
            hint.text, hint.style = str(exc), style(WARN)
            self.message(world, f"A seed is a whole number, 0 to {MAX_SEED}", now, warn=True)
            return
        start = time.perf_counter()
        try:
            player = regenerate(self.app, seed, ui.terrain_size, ui.population)
        except Exception as exc:  # a bug in the builders: say so and keep the game running
            log.exception("regenerating the world from seed %d failed", seed)
            self.message(world, f"Seed {seed} failed: {type(exc).__name__}", now, warn=True)
            return
        ui.switches.reapply()
        ui.seed, ui.regenerations = seed, ui.regenerations + 1
        world.component(w.preview, PreviewWindow).entity = player
        box = world.component(w.seed_box, TextBox)
        box.text, box.caret, box.focused = str(seed), None, False
        hint.text, hint.style = SEED_HINT, style(DIM)
        took = time.perf_counter() - start
        log.info("regenerated the world from seed %d in %.2f s", seed, took)
        self.message(world, f"A new world from seed {seed}", now)

    # texts

    def message(self, world: World, text: str, now: float, warn: bool = False) -> None:
        """Show ``text`` at the bottom of the window for a few seconds."""
        w = self.interface.widgets
        label = world.component(w.message_label, TextLabel)
        label.text, label.style = text, style(WARN if warn else (1.0, 1.0, 1.0, 1.0))
        node = _node(world, w.message_panel)
        width = _text_width(text, label.size_px) + 36
        node.place = replace(node.place, width=width)
        node.visible = True
        self.interface.message_until = now + MESSAGE_SECONDS

    def _labels(self, world: World) -> None:
        w, switches = self.interface.widgets, self.interface.switches
        texts = {
            "shadows": f"Shadows: {_on(switches.shadows)}",
            "reflections": f"Reflections: {_on(switches.reflections)}"
            if switches.can_reflect
            else "Reflections: n/a",
            "particles": f"Particles: {_on(switches.particles)}",
            "weather": f"Weather: {switches.weather.title()}",
        }
        for name, text in texts.items():
            button = world.component(w.buttons[name], GuiButton)
            button.label = text
        world.component(w.buttons["reflections"], GuiButton).enabled = switches.can_reflect
        world.component(w.time_label, TextLabel).text = _time_text(world)

    def _arrange(self, world: World) -> dict[str, bool]:
        """Show what is asked for where the window has room: the column always; the stats
        and the help (moved up into the stats' place while they are hidden) where they miss
        the column, the help only where all of it fits above the window's bottom (on a small
        window it would hide the game); the preview where it misses all three."""
        ui, w = self.interface, self.interface.widgets
        viewport = world.try_resource(Viewport) or Viewport()
        window = Rect.window(viewport.width, viewport.height)
        column = _node(world, w.column).place.resolve(window)
        stats_node, help_node = _node(world, w.stats_panel), _node(world, w.help_panel)
        stats = stats_node.place.resolve(window)
        shown = {"stats": ui.show_stats and not _overlap(stats, column)}
        top = self._help_top if shown["stats"] else stats_node.place.y
        if help_node.place.y != top:
            help_node.place = replace(help_node.place, y=top)
        help_rect = help_node.place.resolve(window)
        fits = help_rect.bottom <= window.bottom
        shown["help"] = ui.show_help and fits and not _overlap(help_rect, column)
        taken = [column] + [r for r, k in ((stats, "stats"), (help_rect, "help")) if shown[k]]
        preview = _node(world, w.preview_panel).place.resolve(window)
        shown["preview"] = not any(_overlap(preview, r) for r in taken)
        for name, entity in (
            ("stats", w.stats_panel),
            ("help", w.help_panel),
            ("preview", w.preview_panel),
        ):
            _node(world, entity).visible = shown[name]
        return shown

    def _stats(self, world: World) -> None:
        wall = self.wall()
        if self._stats_at is not None and wall - self._stats_at < STATS_INTERVAL:
            return
        stats = getattr(self.app, "stats", None)
        frame_ms = getattr(stats, "frame_ms", None) or Series()  # kept: the last HISTORY
        if stats is not None and frame_ms.total < FIRST_DRAWN:
            return  # the draws a frame counts arrive with the next one: none yet to show
        new = frame_ms.since(self._stats_frames) if self._stats_at is not None else frame_ms[-30:]
        ms = statistics.median(new) if new else 0.0  # one slow frame (a compile) is not it
        elapsed = wall - self._stats_at if self._stats_at is not None else 0.0
        fps = len(new) / elapsed if elapsed > 0 and new else (1000.0 / ms if ms > 0 else 0.0)
        draws, triangles = _draws(self.app, stats)
        fps_text = f"{fps:.0f} fps" if fps else "-- fps"
        scale = getattr(self.app, "render_scale", 1.0)
        text = (
            f"{fps_text}   {ms:.1f} ms   scale {scale:.2f}\n"
            f"{draws} draw calls   {triangles:,} triangles"
        )
        world.component(self.interface.widgets.stats_label, TextLabel).text = text
        self._stats_at, self._stats_frames = wall, frame_ms.total


def _node(world: World, entity: int) -> GuiNode:
    return world.component(entity, GuiNode)


def _on(flag: bool) -> str:
    return "on" if flag else "off"


def _time_text(world: World) -> str:
    time_of_day = world.try_resource(TimeOfDay)
    if time_of_day is None:
        return "Time: -"
    minutes = int(float(time_of_day.hours) * 60.0 + 1e-6) % (24 * 60)
    pace = "paused" if time_of_day.paused else f"x{time_of_day.speed:g}"
    return f"Time {minutes // 60:02d}:{minutes % 60:02d}   {pace}"


# A frame's last part (water, particles, GUI) is drawn once the next is extracted, so its
# draw counts reach the stats a frame late: the readout waits for a frame counted whole.
FIRST_DRAWN = 2


def _draws(app, stats) -> tuple[int, int]:
    renderer_stats = getattr(getattr(app, "renderer", None), "stats", None)
    source = stats if stats is not None else renderer_stats
    return int(getattr(source, "draw_calls", 0)), int(getattr(source, "triangles", 0))


def _text_width(text: str, size_px: float) -> float:
    return float(layout_text(default_font(), text, size_px)[3].width)


def _overlap(a: Rect, b: Rect) -> bool:
    return a.left < b.right and b.left < a.right and a.top < b.bottom and b.top < a.bottom
