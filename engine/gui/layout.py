"""Where GUI elements go: a :class:`Place` resolved against its parent's rectangle.

Pixels from the window's top-left corner, y down, as the frame's GUI section takes them. A
Place names an ``anchor``, the point of the parent and of the element that meet (``"top_left"``,
``"top"``, ``"top_right"``, ``"left"``, ``"centre"``, ``"right"``, ``"bottom_left"``,
``"bottom"``, ``"bottom_right"``), a size, and ``x, y``: margins from the anchored edges
*inwards* (on a right anchor a positive ``x`` moves the element left, on a bottom anchor a
positive ``y`` moves it up; on a centred axis a positive value moves it right or down).

Every length is pixels, a fraction of the parent's extent on that axis, or both:

- ``200`` is 200 pixels (or 200 times the parent's extent with ``units="frac"``);
- ``"50%"`` is half the parent's width (for ``x`` and ``width``) or height (``y``, ``height``);
- ``"100%-20"`` is the parent's extent less 20 pixels (``"50%+8"`` likewise).

So ``Place(10, 10, 200, 40, anchor="top_right")`` is 200 x 40 pixels, 10 pixels in from the
parent's top right corner, and follows that corner when the window is resized;
``Place.fill(8)`` covers the parent but an 8 pixel border.

The tree functions below (:func:`draw_order`, :func:`resolve_tree`) work on arrays, one row a
node, so a whole interface is placed a level of the tree at a time.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

Length = float | int | str

# Anchor -> (fraction across the parent where the element's same point sits), x then y.
ANCHORS: dict[str, tuple[float, float]] = {
    "top_left": (0.0, 0.0),
    "top": (0.5, 0.0),
    "top_right": (1.0, 0.0),
    "left": (0.0, 0.5),
    "centre": (0.5, 0.5),
    "right": (1.0, 0.5),
    "bottom_left": (0.0, 1.0),
    "bottom": (0.5, 1.0),
    "bottom_right": (1.0, 1.0),
}
_ANCHOR_ALIASES = {
    "middle": "centre",
    "top_centre": "top",
    "bottom_centre": "bottom",
    "centre_left": "left",
    "centre_right": "right",
    "left_top": "top_left",
    "right_top": "top_right",
    "left_bottom": "bottom_left",
    "right_bottom": "bottom_right",
}
UNITS = ("px", "frac")
_LENGTH = re.compile(
    r"^\s*(?:(?P<frac>[+-]?(?:\d+\.?\d*|\.\d+))\s*%)?"
    r"\s*(?P<px>[+-]?\s*(?:\d+\.?\d*|\.\d+))?\s*(?:px)?\s*$"
)
# Columns of a node's spec row: fractions and pixels of x, y, width, height, then the anchor.
SPEC_COLUMNS = 10
_UNBOUNDED = (-math.inf, -math.inf, math.inf, math.inf)


class Rect(NamedTuple):
    """A rectangle in window pixels (y down): the shape of a QuadLayer's rows."""

    left: float
    top: float
    right: float
    bottom: float

    @property
    def width(self) -> float:
        return self.right - self.left

    @property
    def height(self) -> float:
        return self.bottom - self.top

    @property
    def centre(self) -> tuple[float, float]:
        return (self.left + self.right) / 2, (self.top + self.bottom) / 2

    def contains(self, x: float, y: float) -> bool:
        """Whether the point lies inside (left and top edges in, right and bottom out)."""
        return self.left <= x < self.right and self.top <= y < self.bottom

    def inset(self, pixels: float) -> Rect:
        """This rectangle shrunk by ``pixels`` on every side (never inside out)."""
        left, top = self.left + pixels, self.top + pixels
        return Rect(left, top, max(self.right - pixels, left), max(self.bottom - pixels, top))

    def intersect(self, other: Sequence[float]) -> Rect:
        left, top = max(self.left, other[0]), max(self.top, other[1])
        right = max(min(self.right, other[2]), left)
        return Rect(left, top, right, max(min(self.bottom, other[3]), top))

    @classmethod
    def window(cls, width: float, height: float) -> Rect:
        return cls(0.0, 0.0, float(width), float(height))


def normal_anchor(anchor: str) -> str:
    """``anchor`` in its canonical spelling ("center" and "top-left" are taken too)."""
    name = anchor.strip().lower().replace("-", "_").replace(" ", "_").replace("center", "centre")
    name = _ANCHOR_ALIASES.get(name, name)
    if name not in ANCHORS:
        raise ValueError(f"unknown anchor {anchor!r}; expected one of {tuple(ANCHORS)}")
    return name


def parse_length(value: Length, units: str = "px") -> tuple[float, float]:
    """A length as (fraction of the parent's extent, pixels)."""
    if isinstance(value, bool):
        raise ValueError(f"a GUI length must be a number or a string like '50%', got {value!r}")
    if isinstance(value, int | float):
        number = float(value)
        if not math.isfinite(number):
            raise ValueError(f"a GUI length must be finite, got {value!r}")
        return (number, 0.0) if units == "frac" else (0.0, number)
    if isinstance(value, str):
        match = _LENGTH.match(value)
        if match and (match["frac"] is not None or match["px"] is not None):
            frac = float(match["frac"]) / 100.0 if match["frac"] is not None else 0.0
            px = float(match["px"].replace(" ", "")) if match["px"] is not None else 0.0
            return frac, px
    raise ValueError(
        f"bad GUI length {value!r}: use pixels (40), a percentage ('50%') or both ('100%-20')"
    )


@dataclass(frozen=True, slots=True)
class Place:
    """Where an element sits in its parent (see the module's notes): margins ``x, y`` from
    the ``anchor``'s edges inwards, a ``width`` and ``height``; lengths in pixels, or
    fractions of the parent with ``units="frac"`` or a percentage string."""

    x: Length = 0.0
    y: Length = 0.0
    width: Length = 0.0
    height: Length = 0.0
    anchor: str = "top_left"
    units: str = "px"
    spec: tuple[float, ...] = field(init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        if self.units not in UNITS:
            raise ValueError(f"unknown units {self.units!r}; expected one of {UNITS}")
        anchor = normal_anchor(self.anchor)
        object.__setattr__(self, "anchor", anchor)
        parts = [parse_length(v, self.units) for v in (self.x, self.y, self.width, self.height)]
        for name, (frac, px) in zip(("width", "height"), parts[2:], strict=True):
            if frac < 0 or (frac == 0 and px < 0):
                raise ValueError(
                    f"a Place's {name} must not be negative, got {getattr(self, name)!r}"
                )
        spec = tuple(v for part in parts for v in part) + ANCHORS[anchor]
        object.__setattr__(self, "spec", spec)

    @classmethod
    def fill(cls, margin: float = 0.0) -> Place:
        """The whole parent, less ``margin`` pixels on every side."""
        size = f"100%-{2 * margin:g}" if margin >= 0 else f"100%+{-2 * margin:g}"
        return cls(margin, margin, size, size)

    def resolve(self, parent: Sequence[float]) -> Rect:
        """This place in ``parent`` (left, top, right, bottom)."""
        row = resolve_places(np.array([self.spec]), np.array([parent], dtype=np.float64))[0]
        return Rect(*(float(v) for v in row))


def resolve_places(specs: np.ndarray, parents: np.ndarray) -> np.ndarray:
    """Rects (N, 4: left, top, right, bottom) of places ``specs`` (N, 10: Place.spec rows)
    in ``parents`` (N, 4)."""
    specs = np.asarray(specs, dtype=np.float64).reshape(-1, SPEC_COLUMNS)
    parents = np.asarray(parents, dtype=np.float64).reshape(-1, 4)
    pw = parents[:, 2] - parents[:, 0]
    ph = parents[:, 3] - parents[:, 1]
    w = np.maximum(specs[:, 4] * pw + specs[:, 5], 0.0)
    h = np.maximum(specs[:, 6] * ph + specs[:, 7], 0.0)
    ox = specs[:, 0] * pw + specs[:, 1]
    oy = specs[:, 2] * ph + specs[:, 3]
    ax, ay = specs[:, 8], specs[:, 9]
    # Margins point inwards: away from the right or bottom edge on a far anchor.
    left = parents[:, 0] + ax * (pw - w) + np.where(ax > 0.75, -ox, ox)
    top = parents[:, 1] + ay * (ph - h) + np.where(ay > 0.75, -oy, oy)
    return np.column_stack([left, top, left + w, top + h])


@dataclass(eq=False, slots=True)
class Tree:
    """Nodes in draw order (parents before children, siblings by ``order`` then entity):
    ``index`` maps a draw position to the caller's row, ``parent`` is each drawn node's
    parent as a draw position (-1 for a root), ``depth`` its level. Nodes whose parent is
    missing are roots; nodes in a parent cycle are left out (never drawn, never hit)."""

    index: np.ndarray
    parent: np.ndarray
    depth: np.ndarray

    def __len__(self) -> int:
        return len(self.index)


def draw_order(
    entities: Sequence[int], parents: Sequence[int | None], orders: Sequence[float]
) -> Tree:
    """The tree of nodes ``entities`` (rows) with ``parents`` (an entity, or None) and
    sibling ``orders``, in draw order."""
    row_of = {e: i for i, e in enumerate(entities)}
    children: dict[int, list[tuple[float, int, int]]] = {}
    for i, (entity, parent, order) in enumerate(zip(entities, parents, orders, strict=True)):
        key = -1 if parent is None or parent not in row_of or parent == entity else row_of[parent]
        children.setdefault(key, []).append((order, entity, i))
    index: list[int] = []
    parent_pos: list[int] = []
    depth: list[int] = []
    stack = [(row, -1, 0) for _, _, row in sorted(children.get(-1, ()), reverse=True)]
    while stack:
        row, up, level = stack.pop()
        pos = len(index)
        index.append(row)
        parent_pos.append(up)
        depth.append(level)
        kids = children.get(row)
        if kids:
            stack.extend((r, pos, level + 1) for _, _, r in sorted(kids, reverse=True))
    return Tree(
        np.asarray(index, dtype=np.int64),
        np.asarray(parent_pos, dtype=np.int64),
        np.asarray(depth, dtype=np.int64),
    )


def resolve_tree(
    tree: Tree,
    specs: np.ndarray,
    window: Sequence[float],
    visible: np.ndarray,
    clips_children: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rects, clips and shown flags of a tree's nodes, in draw order.

    ``specs`` (N, 10), ``visible`` (N,) and ``clips_children`` (N,) are by the caller's rows;
    the results are by draw position: ``rects`` (M, 4) placed in the parent's rect (the
    ``window`` for roots), ``clips`` (M, 4) the rectangle each node is cut to (infinite for
    none: its ancestors that clip their children, intersected), ``shown`` (M,) whether it and
    every ancestor are visible.
    """
    n = len(tree)
    specs = np.asarray(specs, dtype=np.float64)[tree.index]
    vis = np.asarray(visible, dtype=bool)[tree.index]
    cuts = np.asarray(clips_children, dtype=bool)[tree.index]
    rects = np.zeros((n, 4))
    clips = np.tile(np.asarray(_UNBOUNDED), (n, 1))
    shown = np.zeros(n, dtype=bool)
    if n == 0:
        return rects, clips, shown
    levels = np.argsort(tree.depth, kind="stable")
    bounds = np.searchsorted(tree.depth[levels], np.arange(int(tree.depth.max()) + 2))
    window_row = np.asarray(window, dtype=np.float64).reshape(1, 4)
    for level in range(len(bounds) - 1):
        at = levels[bounds[level] : bounds[level + 1]]
        if level == 0:
            rects[at] = resolve_places(specs[at], np.repeat(window_row, len(at), axis=0))
            shown[at] = vis[at]
            continue
        up = tree.parent[at]
        rects[at] = resolve_places(specs[at], rects[up])
        shown[at] = vis[at] & shown[up]
        inherited = clips[up]
        own = rects[up]
        cut = cuts[up][:, None]
        clips[at] = np.where(
            cut,
            np.column_stack(
                [
                    np.maximum(inherited[:, 0], own[:, 0]),
                    np.maximum(inherited[:, 1], own[:, 1]),
                    np.minimum(inherited[:, 2], own[:, 2]),
                    np.minimum(inherited[:, 3], own[:, 3]),
                ]
            ),
            inherited,
        )
    return rects, clips, shown


def clip_or_none(clip: Sequence[float]) -> tuple[float, float, float, float] | None:
    """A clip row as the frame takes it: None when it cuts nothing."""
    if all(math.isinf(v) for v in clip):
        return None
    return (float(clip[0]), float(clip[1]), float(clip[2]), float(clip[3]))
