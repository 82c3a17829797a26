"""The interface's widget tree: where everything sits, built once (the system keeps the
texts up to date).

    +--------------+                                  +-----------------+
    | 60 fps 16 ms |                                  | Shadows: on     |
    | 160 draws .. |                                  | Reflections: on |
    +--------------+                                  | Particles: on   |
    +--------------+                                  | Time 10:00  x1  |
    | Keys         |                                  | [-1 h] [+1 h]   |
    |  W / S  walk |                                  | Seed [0       ] |
    |  ...         |                                  | Enter: new world|
    +--------------+                                  +-----------------+
                                                            +---------+
                                                            | preview |
                      ( Saved out/screenshot-1.png )        +---------+
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from engine.components.gui import GuiNode, PreviewWindow
from engine.gui.layout import Place
from engine.world import World
from game.interface.look import (
    ACCENT,
    DIM,
    GAP,
    LINE,
    MARGIN,
    PAD,
    ROW,
    SMALL_PX,
    button,
    label,
    panel,
    text_box,
)

HELP_WIDTH = 330
STATS_SIZE = (HELP_WIDTH, 2 * PAD + 2 * LINE)
COLUMN_WIDTH = 184
PREVIEW_SIZE = (200, 260)
PREVIEW_CAPTION = 22
HELP_KEY_COLUMN = 118  # where the descriptions start
MESSAGE_HEIGHT = 32

HELP: tuple[tuple[str, tuple[tuple[str, str], ...]], ...] = (
    (
        "Walking",
        (
            ("W / S", "walk forwards / back"),
            ("A / D", "turn left / right"),
            ("Shift", "run"),
            ("Mouse drag", "look around the player"),
            ("Scroll", "zoom in / out"),
            ("C", "free camera / follow again"),
        ),
    ),
    (
        "Free camera",
        (
            ("W A S D", "fly"),
            ("Space / Shift", "up / down"),
            ("Ctrl", "fly faster"),
            ("Mouse drag", "look around"),
        ),
    ),
    (
        "Time of day",
        (
            ("T", "faster: x1, x4 ... x256"),
            ("P", "pause / go on"),
            ("[ / ]", "an hour back / on"),
            ("R", "next weather"),
        ),
    ),
    (
        "Interface",
        (
            ("F3", "frame stats"),
            ("H or F1", "this help"),
            ("F12", "screenshot into out/"),
            ("F5", "reload changed files"),
            ("M", "sound off / on"),
            ("Click", "name what is there"),
        ),
    ),
)
HELP_HEADER = 24  # a section's title line, a little apart from the rows above
HELP_SIZE = (
    HELP_WIDTH,
    2 * PAD + sum(HELP_HEADER + LINE * len(rows) for _, rows in HELP),
)


@dataclass(eq=False, slots=True)
class Widgets:
    """The interface's GUI entities."""

    stats_panel: int
    stats_label: int
    help_panel: int
    column: int
    buttons: dict[str, int]
    time_label: int
    seed_box: int
    seed_hint: int
    message_panel: int
    message_label: int
    preview_panel: int
    preview: int
    all: list[int] = field(default_factory=list)


@dataclass(frozen=True, slots=True)
class Actions:
    """What the buttons and the seed box call."""

    shadows: Callable[[], object]
    reflections: Callable[[], object]
    particles: Callable[[], object]
    weather: Callable[[], object]
    earlier: Callable[[], object]
    later: Callable[[], object]
    seed: Callable[[str], object]


def build_widgets(world: World, actions: Actions, seed_text: str, player: int | None) -> Widgets:
    before = set(world.entities())
    stats_panel = panel(world, Place(MARGIN, MARGIN, *STATS_SIZE))
    stats_label = label(world, Place.fill(PAD), "", parent=stats_panel)
    help_top = MARGIN + STATS_SIZE[1] + GAP
    help_panel = _help(world, Place(MARGIN, help_top, *HELP_SIZE))
    column, buttons, time_label, seed_box, seed_hint = _column(world, actions, seed_text)
    message_panel = panel(
        world, Place(0, MARGIN + 8, 300, MESSAGE_HEIGHT, anchor="bottom"), visible=False
    )
    message_label = label(
        world, Place.fill(0), "", parent=message_panel, align="centre", valign="centre"
    )
    width, height = PREVIEW_SIZE
    preview_panel = panel(
        world,
        Place(MARGIN, MARGIN, width + 2 * GAP, height + PREVIEW_CAPTION + 2 * GAP, "bottom_right"),
    )
    label(
        world,
        Place(0, 3, "100%", PREVIEW_CAPTION),
        "Hiker",
        preview_panel,
        DIM,
        SMALL_PX,
        align="centre",
    )
    preview = world.create_entity(
        GuiNode(Place(GAP, GAP, width, height, anchor="bottom_left"), parent=preview_panel),
        PreviewWindow(
            entity=player,
            distance=3.2,
            yaw=20.0,
            pitch=-6.0,
            spin=24.0,
            background=(0.16, 0.19, 0.24, 0.55),
        ),
    )
    made = [e for e in world.entities() if e not in before]
    return Widgets(
        stats_panel,
        stats_label,
        help_panel,
        column,
        buttons,
        time_label,
        seed_box,
        seed_hint,
        message_panel,
        message_label,
        preview_panel,
        preview,
        made,
    )


def _help(world: World, place: Place) -> int:
    help_panel = panel(world, place)
    y = PAD - 4
    for title, rows in HELP:
        y += HELP_HEADER - LINE
        label(world, Place(PAD, y, "100%", LINE), title, help_panel, ACCENT)
        y += LINE
        for keys, what in rows:
            label(world, Place(PAD + 8, y, HELP_KEY_COLUMN, LINE), keys, help_panel, DIM)
            label(world, Place(PAD + HELP_KEY_COLUMN, y, "100%", LINE), what, help_panel)
            y += LINE
    return help_panel


def _column(world: World, actions: Actions, seed_text: str):
    """The buttons, the time and the seed box, in one panel at the top right."""
    inner = COLUMN_WIDTH - 2 * PAD
    y = PAD
    buttons: dict[str, int] = {}
    entries = (
        ("shadows", actions.shadows),
        ("reflections", actions.reflections),
        ("particles", actions.particles),
        ("weather", actions.weather),
    )
    places = []
    for name, _ in entries:
        places.append((name, Place(PAD, y, inner, ROW)))
        y += ROW + GAP
    time_y = y + 2
    y = time_y + LINE + GAP
    half = (inner - GAP) / 2
    hour_y = y
    y += ROW + 2 * GAP
    seed_y = y
    y += LINE + 2
    box_y = y
    y += ROW + 4
    hint_y = y
    height = hint_y + LINE + PAD - 4
    column = panel(world, Place(MARGIN, MARGIN, COLUMN_WIDTH, height, anchor="top_right"))
    for (name, place), (_, action) in zip(places, entries, strict=True):
        buttons[name] = button(world, place, name.title(), _call(action), column)
    time_label = label(world, Place(PAD, time_y, inner, LINE), "", column)
    buttons["earlier"] = button(
        world, Place(PAD, hour_y, half, ROW), "-1 h", _call(actions.earlier), column
    )
    buttons["later"] = button(
        world, Place(PAD + half + GAP, hour_y, half, ROW), "+1 h", _call(actions.later), column
    )
    label(world, Place(PAD, seed_y, inner, LINE), "Seed", column)
    seed_box = text_box(
        world, Place(PAD, box_y, inner, ROW), seed_text, lambda _e, text: actions.seed(text), column
    )
    seed_hint = label(world, Place(PAD, hint_y, inner, LINE), "", column, DIM, SMALL_PX)
    return column, buttons, time_label, seed_box, seed_hint


def _call(action: Callable[[], object]) -> Callable[[int], object]:
    return lambda _entity: action()
