"""CPU-side model data that every loader and generator produces and the renderer uploads.

These are plain numpy containers with no GL objects, so loaders can be tested without a
context and the renderer can cache GPU copies by identity (``eq=False`` keeps them hashable).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from engine.errors import AssetError

if TYPE_CHECKING:
    from engine.animation.clip import AnimationClip
    from engine.animation.skeleton import SkeletonData


@dataclass(eq=False, slots=True, weakref_slot=True)
class ImageData:
    """An RGBA8 image, rows top to bottom as files store them; ``source`` names its origin."""

    pixels: np.ndarray  # (height, width, 4) uint8
    source: str = "<generated>"

    @property
    def width(self) -> int:
        return int(self.pixels.shape[1])

    @property
    def height(self) -> int:
        return int(self.pixels.shape[0])

    def __repr__(self) -> str:
        """Its size and source: the pixels would fill the terminal."""
        return f"ImageData({self.width}x{self.height}, source={self.source!r})"


@dataclass(eq=False, slots=True)
class Material:
    """Phong surface parameters; a texture multiplies ``base_color`` when present.

    ``normal_map`` is tangent-space (+Z out of the surface, green = +V). ``specular_map``
    scales ``reflectivity`` per texel by its ``specular_channel``. ``atlas_rows`` > 1 makes the
    texture an N x N atlas indexed by MeshRenderer.atlas_index (0 = top left, row-major).
    Foliage: ``alpha_cutoff`` > 0 discards texels below it, ``double_sided`` skips back-face
    culling, ``fake_lighting`` lights the surface as if its normals pointed up, and
    ``vertex_shadows`` receives the sun's shadows per vertex instead of per pixel: for dense
    meshes whose triangles are a few pixels across (a tree's crown), where that looks the same
    and a CPU rasteriser, shading whole 4x4 blocks for every small triangle, saves most of
    the shadow's cost.

    Light sources: ``emissive`` (sRGB, like ``base_color``) is light the surface gives off,
    added on top of its lit colour and not dimmed by shadow: a lamp's glass glows at night.
    ``unlit`` draws the texture times ``base_color`` as it is, with no lighting at all (a
    screen, a sky card, a marker). Both are fogged like the rest and receive no shadows.

    Vegetation: ``sway`` > 0 bends the mesh in the world's ``Wind`` (shaders/wind.glsl) in
    every pass that draws it (main view, shadows, reflections, impostors). How far a vertex
    moves is marked by its height: at ``sway_height`` metres above the model's origin (its
    foot) a vertex leans ``sway`` metres per m/s of wind, below it by the square of the
    fraction of that height (the foot stays put and a trunk curves), up to 1.5 times it
    above. Parts of one model (trunk and crown) that share ``sway`` and ``sway_height``
    bend as one. ``sway_height`` 0 measures from the mesh's lowest point to its top
    instead: the default for a loaded one-part model. Both scale with the instance.
    ``flutter`` adds a shake of that many metres per m/s at the reference height, with a
    phase per instance (leaves, fronds). A material with ``sway`` 0 (the default) draws
    the plain shaders and costs nothing.
    """

    name: str = "default"
    base_color: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    texture: ImageData | None = None
    shine_damper: float = 10.0
    reflectivity: float = 0.0
    double_sided: bool = False
    normal_map: ImageData | None = None
    specular_map: ImageData | None = None
    specular_channel: str = "r"
    atlas_rows: int = 1
    alpha_cutoff: float = 0.0
    fake_lighting: bool = False
    vertex_shadows: bool = False
    emissive: tuple[float, float, float] = (0.0, 0.0, 0.0)
    unlit: bool = False
    sway: float = 0.0
    flutter: float = 0.0
    sway_height: float = 0.0

    def __post_init__(self) -> None:
        emissive = tuple(float(v) for v in self.emissive)
        if len(emissive) != 3 or not all(math.isfinite(v) and v >= 0.0 for v in emissive):
            raise ValueError(
                f"material {self.name!r}: emissive must be three finite numbers >= 0 "
                f"(an sRGB colour like base_color), got {self.emissive!r}"
            )
        self.emissive = emissive
        if self.specular_channel not in ("r", "g", "b", "a"):
            raise ValueError(f"material {self.name!r}: specular_channel must be r, g, b or a")
        if self.atlas_rows < 1:
            raise ValueError(f"material {self.name!r}: atlas_rows must be at least 1")
        for knob in ("sway", "flutter", "sway_height"):
            value = getattr(self, knob)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"material {self.name!r}: {knob} must be >= 0, got {value}")
        if not 0.0 <= self.alpha_cutoff < 1.0:
            raise ValueError(f"material {self.name!r}: alpha_cutoff must be in [0, 1)")
        if self.normal_map is not None and self.texture is not None:
            normal, colour = self.normal_map, self.texture
            if (normal.width, normal.height) != (colour.width, colour.height):
                raise AssetError(
                    normal.source,
                    f"normal map is {normal.width}x{normal.height} but material "
                    f"{self.name!r} has a {colour.width}x{colour.height} texture",
                )


@dataclass(eq=False, slots=True)
class MeshData:
    """Indexed triangles. Normals and UVs are always present (generated when a file lacks them).

    Skinned meshes also carry ``joints`` (N, 4) uint16 and ``weights`` (N, 4) float32: palette
    slots of the model's skeleton and their weights (an entity with a Skeleton component is
    skinned on the GPU; one without draws the rest pose). ``tangents`` (N, 4: xyz and the
    bitangent's handedness) come from the file or are computed when a normal map needs them;
    ``has_uvs`` is False when the source had no texture coordinates (the UVs are zeros).
    """

    positions: np.ndarray  # (N, 3) float32
    normals: np.ndarray  # (N, 3) float32
    uvs: np.ndarray  # (N, 2) float32
    indices: np.ndarray  # (M,) uint32, M % 3 == 0
    name: str = "mesh"
    joints: np.ndarray | None = None
    weights: np.ndarray | None = None
    tangents: np.ndarray | None = None
    has_uvs: bool = True
    _bounds: tuple[np.ndarray, float] | None = field(default=None, init=False, repr=False)
    _bounds_of: np.ndarray | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        with np.errstate(over="ignore", invalid="ignore"):  # beyond float32: checked below
            self.positions = np.ascontiguousarray(self.positions, dtype=np.float32).reshape(-1, 3)
            self.normals = np.ascontiguousarray(self.normals, dtype=np.float32).reshape(-1, 3)
            self.uvs = np.ascontiguousarray(self.uvs, dtype=np.float32).reshape(-1, 2)
        n = len(self.positions)
        self.indices = np.ascontiguousarray(self.indices, dtype=np.uint32).reshape(-1)
        if len(self.normals) != n or len(self.uvs) != n:
            raise AssetError(self.name, "normals/uvs count does not match positions")
        for what, values in (("positions", self.positions), ("normals", self.normals)):
            if not np.isfinite(values).all():
                raise AssetError(self.name, f"{what} hold NaN, infinity or values beyond float32")
        if not np.isfinite(self.uvs).all():
            raise AssetError(self.name, "uvs hold NaN, infinity or values beyond float32")
        if len(self.indices) % 3:
            raise AssetError(self.name, "index count is not a multiple of 3")
        if len(self.indices) and int(self.indices.max()) >= n:
            raise AssetError(self.name, "index out of range of the vertex array")
        if self.tangents is not None:
            self.tangents = np.ascontiguousarray(self.tangents, dtype=np.float32).reshape(-1, 4)
            if len(self.tangents) != n:
                raise AssetError(self.name, "tangent count does not match positions")

    @property
    def triangle_count(self) -> int:
        return len(self.indices) // 3

    @property
    def vertex_count(self) -> int:
        return len(self.positions)

    def __repr__(self) -> str:
        """Name and counts, not the arrays (``print(model)`` showed every vertex)."""
        extra = "".join(
            f", {what}"
            for what, on in (("skinned", self.joints is not None), ("no uvs", not self.has_uvs))
            if on
        )
        return (
            f"MeshData({self.name!r}, {self.vertex_count} vertices, "
            f"{self.triangle_count} triangles{extra})"
        )

    def bounds(self) -> tuple[np.ndarray, float]:
        """Bounding sphere (centre, radius) in model space, for frustum culling.

        Worked out once per ``positions`` array (nothing edits one in place; assigning a new
        one works it out again): the demo's first frame asked 733 times, 25 ms. The centre is
        read-only, as it is shared between callers.
        """
        if self._bounds is None or self._bounds_of is not self.positions:
            self._bounds, self._bounds_of = _sphere(self.positions), self.positions
        return self._bounds


def _sphere(positions: np.ndarray) -> tuple[np.ndarray, float]:
    """The sphere around the box of ``positions``, its centre read-only."""
    if not len(positions):
        centre, radius = np.zeros(3, np.float32), 0.0
    else:
        lo, hi = positions.min(axis=0), positions.max(axis=0)
        centre = ((lo + hi) * 0.5).astype(np.float32)
        radius = float(np.linalg.norm(positions - centre, axis=1).max())
    centre.flags.writeable = False
    return centre, radius


@dataclass(eq=False, slots=True)
class ModelPart:
    """One mesh drawn with one material, placed by ``matrix`` (4x4) inside the model.

    A normal-mapped material needs tangents, and tangents need UVs: checked here, at load,
    so a bad pairing is an error naming the mesh rather than garbage on screen.
    ``lod_mesh`` is an optional coarser stand-in for ``mesh`` (same place, same material):
    batches far from the eye and the far shadow cascades draw it instead.
    """

    mesh: MeshData
    material: Material
    matrix: np.ndarray = field(default_factory=lambda: np.eye(4, dtype=np.float32))
    lod_mesh: MeshData | None = None

    def __post_init__(self) -> None:
        if self.material.normal_map is None:
            return
        from engine.assets.tangents import compute_tangents

        for mesh in (self.mesh, self.lod_mesh):
            if mesh is None or mesh.tangents is not None:
                continue
            if not mesh.has_uvs:
                raise AssetError(
                    mesh.name,
                    f"material {self.material.name!r} has a normal map but the mesh has no UVs",
                )
            mesh.tangents = compute_tangents(mesh)

    def __repr__(self) -> str:
        lod = "" if self.lod_mesh is None else f", lod {self.lod_mesh.triangle_count} triangles"
        return f"ModelPart({self.mesh!r}, material={self.material.name!r}{lod})"


@dataclass(eq=False, slots=True, weakref_slot=True)
class Model:
    """What a MeshRenderer draws: one or more parts. Entities sharing a Model share batches.

    An animated model also has a ``skeleton`` (``engine.animation.skeleton.SkeletonData``) and
    its ``animations`` (``AnimationClip`` list): every part's mesh then carries ``joints`` and
    ``weights`` indexing the skeleton's palette (a rigid part names one slot with weight 1),
    and ``matrix`` is where the part sits in the rest pose, for entities drawn unanimated.
    """

    parts: list[ModelPart]
    source: str = "<generated>"
    skeleton: SkeletonData | None = None
    animations: list[AnimationClip] = field(default_factory=list)

    @classmethod
    def single(cls, mesh: MeshData, material: Material | None = None) -> Model:
        """A one-part model: the common case for scripts and generated shapes."""
        return cls([ModelPart(mesh, material or Material())], source=mesh.name)

    @property
    def triangle_count(self) -> int:
        return sum(p.mesh.triangle_count for p in self.parts)

    def __repr__(self) -> str:
        """Source and counts: a model's parts hold arrays that would flood the terminal."""
        extra = ""
        if self.skeleton is not None:
            extra += f", skeleton of {len(self.skeleton.names)} nodes"
        if self.animations:
            extra += f", animations {[clip.name for clip in self.animations]}"
        parts = "1 part" if len(self.parts) == 1 else f"{len(self.parts)} parts"
        return f"Model({self.source!r}, {parts}, {self.triangle_count} triangles{extra})"

    def bounds(self) -> tuple[np.ndarray, float]:
        """Bounding sphere of all parts in model space."""
        pts = []
        for p in self.parts:
            c, r = p.mesh.bounds()
            wc = (p.matrix @ np.append(c, 1.0))[:3]
            scale = float(np.linalg.norm(p.matrix[:3, :3], axis=0).max())
            pts.append((wc, r * scale))
        if not pts:
            return np.zeros(3, np.float32), 0.0
        centres = np.array([c for c, _ in pts])
        centre = centres.mean(axis=0)
        radius = max(float(np.linalg.norm(c - centre)) + r for c, r in pts)
        return centre.astype(np.float32), radius


def compute_normals(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Smooth vertex normals, area-weighted, for files that ship none."""
    # float64 throughout: the cross products of far-apart float32 positions overflow float32.
    pos = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    tri = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    normals = np.zeros_like(pos)
    if len(tri):
        a, b, c = pos[tri[:, 0]], pos[tri[:, 1]], pos[tri[:, 2]]
        face = np.cross(b - a, c - a)
        for k in range(3):
            np.add.at(normals, tri[:, k], face)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    usable = (length > 1e-12) & np.isfinite(length)
    with np.errstate(invalid="ignore"):
        normals = np.where(usable, normals / np.where(usable, length, 1.0), [0.0, 1.0, 0.0])
    return normals.astype(np.float32)
