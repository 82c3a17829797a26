"""Levels of detail per instance: each batch in view split by its instances' distance from
the eye into full meshes, stand-ins and impostors, with cross-fade bands between them.

Vectorised over every instance of every batch at once (a forest in view is a few hundred
batches of tens of trees), so the per-batch Python is only the pieces it hands out.
"""

from __future__ import annotations

import itertools
import math
from collections import defaultdict

import numpy as np

from engine.batching.coverage import hidden_behind_nearer
from engine.batching.instance_culling import InstanceCuller
from engine.batching.merge import Piece
from engine.frame.impostors import ImpostorDraw, impostor_draws
from engine.frame.queue import Batch
from engine.math.frustum import spheres_visible
from engine.quality import QualitySettings

# Metres a fade band's instances reach past it: the shader measures the gap in float32.
FADE_MARGIN = 0.25
EDGE_STEP = 5.0  # metres: budgeted edges move in these steps (see budgeted_edges)
Levels = list[tuple[np.ndarray, np.ndarray, tuple[float, float]]]
# The main view's (view_projection, projection[1, 1], (width, height)): see coverage.py.
Screen = tuple[np.ndarray, float, tuple[int, int]]


def detail_levels(gap: np.ndarray, edges: list[float], fraction: float) -> Levels:
    """Per level of detail (one more than ``edges``, the ascending gaps where one level
    gives way to the next): the mask of instances it draws whole, the mask of those it
    draws fading (within ``fraction / 2`` of an edge's distance of one of its edges, and a
    little more, so the shader's own measure of the gap lands inside), and its (lower,
    upper) edges."""
    bounds = [-math.inf, *edges, math.inf]
    # No fraction, no band: every instance is drawn whole at exactly one level.
    margin = FADE_MARGIN if fraction > 0 else 0.0
    reach = {e: 0.5 * fraction * abs(e) + margin for e in bounds if math.isfinite(e)}
    out = []
    for lower, upper in itertools.pairwise(bounds):
        low, high = reach.get(lower, 0.0), reach.get(upper, 0.0)
        solid = (gap >= lower + low) & (gap < upper - high)
        fade = (np.abs(gap - lower) < low) | (np.abs(gap - upper) < high)
        out.append((solid, fade, (lower, upper)))
    return out


def split_by_detail(
    culler: InstanceCuller,
    visible: list[Batch],
    eye,
    quality: QualitySettings,
    lods: bool = True,
    planes: np.ndarray | None = None,
    screen: Screen | None = None,
    one_by_one: tuple[float, float] | None = None,
) -> tuple[list[Piece], list[ImpostorDraw]]:
    """``visible`` (nearest first) as pieces (engine.batching.merge), each batch split,
    instance by instance, into levels of detail: nearer than ``quality.lod_distance`` (drawn
    in full), past it (drawn with the part's stand-in, if it has one; not when ``lods`` is
    off) and past ``quality.impostor_distance`` (impostors, static batches only), so a cell
    of forest round the camera draws its far trees coarse and its farthest as quads. An
    instance near (``quality.lod_fade_fraction``) a level's edge is drawn by both levels
    (``fade`` pieces), which dither against each other. Where too many instances are in
    view, both distances come nearer (:func:`budgeted_edges`, by the settings' budgets).
    Impostors are one draw per model and band, across all batches, of the instances inside
    the frustum ``planes`` (when given: batches are culled whole, impostors one by one, as
    their rows are written every frame anyway), less those nearer instances almost surely
    hide on the ``screen`` (engine.batching.coverage) when it is given. With ``one_by_one``
    (pixels per radian, min pixels: a secondary view's narrow frustum) every level's
    instances are culled one by one against ``planes``, and those spanning under min pixels
    left out. Vectorised over every instance of every batch: the Python per batch is only
    the pieces it hands out."""
    lod_limit, impostor_limit = quality.lod_distance, quality.impostor_distance
    lods, impostors = lods and math.isfinite(lod_limit), math.isfinite(impostor_limit)
    if not (lods or impostors or one_by_one):
        return [Piece(b) for b in visible], []
    eye = np.asarray(eye, dtype=np.float64)
    kinds: dict[tuple[bool, bool], list[int]] = defaultdict(list)
    for index, batch in enumerate(visible):
        coarse = lods and batch.lod_mesh is not None
        # Skinned batches pose every frame; atlas cells would each need their own bake.
        quads = impostors and batch.palettes is None and batch.material.atlas_rows == 1
        if coarse or quads or one_by_one:
            kinds[coarse, quads].append(index)
    split: dict[int, list[Piece]] = {}
    far_pieces: dict[tuple, list[np.ndarray]] = defaultdict(list)
    gaps = {kind: _gaps_of(culler, [visible[i] for i in kinds[kind]], eye) for kind in kinds}
    seen = {
        kind: None if planes is None else spheres_visible(planes, g[3], g[4])
        for kind, g in gaps.items()
    }
    if one_by_one is not None:
        pixels_per_radian, min_pixels = one_by_one
        for kind, (_, _, _, centres, radii) in gaps.items():
            far = np.linalg.norm(centres - eye, axis=1)
            seen[kind] &= radii / np.maximum(far, 1e-6) * pixels_per_radian >= min_pixels
    if screen is not None and gaps:
        _drop_hidden(seen, gaps, screen)
    lod_limit, impostor_limit = budgeted_edges(
        np.concatenate([g[2] for g in gaps.values()]) if gaps else np.zeros(0),
        lod_limit if lods else math.inf,
        impostor_limit if impostors else math.inf,
        quality.full_detail_budget,
        quality.stand_in_budget,
    )
    for (coarse, quads), indices in kinds.items():
        edges = [lod_limit] * coarse + [impostor_limit] * quads
        counts, starts, gap = gaps[coarse, quads][:3]
        levels = detail_levels(gap, edges, quality.lod_fade_fraction)
        inside = seen[coarse, quads]
        if quads:
            _impostor_pieces(culler, visible, indices, levels.pop(), inside, starts, far_pieces)
        if one_by_one is not None:
            levels = [(solid & inside, fade & inside, window) for solid, fade, window in levels]
        whole = np.add.reduceat(levels[0][0].astype(np.int32), starts) == counts
        bands = []  # per mesh level and kind: its mask, marks and each batch's nearest gap
        for level, (solid, fade, window) in enumerate(levels):
            for mask, band in ((solid, None), (fade, window)):
                near, far = coarse and level == 0, coarse and level == 1
                nearest = np.minimum.reduceat(np.where(mask, gap, np.inf), starts).tolist()
                bands.append((mask, near, far, band, nearest))
        ends = (starts + counts).tolist()
        for j in np.flatnonzero(~whole).tolist():
            index, start, end = indices[j], starts[j], ends[j]
            split[index] = [
                Piece(visible[index], mask[start:end], near, far, band, nearest[j])
                for mask, near, far, band, nearest in bands
                if nearest[j] < math.inf
            ]
    out = [piece for i, b in enumerate(visible) for piece in split.get(i, (Piece(b),))]
    return out, impostor_draws(far_pieces, eye)


def _impostor_pieces(
    culler: InstanceCuller,
    visible: list[Batch],
    indices: list[int],
    level: tuple[np.ndarray, np.ndarray, tuple[float, float]],
    inside: np.ndarray | None,
    starts: list[int],
    far_pieces: dict[tuple, list[np.ndarray]],
) -> None:
    """Add to ``far_pieces`` the impostor rows of each batch's instances at the impostor
    level (and inside the view, where ``inside`` is given), by model and fade edge."""
    solid, fade, window = level
    if inside is not None:
        solid, fade = solid & inside, fade & inside
    ends = [*starts[1:], len(solid)]
    for mask, fade_from in ((solid, None), (fade, window[0])):
        for j in np.flatnonzero(np.add.reduceat(mask.astype(np.int32), starts)).tolist():
            batch = visible[indices[j]]
            far_pieces[batch.mesh, batch.material, fade_from].append(
                culler.impostor_rows_of(batch)[mask[starts[j] : ends[j]]]
            )


def _drop_hidden(seen: dict, gaps: dict, screen: Screen) -> None:
    """Clear, in ``seen``, the instances nearer ones hide (all kinds' instances in view
    cover; those outside it are already cleared)."""
    kinds = list(gaps)
    shown = np.concatenate(
        [np.ones(len(gaps[k][2]), bool) if seen[k] is None else seen[k] for k in kinds]
    )
    gap, centres, radii = (np.concatenate([gaps[k][i] for k in kinds])[shown] for i in (2, 3, 4))
    shown[shown] = ~hidden_behind_nearer(centres, radii, gap, *screen)
    start = 0
    for kind in kinds:
        end = start + len(gaps[kind][2])
        seen[kind] = shown[start:end]
        start = end


def budgeted_edges(
    gap: np.ndarray, lod_limit: float, impostor_limit: float, full: int, coarse: int
) -> tuple[float, float]:
    """The LOD and impostor distances for this frame: the configured ones, drawn nearer
    where more instances in view would fall inside them than the ``full`` and ``coarse``
    (stand-in) budgets allow, so a forest ten times as dense costs about the same in meshes
    (it hides what is past its nearest trees anyway). Rounded down to EDGE_STEP metres, so
    a camera turning in an even forest keeps its sub-batches; infinite limits stay so."""
    if math.isfinite(lod_limit) and len(gap) > full:
        kth = float(np.partition(gap, full)[full])
        lod_limit = min(lod_limit, max(math.floor(kth / EDGE_STEP) * EDGE_STEP, EDGE_STEP))
    meshes = full + coarse if math.isfinite(lod_limit) else full
    if math.isfinite(impostor_limit) and len(gap) > meshes:
        kth = float(np.partition(gap, meshes)[meshes])
        floor = lod_limit + EDGE_STEP if math.isfinite(lod_limit) else EDGE_STEP
        impostor_limit = min(impostor_limit, max(math.floor(kth / EDGE_STEP) * EDGE_STEP, floor))
    return lod_limit, impostor_limit


def _gaps_of(
    culler: InstanceCuller, batches: list[Batch], eye: np.ndarray
) -> tuple[np.ndarray, ...]:
    """Every instance's gap from the eye, all batches' in one array, and its bounds:
    (counts, starts, gap, centres, radii)."""
    spheres = [culler.spheres_of(b) for b in batches]
    counts = np.array([len(s.radii) for s in spheres])
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    centres = np.concatenate([s.centres for s in spheres])
    radii = np.concatenate([s.radii for s in spheres])
    return counts, starts.tolist(), np.linalg.norm(centres - eye, axis=1) - radii, centres, radii
