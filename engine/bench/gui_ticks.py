"""The ``gui`` row of ``ticks``: GuiSystem's frame (layout, hit test, hover states) over N
widgets, buttons and labels in groups of ten, with the mouse moving, against the same done
the obvious way: a dict per widget, every rect placed and every widget hit-tested in Python.

Both place the same seeded tree (groups on a grid of the window in percentages, their
widgets in fractions of the group) and find the same button under the mouse
(tests/test_gui.py checks that).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.bench.core import SEED
from engine.bench.ticks import median_tick_ms, naive_repeats, register_tick_benchmark
from engine.components.gui import GuiButton, GuiGroup, GuiNode, TextLabel
from engine.frame.builder import FrameBuilder
from engine.gui.layout import Place
from engine.gui.state import GuiState
from engine.resources import Input
from engine.systems.gui import GuiSystem
from engine.testing import make_world
from engine.world import World

WINDOW = (1280, 720)
PER_GROUP = 10  # five buttons and five labels
COLUMNS = 10
MOUSE_POINTS = 257


@dataclass(frozen=True, slots=True)
class BenchWidget:
    """One node of the benchmark's tree: ``parent`` an index into the list (or -1)."""

    kind: str  # "group", "button" or "label"
    parent: int
    place: Place
    order: int


def bench_tree(count: int) -> list[BenchWidget]:
    """``count`` widgets (rounded up to whole groups) and their groups, parents first."""
    groups = max(1, math.ceil(count / PER_GROUP))
    rows = math.ceil(groups / COLUMNS)
    widgets: list[BenchWidget] = []
    for g in range(groups):
        col, row = g % COLUMNS, g // COLUMNS
        place = Place(
            f"{col * 100 / COLUMNS:g}%",
            f"{row * 100 / rows:g}%",
            f"{100 / COLUMNS:g}%-4",
            f"{100 / rows:g}%-4",
        )
        widgets.append(BenchWidget("group", -1, place, g))
        parent = len(widgets) - 1
        for i in range(PER_GROUP // 2):
            top = f"{i * 20:g}%+1"
            widgets.append(BenchWidget("button", parent, Place(2, top, "48%", "18%"), 2 * i))
            label = Place(2, top, "46%", "18%", anchor="top_right")
            widgets.append(BenchWidget("label", parent, label, 2 * i + 1))
    return widgets


def mouse_path(points: int = MOUSE_POINTS) -> np.ndarray:
    """Seeded mouse positions (screen pixels, y down) the ticks step through."""
    rng = np.random.default_rng(SEED)
    return rng.uniform((0, 0), WINDOW, (points, 2))


def engine_gui(count: int) -> tuple[World, GuiSystem, list[int]]:
    world = make_world(WINDOW)
    entities: list[int] = []
    for widget in bench_tree(count):
        parent = entities[widget.parent] if widget.parent >= 0 else None
        node = GuiNode(widget.place, parent=parent, order=widget.order)
        if widget.kind == "group":
            component = GuiGroup()
        elif widget.kind == "button":
            component = GuiButton(f"Button {len(entities)}")
        else:
            component = TextLabel(f"Label {len(entities)}")
        entities.append(world.create_entity(node, component))
    return world, GuiSystem(font_provider=lambda: None), entities


class EngineGui:
    def __init__(self, count: int) -> None:
        self.world, self.system, self.entities = engine_gui(count)
        self.frame = FrameBuilder()
        self.path = mouse_path()
        self.step = 0
        self.input = self.world.resource(Input)

    def tick(self) -> int | None:
        """One frame; the hovered button's entity."""
        x, y = self.path[self.step % len(self.path)]
        self.step += 1
        self.input.mouse_x, self.input.mouse_y = float(x), float(y)
        self.system.extract(self.world, self.frame)
        return self.world.resource(GuiState).hovered

    def close(self) -> None:
        self.world.close()


def _naive_rect(widget: dict, parent: tuple[float, float, float, float]) -> tuple:
    fx, px, fy, py, fw, pw, fh, ph, ax, ay = widget["spec"]
    left, top, right, bottom = parent
    width, height = right - left, bottom - top
    w = max(fw * width + pw, 0.0)
    h = max(fh * height + ph, 0.0)
    ox, oy = fx * width + px, fy * height + py
    x = left + ax * (width - w) + (-ox if ax > 0.75 else ox)
    y = top + ay * (height - h) + (-oy if ay > 0.75 else oy)
    return (x, y, x + w, y + h)


class NaiveGui:
    """The same frame the obvious way: a dict per widget, walked every tick."""

    def __init__(self, count: int) -> None:
        self.widgets = [
            {
                "id": i,
                "kind": w.kind,
                "parent": w.parent,
                "spec": w.place.spec,
                "visible": True,
                "state": "released",
                "rect": None,
            }
            for i, w in enumerate(bench_tree(count))
        ]
        self.path = mouse_path()
        self.step = 0

    def tick(self) -> int | None:
        """One frame; the hovered button's index in bench_tree."""
        x, y = self.path[self.step % len(self.path)]
        self.step += 1
        window = (0.0, 0.0, float(WINDOW[0]), float(WINDOW[1]))
        hovered = None
        for widget in self.widgets:  # parents come first
            parent = self.widgets[widget["parent"]] if widget["parent"] >= 0 else None
            widget["rect"] = _naive_rect(widget, window if parent is None else parent["rect"])
            widget["shown"] = widget["visible"] and (parent is None or parent["shown"])
            left, top, right, bottom = widget["rect"]
            over = left <= x < right and top <= y < bottom
            if widget["shown"] and widget["kind"] == "button" and over:
                hovered = widget["id"]
        for widget in self.widgets:
            if widget["kind"] == "button":
                widget["state"] = "hover" if widget["id"] == hovered else "released"
        return hovered


@register_tick_benchmark("gui", counts=(100, 1000))
def bench_gui(count: int, repeats: int) -> tuple[float, float]:
    """One GUI input frame over ``count`` widgets with the mouse moving, engine vs naive."""
    engine = EngineGui(count)
    try:
        ms = median_tick_ms(engine.tick, repeats)
    finally:
        engine.close()
    naive = NaiveGui(count)
    naive_ms = median_tick_ms(naive.tick, naive_repeats(count, repeats))
    return ms, naive_ms
