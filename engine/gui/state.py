"""The GUI's resource: the tree resolved into window rectangles, and what the mouse and the
keyboard are doing to it (hover, press, focus), shared by the GUI's input and render systems.

``world.resource(GuiState).rect(entity)`` is where a GUI entity was placed this frame;
``hovered``, ``pressed`` and ``focused`` are entities (or None).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.components.gui import (
    GuiButton,
    GuiGroup,
    GuiImage,
    GuiNode,
    GuiPanel,
    PreviewWindow,
    TextBox,
    TextLabel,
)
from engine.gui.layout import SPEC_COLUMNS, Rect, Tree, draw_order, resolve_tree
from engine.resources import Viewport
from engine.world import World

WIDGETS: tuple[type, ...] = (
    GuiGroup,
    GuiPanel,
    GuiImage,
    TextLabel,
    GuiButton,
    TextBox,
    PreviewWindow,
)
# Widgets the mouse stops at unless their node says otherwise (GuiNode.blocks_mouse).
BLOCKING: tuple[type, ...] = (GuiPanel, GuiImage, GuiButton, TextBox, PreviewWindow)
# Widgets a press is aimed at (the nearest of these at or above the node under the mouse).
INTERACTIVE: tuple[type, ...] = (GuiButton, TextBox)


@dataclass(eq=False, slots=True)
class GuiLayout:
    """One resolve of the tree, by draw position: ``entities`` (M,), ``rects`` and
    ``clips`` (M, 4), ``shown`` and ``blocks`` (M,), ``parent`` (M,: a draw position, -1 for a
    root)."""

    entities: np.ndarray
    rects: np.ndarray
    clips: np.ndarray
    shown: np.ndarray
    blocks: np.ndarray
    parent: np.ndarray
    window: Rect
    position: dict[int, int] = field(default_factory=dict)
    _hit_rects: np.ndarray | None = None
    _hittable: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.entities)

    def rect(self, entity: int) -> Rect | None:
        pos = self.position.get(entity)
        return None if pos is None else Rect(*(float(v) for v in self.rects[pos]))

    def is_shown(self, entity: int) -> bool:
        pos = self.position.get(entity)
        return pos is not None and bool(self.shown[pos])

    def hit(self, x: float, y: float) -> int | None:
        """The draw position of the topmost shown node that blocks the mouse at (x, y)
        (inside its rect and its clip), or None."""
        if self._hit_rects is None:
            r, c = self.rects, self.clips
            self._hit_rects = np.column_stack(
                [
                    np.maximum(r[:, 0], c[:, 0]),
                    np.maximum(r[:, 1], c[:, 1]),
                    np.minimum(r[:, 2], c[:, 2]),
                    np.minimum(r[:, 3], c[:, 3]),
                ]
            )
            self._hittable = self.shown & self.blocks
        h = self._hit_rects
        inside = self._hittable & (h[:, 0] <= x) & (x < h[:, 2]) & (h[:, 1] <= y) & (y < h[:, 3])
        found = np.flatnonzero(inside)
        return int(found[-1]) if len(found) else None

    def ancestry(self, pos: int):
        """Draw positions from ``pos`` up to its root."""
        while pos >= 0:
            yield pos
            pos = int(self.parent[pos])


class LayoutResolver:
    """Resolves the world's GUI tree, keeping the last answer while nothing it depends on
    (nodes, widgets, visibility, group clips, window size) has changed."""

    def __init__(self) -> None:
        self._key: list | None = None
        self._generations: tuple[int, ...] = ()
        self._tree: Tree | None = None
        self._specs = np.zeros((0, SPEC_COLUMNS))
        self._blocks = np.zeros(0, dtype=bool)
        self._entities: list[int] = []
        self._inputs: tuple = ()
        self._layout: GuiLayout | None = None

    def resolve(self, world: World) -> GuiLayout:
        viewport = world.try_resource(Viewport) or Viewport()
        window = Rect.window(viewport.width, viewport.height)
        nodes = world.get_component(GuiNode)
        generations = tuple(world.generation(t) for t in (GuiNode, *WIDGETS))
        key = [(e, n.parent, n.order, n.place, n.blocks_mouse) for e, n in nodes]
        if key != self._key or generations != self._generations or self._tree is None:
            self._rebuild(world, nodes, key, generations)
        visible = [n.visible for _, n in nodes]
        clipping = sorted(e for e, g in world.get_component(GuiGroup) if g.clip)
        inputs = (window, visible, clipping)
        if self._layout is not None and inputs == self._inputs:
            return self._layout
        tree = self._tree
        assert tree is not None
        row_of = {e: i for i, e in enumerate(self._entities)}
        cuts = np.zeros(len(self._entities), dtype=bool)
        cuts[[row_of[e] for e in clipping if e in row_of]] = True
        rects, clips, shown = resolve_tree(
            tree, self._specs, window, np.asarray(visible, dtype=bool), cuts
        )
        entities = np.asarray(self._entities, dtype=np.int64)[tree.index]
        self._layout = GuiLayout(
            entities=entities,
            rects=rects,
            clips=clips,
            shown=shown,
            blocks=self._blocks[tree.index],
            parent=tree.parent,
            window=window,
            position={int(e): i for i, e in enumerate(entities.tolist())},
        )
        self._inputs = inputs
        return self._layout

    def _rebuild(self, world: World, nodes, key: list, generations: tuple[int, ...]) -> None:
        self._entities = [e for e, _ in nodes]
        self._tree = draw_order(
            self._entities, [n.parent for _, n in nodes], [n.order for _, n in nodes]
        )
        self._specs = np.array([n.place.spec for _, n in nodes], dtype=np.float64).reshape(
            -1, SPEC_COLUMNS
        )
        blocking = set()
        for kind in BLOCKING:
            blocking.update(e for e, _ in world.get_component(kind))
        self._blocks = np.array(
            [(e in blocking) if n.blocks_mouse is None else bool(n.blocks_mouse) for e, n in nodes],
            dtype=bool,
        )
        self._key, self._generations = key, generations
        self._layout = None


@dataclass(eq=False, slots=True)
class GuiState:
    """The GUI this frame: its ``layout``, the mouse in GUI pixels (top-left origin),
    ``over_gui`` (the mouse is over an element that blocks it), ``hovered`` (the button or
    text box it would press), ``pressed`` (the button pressed and not yet released),
    ``focused`` (the text box taking the keys); ``scroll`` is each text box's horizontal
    scroll in pixels, ``caret_since`` the clock time the caret last moved (it blinks from
    there)."""

    layout: GuiLayout | None = None
    mouse: tuple[float, float] = (0.0, 0.0)
    over_gui: bool = False
    hovered: int | None = None
    pressed: int | None = None
    focused: int | None = None
    scroll: dict[int, float] = field(default_factory=dict)
    caret_since: float = 0.0
    held: set[str] = field(default_factory=set)
    captured: set[str] = field(default_factory=set)
    flagged: list[object] = field(default_factory=list)
    resolver: LayoutResolver = field(default_factory=LayoutResolver)

    def rect(self, entity: int) -> Rect | None:
        """Where ``entity`` was placed (None: not a GUI node, or not resolved yet)."""
        return None if self.layout is None else self.layout.rect(entity)

    def resolve(self, world: World) -> GuiLayout:
        self.layout = self.resolver.resolve(world)
        return self.layout


def gui_state(world: World) -> GuiState:
    """The world's GuiState, made on first use."""
    state = world.try_resource(GuiState)
    if state is None:
        state = GuiState()
        world.set_resource(state)
    return state
