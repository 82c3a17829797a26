"""The nature demo's own models: trees, rocks, bushes, a lamp post and the rolling ground.

Everything is generated from engine primitives and procedural textures, so the demo ships
no asset files. Geometry varies per ``seed``; materials (and their textures) come from a
module-level cache keyed by (name, seed), so a forest of different trees still shares a
handful of Material and ImageData objects and batches well. Every model stands with its foot
at the origin (base at y = 0); rocks and bushes dip a few centimetres so they sit into
sloping ground instead of floating over it. Reuse one Model for many entities where you can.
"""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from engine.assets import foliage as foliage_module
from engine.assets import noise as noise_module
from engine.assets import shapes as shapes_module
from engine.assets import textures as textures_module
from engine.assets.cache import cached_arrays, cached_image, mesh_arrays, mesh_from_arrays
from engine.assets.foliage import fern_atlas
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart, compute_normals
from engine.assets.noise import fbm2, fbm3
from engine.assets.normal_maps import luminance, normal_map_from_height
from engine.assets.shapes import (
    box,
    cylinder,
    disk,
    displace,
    icosphere,
    merge,
    plane,
    smooth_normals,
    transform_matrix,
)
from engine.assets.textures import (
    bark_texture,
    dirt_texture,
    grass_texture,
    leaves_texture,
    rock_texture,
    wood_texture,
)

_GENERATORS: dict[str, Callable[[int, int], ImageData]] = {
    "grass": grass_texture,
    "dirt": dirt_texture,
    "rock": rock_texture,
    "bark": bark_texture,
    "leaves": leaves_texture,
    "wood": wood_texture,
}
_TEXTURE_SIZE = 256
# Generated images are cached on disk; editing these modules invalidates them.
_SOURCES = (textures_module, foliage_module, noise_module)
_MESH_SOURCES = (noise_module, shapes_module, sys.modules[__name__])
GRASS_TILE_METRES = 5.0  # one grass texture repeat on the ground (40 across 200 m)
SINK = 0.05  # how far rocks and bushes dip below their foot, hiding their open base


@dataclass(frozen=True, slots=True)
class _Surface:
    texture: str | None
    base_color: tuple[float, float, float, float]
    shine_damper: float
    reflectivity: float
    relief: float = 0.0  # > 0: a normal map from the texture's own brightness, this strong
    glossy_highlights: bool = False  # the texture's brightness is also its specular map
    vertex_shadows: bool = False  # small triangles: shadows per vertex (see Material)
    emissive: tuple[float, float, float] = (0.0, 0.0, 0.0)  # light it gives off (sRGB)
    sway: tuple[float, float, float] = (0.0, 0.0, 0.0)  # Material sway, flutter, sway_height


# How trees, bushes and ferns bend in the wind (Material.sway, flutter, sway_height): a tree's
# trunk and crown share the lean and its height, so they bend as one.
TREE_SWAY = (0.03, 0.0, 5.0)
CROWN_SWAY = (0.03, 0.01, 5.0)
BUSH_SWAY = (0.025, 0.012, 1.0)
FERN_SWAY = (0.05, 0.025, 1.0)


# Foliage, bark and soil are matte (reflectivity 0): their shader variant skips highlights.
_SURFACES: dict[str, _Surface] = {
    "grass": _Surface("grass", (1.0, 1.0, 1.0, 1.0), 4.0, 0.0),
    "bark": _Surface("bark", (1.0, 1.0, 1.0, 1.0), 6.0, 0.0),
    "tree_bark": _Surface("bark", (1.0, 1.0, 1.0, 1.0), 6.0, 0.0, sway=TREE_SWAY),
    "leaves": _Surface(
        "leaves", (1.0, 1.0, 1.0, 1.0), 4.0, 0.0, vertex_shadows=True, sway=CROWN_SWAY
    ),
    "needles": _Surface("leaves", (0.62, 0.82, 0.72, 1.0), 4.0, 0.0, sway=CROWN_SWAY),
    "bush": _Surface(
        "leaves", (0.95, 1.0, 0.75, 1.0), 4.0, 0.0, vertex_shadows=True, sway=BUSH_SWAY
    ),
    "dirt": _Surface("dirt", (1.0, 1.0, 1.0, 1.0), 4.0, 0.0),
    "rock": _Surface("rock", (1.0, 1.0, 1.0, 1.0), 24.0, 0.6, relief=6.0, glossy_highlights=True),
    "wood": _Surface("wood", (1.0, 1.0, 1.0, 1.0), 10.0, 0.08),
    "lantern": _Surface(None, (1.0, 0.94, 0.72, 1.0), 30.0, 1.0, emissive=(0.95, 0.66, 0.32)),
}

_TEXTURES: dict[tuple[str, int], ImageData] = {}
_MATERIALS: dict[tuple[str, int], Material] = {}


def texture(name: str, seed: int = 0) -> ImageData:
    """The shared procedural texture ``name`` ("grass", "bark", ...), generated once per seed."""
    key = (name, seed)
    if key not in _TEXTURES:
        _TEXTURES[key] = cached_image(
            f"texture-{name}-{seed}", lambda: _GENERATORS[name](_TEXTURE_SIZE, seed), _SOURCES
        )
    return _TEXTURES[key]


def material(name: str, seed: int = 0) -> Material:
    """The shared Material ``name`` (a key of the surface table), created once per seed."""
    key = (name, seed)
    if key not in _MATERIALS:
        s = _SURFACES[name]
        tex = texture(s.texture, seed) if s.texture else None
        normal_map = None
        if tex is not None and s.relief > 0:
            normal_map = normal_map_from_height(luminance(tex), s.relief, f"<{name} relief>")
        specular_map = tex if tex is not None and s.glossy_highlights else None
        _MATERIALS[key] = Material(
            name,
            s.base_color,
            tex,
            s.shine_damper,
            s.reflectivity,
            normal_map=normal_map,
            specular_map=specular_map,
            vertex_shadows=s.vertex_shadows,
            emissive=s.emissive,
            sway=s.sway[0],
            flutter=s.sway[1],
            sway_height=s.sway[2],
        )
    return _MATERIALS[key]


FERN_VARIANTS = 4  # the atlas holds 2 x 2 ferns


def fern_material(seed: int = 0) -> Material:
    """Cutout, double-sided and lit from above: foliage that reads well from both sides."""
    key = ("fern", seed)
    if key not in _MATERIALS:
        _MATERIALS[key] = Material(
            "fern",
            texture=cached_image(f"fern-atlas-{seed}", lambda: fern_atlas(256, seed), _SOURCES),
            shine_damper=4.0,
            reflectivity=0.0,
            double_sided=True,
            atlas_rows=2,
            alpha_cutoff=0.5,
            fake_lighting=True,
            vertex_shadows=True,
            sway=FERN_SWAY[0],
            flutter=FERN_SWAY[1],
            sway_height=FERN_SWAY[2],
        )
    return _MATERIALS[key]


def fern(seed: int = 0) -> Model:
    """Three crossed cards showing one atlas cell; MeshRenderer.atlas_index picks the variant."""
    # In XZ facing +Y: stand it up to face +Z, base at y = 0. Its vertices about 0.35 m
    # apart carry the shadows it receives (per vertex: on a CPU rasteriser a cutout's every
    # texel is shaded, hidden or not, and its per-pixel shadow lookups cost more than the rest
    # of it).
    card = plane(1.4, 1.0, 4, 3)
    stand = np.array([[1, 0, 0, 0], [0, 0, -1, 0.5], [0, 1, 0, 0], [0, 0, 0, 1]], np.float32)
    cards = [(card, transform_matrix(rotate_y=k * np.pi / 3) @ stand) for k in range(3)]
    mesh = merge(cards, "fern")
    return Model([ModelPart(mesh, fern_material(seed))], source=f"<procedural fern {seed}>")


def _model_arrays(model: Model) -> dict[str, np.ndarray]:
    arrays: dict[str, np.ndarray] = {}
    for i, part in enumerate(model.parts):
        arrays |= mesh_arrays(part.mesh, f"{i}")
        if part.lod_mesh is not None:
            arrays |= mesh_arrays(part.lod_mesh, f"{i}.lod")
        arrays[f"{i}.matrix"] = part.matrix
        arrays[f"{i}.material"] = np.array(part.material.name)
    return arrays


def _model_from_arrays(arrays: dict[str, np.ndarray], source: str) -> Model:
    parts = []
    for i in range(len({key.split(".")[0] for key in arrays})):
        lod = mesh_from_arrays(arrays, f"{i}.lod") if f"{i}.lod.name" in arrays else None
        material_name = str(arrays[f"{i}.material"])
        mesh = mesh_from_arrays(arrays, f"{i}")
        parts.append(ModelPart(mesh, material(material_name), arrays[f"{i}.matrix"], lod))
    return Model(parts, source=source)


def _cached_model(make: Callable[..., Model]) -> Callable[..., Model]:
    """Generated meshes (noise-displaced spheres) read back from the asset cache on a warm
    start; materials are the shared ones, looked up by name."""

    @functools.wraps(make)
    def cached(*args: object, **kwargs: object) -> Model:
        made: list[Model] = []

        def build() -> dict[str, np.ndarray]:
            made.append(make(*args, **kwargs))
            return _model_arrays(made[-1])

        values = [*map(str, args), *(f"{k}={v}" for k, v in sorted(kwargs.items()))]
        name = f"model-{make.__name__}-" + "-".join(values)
        arrays = cached_arrays(name, (args, sorted(kwargs.items())), build, _MESH_SOURCES)
        source = f"<procedural {make.__name__} {' '.join(values)}>"
        return made[0] if made else _model_from_arrays(arrays, source)

    return cached


def _with_positions(mesh: MeshData, positions: np.ndarray) -> MeshData:
    return MeshData(positions, mesh.normals, mesh.uvs, mesh.indices, name=mesh.name)


def _lumpy_sphere(subdivisions: int, roughness: float, seed: int) -> MeshData:
    """A unit icosphere pushed in and out by 3D fBm: crowns, bushes and rocks."""
    sphere = icosphere(1.0, subdivisions)
    offsets = roughness * fbm3(sphere.positions * 1.6 + seed * 3.7, octaves=3, seed=seed)
    return displace(sphere, offsets)


def _flatten_base(mesh: MeshData, floor: float) -> MeshData:
    """Press everything below ``floor`` flat onto it and lower that base to y = -SINK.

    Faces lying wholly in the base are dropped: the ground hides them, and without them the
    smoothed normals along the rim stay on the visible side instead of bending under.
    """
    pos = mesh.positions.copy()
    below = pos[:, 1] <= floor
    pos[:, 1] = np.maximum(pos[:, 1], floor) - floor - SINK
    tri = mesh.indices.reshape(-1, 3)
    used, visible = np.unique(tri[~below[tri].all(axis=1)], return_inverse=True)
    kept = MeshData(pos[used], mesh.normals[used], mesh.uvs[used], visible, name=mesh.name)
    return smooth_normals(kept)


def _wobble(mesh: MeshData, amount: float, seed: int) -> MeshData:
    """Vary a mesh's radius around Y by a little noise, so stacked cones are not perfect."""
    pos = mesh.positions.copy()
    scale = 1.0 + amount * fbm3(pos * 2.5, octaves=2, seed=seed)
    pos[:, [0, 2]] *= scale[:, None]
    return _with_positions(mesh, pos)


@_cached_model
def pine_tree(seed: int = 0) -> Model:
    """A conifer: a tapering trunk under 3-4 stacked, slightly irregular cones (~130 tris)."""
    rng = np.random.default_rng(seed)
    height = rng.uniform(5.0, 7.5)
    trunk = cylinder(0.03 * height, 0.01 * height, 0.85 * height, 8, caps=False)
    tiers = int(rng.integers(3, 5))
    cones, coarse = [], []
    for i in range(tiers):
        f = i / tiers
        radius = height * (0.26 - 0.15 * f) * rng.uniform(0.9, 1.1)
        cone_h = height * (0.42 - 0.12 * f) * rng.uniform(0.9, 1.1)
        base_y = min(height * (0.2 + 0.6 * f), height - cone_h)
        offset = rng.normal(0.0, 0.03 * radius, 2)
        m = transform_matrix((offset[0], base_y, offset[1]), rng.uniform(0, 2 * np.pi))
        for sides, out in ((14, cones), (7, coarse)):
            out.append((_wobble(cylinder(radius, 0.0, cone_h, sides), 0.12, seed * 31 + i), m))
    return Model(
        [
            ModelPart(trunk, material("tree_bark")),
            ModelPart(merge(cones, "needles"), material("needles"), lod_mesh=merge(coarse)),
        ],
        source=f"<procedural pine_tree {seed}>",
    )


def lumpy_crown(
    radius: float,
    centre_y: float,
    rng: np.random.Generator,
    seed: int,
    angles: np.ndarray,
    side_scale: tuple[float, float] = (0.55, 0.7),
) -> tuple[MeshData, MeshData]:
    """A broad, squashed main lump with smaller lumps bulging out of its sides at ``angles``
    (radians about +Y, each ``side_scale`` of the radius across); and the same lumps a
    subdivision coarser (a quarter of the triangles), the crown's LOD stand-in."""
    lumps = [
        (
            (2, 0.22, seed),
            transform_matrix((0.0, centre_y, 0.0), 0.0, (radius, radius * 0.8, radius)),
        )
    ]
    for k, angle in enumerate(angles):
        spread = 0.7 * radius
        at = (
            np.sin(angle) * spread,
            centre_y - rng.uniform(0.0, 0.35) * radius,
            np.cos(angle) * spread,
        )
        scale = radius * rng.uniform(*side_scale)
        lumps.append(((1, 0.25, seed * 7 + k + 1), transform_matrix(at, angle, scale)))
    return tuple(
        merge([(_lumpy_sphere(s - coarser, r, sd), m) for (s, r, sd), m in lumps], "crown")
        for coarser in (0, 1)
    )


@_cached_model
def broadleaf_tree(seed: int = 0) -> Model:
    """A deciduous tree: a stout trunk into a crown of three lumpy spheres (~500 tris)."""
    rng = np.random.default_rng(seed)
    trunk_h = rng.uniform(1.6, 2.3)
    radius = rng.uniform(1.6, 2.1)
    trunk = cylinder(0.22, 0.12, trunk_h + 0.6 * radius, 8, caps=False)
    angles = rng.uniform(0, 2 * np.pi) + np.array([0.0, 2.4])
    crown, coarse = lumpy_crown(radius, trunk_h + 0.7 * radius, rng, seed, angles)
    return Model(
        [
            ModelPart(trunk, material("tree_bark")),
            ModelPart(crown, material("leaves"), lod_mesh=coarse),
        ],
        source=f"<procedural broadleaf_tree {seed}>",
    )


@_cached_model
def rock(seed: int = 0, size: float = 1.0) -> Model:
    """A boulder about ``size`` metres across: lumpy, flattened and turned per seed (320 tris)."""
    rng = np.random.default_rng(seed)
    scale = size * 0.5 * np.array([1.0, rng.uniform(0.45, 0.7), rng.uniform(0.65, 0.95)])
    placement = transform_matrix(rotate_y=rng.uniform(0, 2 * np.pi), scale=scale)
    mesh, coarse = (
        _flatten_base(merge([(_lumpy_sphere(s, 0.3, seed), placement)]), floor=-0.35 * scale[1])
        for s in (2, 1)
    )
    return Model(
        [ModelPart(mesh, material("rock"), lod_mesh=coarse)], source=f"<procedural rock {seed}>"
    )


@_cached_model
def bush(seed: int = 0) -> Model:
    """A low shrub of three overlapping leafy lumps with a flat base (~240 tris)."""
    rng = np.random.default_rng(seed)
    lumps = []
    for k, angle in enumerate(rng.uniform(0, 2 * np.pi) + np.array([0.0, 2.1, 4.2])):
        r = rng.uniform(0.35, 0.55)
        spread = rng.uniform(0.25, 0.4)
        at = (np.sin(angle) * spread, r * 0.6, np.cos(angle) * spread)
        lumps.append((seed * 5 + k, transform_matrix(at, angle, (r, r * 0.8, r))))
    mesh, coarse = (
        _flatten_base(merge([(_lumpy_sphere(s, 0.25, sd), m) for sd, m in lumps], "bush"), 0.0)
        for s in (1, 0)
    )
    return Model(
        [ModelPart(mesh, material("bush"), lod_mesh=coarse)], source=f"<procedural bush {seed}>"
    )


def tree_stump(seed: int = 0) -> Model:
    """A sawn stump: a bark-covered, slightly flared cylinder with a bare wood top."""
    rng = np.random.default_rng(seed)
    radius, height = rng.uniform(0.25, 0.4), rng.uniform(0.3, 0.55)
    side = cylinder(radius * 1.15, radius, height, 12, caps=False)
    top = merge([(disk(radius, 12), transform_matrix((0.0, height, 0.0)))], "stump_top")
    return Model(
        [ModelPart(side, material("bark")), ModelPart(top, material("wood"))],
        source=f"<procedural tree_stump {seed}>",
    )


def lamp_post() -> Model:
    """A wooden post with an arm and a hanging lantern whose material reads as lit."""
    wood = [
        (box(0.3, 0.25, 0.3), transform_matrix((0.0, 0.125, 0.0))),
        (box(0.14, 2.6, 0.14), transform_matrix((0.0, 1.3, 0.0))),
        (box(0.6, 0.08, 0.08), transform_matrix((0.27, 2.45, 0.0))),
        (cylinder(0.2, 0.0, 0.14, 4), transform_matrix((0.5, 2.28, 0.0), np.pi / 4)),
    ]
    lantern = merge([(box(0.22, 0.3, 0.22), transform_matrix((0.5, 2.13, 0.0)))], "lantern")
    return Model(
        [ModelPart(merge(wood, "post"), material("wood")), ModelPart(lantern, material("lantern"))],
        source="<procedural lamp_post>",
    )


def ground_height(
    x: np.ndarray | float, z: np.ndarray | float, size: float = 200.0, seed: int = 0
) -> np.ndarray:
    """Ground height at world (x, z): gentle fBm hills, rising toward the rim of the world.

    The ground mesh's vertices use exactly this formula, so the demo can stand models on it.
    The rim rise hides the edge of the ``size`` x ``size`` square behind low hills.
    """
    xs, zs = np.asarray(x, dtype=np.float64), np.asarray(z, dtype=np.float64)
    hills = 1.8 * fbm2(xs / 30.0, zs / 30.0, octaves=4, seed=seed)
    r = np.hypot(xs, zs) / (0.5 * size)
    u = np.clip((r - 0.7) / 0.3, 0.0, 1.0)
    return hills + 6.0 * u * u * (3.0 - 2.0 * u)


def ground(size: float = 200.0, segments: int = 64, seed: int = 0) -> Model:
    """The rolling ground: a subdivided plane lifted by :func:`ground_height`, grass-textured."""
    flat = plane(size, size, segments, segments, uv_repeat=size / GRASS_TILE_METRES)
    pos = flat.positions.copy()
    pos[:, 1] = ground_height(pos[:, 0], pos[:, 2], size, seed)
    mesh = MeshData(pos, compute_normals(pos, flat.indices), flat.uvs, flat.indices, name="ground")
    return Model([ModelPart(mesh, material("grass"))], source=f"<procedural ground {seed}>")
