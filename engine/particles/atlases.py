"""Procedural particle textures: flame and smoke atlases, autumn leaves and a spark's glow.

Each atlas is an ImageData (RGBA8, rows top to bottom) of rows x columns frames; an Emitter
plays them in row-major order over a particle's life (row 0 is the image's top row), so a
fire atlas is a flame's life from a round lick of light to wisps breaking up. Every frame's
alpha falls to 0 before its border (a window keeps the outer pixels clear), so neighbouring
cells never bleed into each other when sampled with linear filtering.

Everything is drawn from engine.assets.noise's hashed lattice: the same seed gives the same
pixels on every machine. The 3D noise runs along (x, y, time), so consecutive frames evolve
smoothly and the emitter's blend between neighbouring frames reads as motion, not a cut.
Transparent texels keep the colour of what is next to them, not black, so mipmaps (which
average colour without alpha weights) do not ring a puff or a leaf with a dark halo.
"""

from __future__ import annotations

import numpy as np

from engine.assets.mesh import ImageData
from engine.assets.noise import fbm3

FRAME = 64  # pixels a side of one atlas frame
FIRE_ATLAS = (4, 4)  # rows, columns
SMOKE_ATLAS = (4, 4)
LEAF_ATLAS = (2, 2)
LEAF_KINDS = ("birch", "maple", "oak", "willow")
_BORDER = 0.93  # beyond this (of the frame's half width) every frame is transparent


def _smoothstep(lo: float, hi: float, t: np.ndarray) -> np.ndarray:
    u = np.clip((t - lo) / (hi - lo), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def _grid(frames: int, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pixel centres of ``frames`` frames: x to the right and y up, both in (-1, 1), and each
    frame's time t from 0 (first) to 1 (last); arrays (frames, size, size)."""
    c = (np.arange(size, dtype=np.float64) + 0.5) / size * 2.0 - 1.0
    shape = (frames, size, size)
    x = np.broadcast_to(c[None, None, :], shape)
    y = np.broadcast_to(-c[None, :, None], shape)
    t = np.linspace(0.0, 1.0, frames) if frames > 1 else np.zeros(1)
    return x, y, np.broadcast_to(t[:, None, None], shape)


def _noise(x: np.ndarray, y: np.ndarray, z: np.ndarray, seed: int, octaves: int = 3) -> np.ndarray:
    """fBm in [-1, 1] at (x, y, z), the shape of x."""
    points = np.stack(np.broadcast_arrays(x, y, z), axis=-1).reshape(-1, 3)
    return fbm3(points, octaves=octaves, seed=seed).reshape(np.shape(x))


def _window(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """1 inside, falling smoothly to exactly 0 at _BORDER of the frame and beyond."""
    edge = np.maximum(np.abs(x), np.abs(y))
    return _smoothstep(_BORDER, _BORDER - 0.12, edge)


def _ramp(t: np.ndarray, stops: list[tuple[float, tuple[float, float, float]]]) -> np.ndarray:
    at = [s for s, _ in stops]
    colours = np.array([c for _, c in stops])
    return np.stack([np.interp(t, at, colours[:, k]) for k in range(3)], axis=-1)


def _tile(frames: np.ndarray, atlas: tuple[int, int]) -> np.ndarray:
    """(F, S, S, 4) frames -> one (rows * S, columns * S, 4) image, frame i at row i // columns."""
    rows, columns = atlas
    _, size, _, channels = frames.shape
    grid = frames.reshape(rows, columns, size, size, channels).transpose(0, 2, 1, 3, 4)
    return grid.reshape(rows * size, columns * size, channels)


def _image(rgb: np.ndarray, alpha: np.ndarray, atlas: tuple[int, int], name: str) -> ImageData:
    rgba = np.concatenate([rgb, alpha[..., None]], axis=-1)
    pixels = np.clip(_tile(rgba, atlas) * 255.0 + 0.5, 0, 255).astype(np.uint8)
    pixels[..., 3][_tile(alpha[..., None], atlas)[..., 0] <= 0.0] = 0
    return ImageData(np.ascontiguousarray(pixels), source=f"<procedural {name}>")


def fire_atlas(seed: int = 0, size: int = FRAME) -> ImageData:
    """16 frames (4 x 4) of a flame tongue licking upward, for additive drawing.

    A teardrop (round foot, tapering tip) whose outline is pushed about by noise rising
    through it, more so higher up. Over the frames the tongue stretches, its foot lifts and
    thins, and noise eats holes into it from the top, so late frames are wisps breaking off.
    Colour follows the heat: a white-yellow core through orange to dark red at the edges.
    """
    frames = FIRE_ATLAS[0] * FIRE_ATLAS[1]
    x, y, t = _grid(frames, size)
    rise = y - 2.4 * t  # the noise field rises through the flame as it lives
    licks = _noise(1.7 * x, 1.5 * rise, 1.3 * t, seed)
    fine = _noise(4.2 * x, 3.6 * rise, 2.1 * t, seed + 1)
    above_foot = np.clip(y + 0.8, 0.0, None)
    xd = x + (0.22 * licks + 0.07 * fine) * (0.25 + above_foot)
    yd = y + 0.08 * fine
    centre = -0.5 + 0.12 * t  # the round foot's middle
    reach = 0.7 + 0.55 * t  # from there to the tip
    s = np.clip((yd - centre) / reach, 0.0, 1.0)
    width = (0.4 - 0.12 * t) * (1.0 - s) ** 0.85 + 1e-3
    below = np.where(yd < centre, (yd - centre) / (0.3 - 0.08 * t), 0.0)
    shape = np.clip(1.0 - (xd / width) ** 2 - below**2, 0.0, 1.0)
    shape = np.where(yd < centre + reach, shape, 0.0)
    foot = _smoothstep(centre - 0.32, centre + 0.12, yd)  # a soft base, not a round blob
    body = shape ** (0.7 + 0.4 * t) * (0.82 + 0.3 * fine) * (0.35 + 0.65 * foot)
    holes = _noise(3.0 * x, 2.6 * rise, 1.7 * t + 5.0, seed + 2)
    tear = t**1.3 * (0.55 + 0.5 * holes) * (0.5 + s)
    density = np.clip(body - tear, 0.0, 1.0) * _window(x, y)
    heat = np.clip(density * (1.25 - 0.55 * s - 0.25 * t), 0.0, 1.0)
    rgb = _ramp(
        heat,
        [
            (0.0, (0.45, 0.04, 0.0)),
            (0.25, (0.85, 0.22, 0.02)),
            (0.5, (1.0, 0.5, 0.08)),
            (0.75, (1.0, 0.78, 0.3)),
            (1.0, (1.0, 0.96, 0.8)),
        ],
    )
    alpha = np.clip(density * 1.8, 0.0, 1.0)
    return _image(rgb, alpha, FIRE_ATLAS, f"fire atlas {seed}")


def smoke_atlas(seed: int = 0, size: int = FRAME) -> ImageData:
    """16 frames (4 x 4) of a smoke puff billowing out and thinning away, alpha-blended.

    A soft round density whose rim is pushed out in lumps by noise; over the frames it grows,
    the lumps roll and the inside thins until noise leaves ragged wisps. Grey-white, lighter
    on top and darker underneath, so a lit puff reads as round.
    """
    frames = SMOKE_ATLAS[0] * SMOKE_ATLAS[1]
    x, y, t = _grid(frames, size)
    r = np.hypot(x, y)
    # Noise on turned axes (value noise's lattice would otherwise square the puff off).
    xr, yr = 0.8 * x - 0.6 * y, 0.6 * x + 0.8 * y
    lumps = _noise(1.5 * xr, 1.5 * yr - 0.7 * t, 1.1 * t, seed + 3)
    swirl = _noise(1.1 * yr, 1.1 * xr, 0.9 * t + 4.0, seed + 4)
    fine = _noise(3.6 * yr, 3.6 * xr - 1.4 * t, 1.9 * t, seed + 1)
    radius = 0.7 + 0.12 * t
    billow = r - radius * (0.2 * lumps + 0.16 * swirl + 0.08 * fine)
    core = _smoothstep(radius, 0.15 * radius, billow) * _smoothstep(0.9, 0.5, r)
    density = core * (0.78 + 0.3 * fine)
    wisps = _noise(2.6 * xr, 2.6 * yr - 1.0 * t, 1.5 * t + 9.0, seed + 2)
    density = density * (1.0 - 0.25 * t) - t**1.3 * 0.4 * (0.6 + 0.6 * wisps)
    density = np.clip(density, 0.0, 1.0) * _window(x, y)
    grey = np.clip(0.84 + 0.14 * y + 0.08 * fine - 0.08 * core, 0.6, 1.0)
    rgb = np.stack([grey * 0.98, grey, grey], axis=-1)
    alpha = np.clip(1.4 * density, 0.0, 1.0)
    return _image(np.clip(rgb, 0.0, 1.0), alpha, SMOKE_ATLAS, f"smoke atlas {seed}")


# Leaf outlines in the leaf's own frame: u across, v along (tip at +1, stalk at -1). Each
# gives how far inside the outline a point is (> 0 inside), in frame units.


def _birch(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Ovate, pointed, finely toothed."""
    s = (v + 0.62) / 1.45  # 0 at the base, 1 at the tip
    width = 0.5 * np.sqrt(np.clip(s, 0, 1)) * np.clip(1.0 - s, 0, 1) ** 0.75 * 1.35
    teeth = 1.0 + 0.06 * np.abs(np.sin(s * 30.0))
    return np.where((s > 0) & (s < 1), width * teeth - np.abs(u), -1.0)


def _maple(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Five pointed lobes around the stalk's end."""
    centre_v = -0.12
    rho = np.hypot(u, v - centre_v)
    theta = np.arctan2(u, v - centre_v)  # 0 towards the tip
    lobes = np.abs(np.cos(2.5 * theta)) ** 2.2
    reach = (0.38 + 0.44 * lobes) * (0.78 + 0.22 * np.cos(theta))
    return reach - rho


def _oak(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Oblong with round lobes down each side."""
    s = (v + 0.7) / 1.55
    envelope = 0.38 * np.clip(s, 0, 1) ** 0.45 * np.clip(1.0 - s, 0, 1) ** 0.4 * 1.5
    lobes = 0.68 + 0.32 * np.abs(np.sin(s * np.pi * 3.5 + 0.3))
    return np.where((s > 0) & (s < 1), envelope * lobes - np.abs(u), -1.0)


def _willow(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Long and narrow, slightly curved."""
    s = (v + 0.8) / 1.7
    u = u - 0.12 * (s - 0.5) ** 2
    width = 0.17 * np.sin(np.pi * np.clip(s, 0, 1)) ** 0.8
    return np.where((s > 0) & (s < 1), width - np.abs(u), -1.0)


_OUTLINES = {"birch": _birch, "maple": _maple, "oak": _oak, "willow": _willow}
_LEAF_COLOURS = {  # sRGB: base tone, and the tone its edges and blotches turn to
    "birch": ((0.86, 0.7, 0.16), (0.6, 0.45, 0.1)),
    "maple": ((0.86, 0.36, 0.07), (0.62, 0.14, 0.04)),
    "oak": ((0.5, 0.3, 0.11), (0.33, 0.18, 0.07)),
    "willow": ((0.44, 0.52, 0.14), (0.66, 0.6, 0.16)),
}


def leaf_atlas(seed: int = 0, size: int = FRAME) -> ImageData:
    """Four autumn leaves (2 x 2 cells, ``LEAF_KINDS`` in row-major order): a yellow birch,
    an orange maple, a brown oak, a green-gold willow, each on a short stalk with a darker
    midrib and noise-mottled colour. Alpha is cut clean (a pixel of antialiasing), for
    alpha-blended particles that may be drawn in any order."""
    kinds = len(LEAF_KINDS)
    x, y, t = _grid(kinds, size)
    tilt = np.radians(18.0)  # stalk to the lower left, tip to the upper right
    u = x * np.cos(tilt) - y * np.sin(tilt)
    v = x * np.sin(tilt) + y * np.cos(tilt)
    u, v = u / 0.86, v / 0.86
    pixel = 2.0 / size / 0.86
    mottle = _noise(3.0 * x, 3.0 * y, 7.0 * t, seed)
    rgb = np.zeros((*x.shape, 3))
    alpha = np.zeros(x.shape)
    for k, kind in enumerate(LEAF_KINDS):
        inside = _OUTLINES[kind](u[k], v[k])
        stalk = np.where((v[k] < -0.45) & (v[k] > -0.98), 0.025 - np.abs(u[k]), -1.0)
        blade = np.clip(inside / pixel + 0.5, 0.0, 1.0)
        stem = np.clip(stalk / pixel + 0.5, 0.0, 1.0)
        alpha[k] = np.maximum(blade, stem)
        base, turn = (np.asarray(c) for c in _LEAF_COLOURS[kind])
        edge = _smoothstep(0.12, 0.0, inside)  # the rim darkens
        blotch = _smoothstep(0.1, 0.6, mottle[k])
        amount = np.clip(0.55 * edge + 0.6 * blotch, 0.0, 1.0)[..., None]
        colour = base + (turn - base) * amount
        colour *= (0.92 + 0.12 * mottle[k])[..., None]
        midrib = _smoothstep(0.03, 0.0, np.abs(u[k])) * (v[k] < 0.7)
        veins = midrib + _smoothstep(0.025, 0.0, np.abs(np.abs(u[k]) - 0.6 * (v[k] + 0.3)))
        veins = np.clip(veins, 0.0, 1.0) * (inside > 0.03) * 0.3
        colour = colour * (1.0 - veins[..., None])
        colour = np.where(stem[..., None] > blade[..., None], turn * 0.8, colour)
        mean = (colour * alpha[k][..., None]).sum((0, 1)) / max(alpha[k].sum(), 1e-9)
        rgb[k] = np.where(alpha[k][..., None] > 0.0, colour, mean)
    alpha *= _window(x, y) > 0.999  # clean cut: a leaf never needs the window's soft ramp
    return _image(np.clip(rgb, 0.0, 1.0), alpha, LEAF_ATLAS, f"leaf atlas {seed}")


def leaf_cells(atlas: ImageData) -> list[ImageData]:
    """The leaf atlas's cells as separate images (an emitter plays all of an atlas's frames
    over each life, so each kind of leaf falls from an emitter of its own)."""
    rows, columns = LEAF_ATLAS
    h, w = atlas.height // rows, atlas.width // columns
    return [
        ImageData(
            np.ascontiguousarray(atlas.pixels[r * h : (r + 1) * h, c * w : (c + 1) * w]),
            source=f"{atlas.source} cell {r * columns + c}",
        )
        for r in range(rows)
        for c in range(columns)
    ]


def spark_texture(size: int = 16) -> ImageData:
    """A single round glow (white core, amber rim) for embers drawn additively."""
    x, y, _ = _grid(1, size)
    r = np.hypot(x, y)[0]
    glow = np.exp(-((r / 0.42) ** 2)) * _smoothstep(0.9, 0.6, r)
    rgb = _ramp(glow, [(0.0, (1.0, 0.45, 0.08)), (0.6, (1.0, 0.75, 0.35)), (1.0, (1.0, 1.0, 0.9))])
    return _image(rgb[None], glow[None], (1, 1), "spark")
