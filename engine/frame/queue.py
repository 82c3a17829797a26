"""The render queue: plain data the extraction systems write and the passes read.

Each section has one writer (see ``engine.systems.base.FRAME_STAGES``): the view (camera,
lights, fog), ``batches`` (and ``impostors``), ``skinned``, ``particles``, ``terrain``,
``sky``, ``shadows``, ``water``. No GL here, so systems can build it and tests can assert on
it without a context.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from engine.assets.cubemap import CubeMapData
from engine.assets.mesh import Material, MeshData
from engine.frame.detail import DetailSettings
from engine.frame.grass import GrassFrame
from engine.frame.gui import GuiFrame, PreviewView
from engine.frame.impostors import ImpostorDraw
from engine.frame.particles import ParticleDraw
from engine.frame.post import PostSettings
from engine.frame.terrain import TerrainDraws
from engine.frame.water import WaterFrame
from engine.frame.wind import WindFrame
from engine.resources import Environment

MAX_POINT_LIGHTS = 4
_ENVIRONMENT = Environment()  # a frame whose view system did not run keeps the default fog
_batch_ids = itertools.count(1)


@dataclass(slots=True)
class CameraView:
    view: np.ndarray
    projection: np.ndarray
    position: np.ndarray
    near: float
    far: float

    @property
    def view_projection(self) -> np.ndarray:
        return self.projection @ self.view

    @classmethod
    def identity(cls) -> CameraView:
        """At the origin looking down -Z through identity matrices: the view of a frame
        whose view system did not run (or failed)."""
        eye = np.eye(4, dtype=np.float32)
        return cls(eye, eye.copy(), np.zeros(3, np.float32), 0.1, 1000.0)


@dataclass(slots=True)
class Lights:
    """The sun and every point light in the scene; each batch names the (at most
    MAX_POINT_LIGHTS) that reach it in ``Batch.lights``. ``point_range`` is the distance at
    which a light's contribution falls below a visible level."""

    sun_direction: np.ndarray = field(
        default_factory=lambda: np.array([-0.4, -1.0, -0.3], dtype=np.float32)
    )
    sun_color: np.ndarray = field(default_factory=lambda: np.ones(3, dtype=np.float32))
    ambient: float = 0.15
    point_positions: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.float32))
    point_colors: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.float32))
    point_attenuation: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.float32))
    point_range: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))


@dataclass(eq=False, slots=True)
class Batch:
    """Instances of one (mesh, material); ``version`` changes whenever ``matrices`` does."""

    mesh: MeshData
    material: Material
    rows: np.ndarray
    part_matrix: np.ndarray
    matrices: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 4), np.float32))
    atlas: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))
    centre: np.ndarray = field(default_factory=lambda: np.zeros(3, np.float32))
    radius: float = 0.0
    lights: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    casts_shadows: bool = True
    lod_mesh: MeshData | None = None  # the part's far stand-in, if it has one
    # Skinned batches: each instance's skin palette (N, P, 3, 4), the top three rows of its
    # joint matrices in model space; the mesh's joints index P. None for static batches.
    palettes: np.ndarray | None = None
    # Drawn with lod_mesh: a main-view sub-batch of the instances past the LOD distance.
    far: bool = False
    # Drawn with mesh, whatever the sub-batch's bounds: instances nearer than the LOD distance.
    near: bool = False
    # A sub-batch in a cross-fade band: the gaps (lower, upper; +-inf for none) across which
    # it fades in and out (over the detail section's lod_fade_fraction of each). None: whole.
    fade: tuple[float, float] | None = None
    # A merged batch's nearest member's gap from its view's eye (its own bounds, spanning
    # every member, would say nearer: per-pixel shadows and the full mesh for far trees).
    # None: the gap is the bounds'.
    gap: float | None = None
    version: int = 0
    built_tick: int = -1
    id: int = field(default_factory=lambda: next(_batch_ids))

    @property
    def instance_count(self) -> int:
        return len(self.rows)

    @property
    def triangle_count(self) -> int:
        return self.mesh.triangle_count * len(self.rows)

    def gap_to(self, eye) -> float:
        """How far the nearest of its bounds is from ``eye`` (0 or less inside them)."""
        return math.dist(self.centre.tolist(), np.asarray(eye).tolist()) - self.radius


@dataclass(slots=True)
class ShadowCascade:
    """One cascade: world -> light clip matrix, the view depths it covers, what it draws.

    ``casters`` change seldom (their map is kept between frames); ``movers`` (skinned
    characters) change every frame they move, and are drawn over a copy of the casters' map,
    so a walking character does not redraw the forest around it."""

    view_projection: np.ndarray
    near: float
    far: float
    texel: float
    casters: list[Batch] = field(default_factory=list)
    movers: list[Batch] = field(default_factory=list)


@dataclass(slots=True)
class ShadowFrame:
    """The sun's shadow maps to draw and sample this frame."""

    cascades: list[ShadowCascade]
    map_size: int
    distance: float
    fade: float
    filter_taps: int | None
    vertex_distance: float = math.inf  # batches wholly beyond it receive per vertex


@dataclass(slots=True)
class SkyDraw:
    """The skybox: two of the sky's cube maps blended, and the sun and moon discs.

    ``cubemaps`` lists all the sky's maps (the renderer keeps those on the GPU); the shader
    samples ``cubemaps[first]`` and ``cubemaps[second]`` mixed by ``blend`` (0: first only).
    Directions are world-space unit vectors; ``rotation`` turns the maps about +Y (radians).
    Colours are linear.
    """

    cubemaps: tuple[CubeMapData, ...]
    first: int
    second: int
    blend: float
    rotation: float
    to_sun: np.ndarray
    to_moon: np.ndarray
    sun_disc: np.ndarray
    moon_disc: np.ndarray
    glow: np.ndarray
    overcast: float = 0.0  # 0-1: how far the dome is greyed over by cloud (weather)


@dataclass(frozen=True, slots=True)
class WeatherFrame:
    """What the weather does to the surfaces this frame (engine.weather, written by the
    view): ``wetness`` darkens and glosses the ground, ``snow_cover`` whitens it, ``rain``
    (0-1) rings the water with drops' ripples, ``time`` (seconds) moves them."""

    wetness: float = 0.0
    snow_cover: float = 0.0
    rain: float = 0.0
    time: float = 0.0


@dataclass(slots=True)
class RenderQueue:
    """One frame's snapshot; every section has a default, so a frame whose system failed
    (or was removed) draws without that section."""

    camera: CameraView = field(default_factory=CameraView.identity)
    lights: Lights = field(default_factory=Lights)
    fog_color: tuple[float, float, float] = _ENVIRONMENT.fog_color
    fog_density: float = _ENVIRONMENT.fog_density
    fog_gradient: float = _ENVIRONMENT.fog_gradient
    weather: WeatherFrame = field(default_factory=WeatherFrame)
    # The quality knobs the passes read (see engine.frame.detail; written by the view).
    detail: DetailSettings = field(default_factory=DetailSettings)
    # Entity batches in the camera's frustum, nearest first (see engine.systems.batches).
    batches: list[Batch] = field(default_factory=list)
    # Every batch whose GPU buffers must stay: all of the world's, and the sub-batches that
    # secondary views (shadow cascades, reflections) draw this frame.
    live_batch_ids: set[int] = field(default_factory=set)
    culled_batches: int = 0
    # Static instances past the impostor distance, one draw per model (see engine.systems.batches).
    impostors: list[ImpostorDraw] = field(default_factory=list)
    # Skinned (animated) batches in view, nearest first (see engine.systems.skinned).
    skinned: list[Batch] = field(default_factory=list)
    # Particle emitters in view, farthest first (see engine.systems.particle_draws).
    particles: list[ParticleDraw] = field(default_factory=list)
    # Plane (a, b, c, d): geometry where a*x + b*y + c*z + d < 0 is clipped away. The default
    # keeps everything; water reflections and refractions set it to cut at the surface.
    clip_plane: np.ndarray = field(default_factory=lambda: np.array([0, 0, 0, 1], np.float32))
    # Terrain chunks inside the camera's frustum, nearest first (see engine.systems.terrain).
    terrain: TerrainDraws = field(default_factory=TerrainDraws)
    # Grass blades on the terrain near the camera (see engine.systems.grass); None: none.
    grass: GrassFrame | None = None
    shadows: ShadowFrame | None = None
    sky: SkyDraw | None = None
    # Water tiles in view and their reflections (see engine.systems.water); None: no water.
    water: WaterFrame | None = None
    # The wind that sways vegetation (see engine.frame.wind); None: still air, nothing sways.
    wind: WindFrame | None = None
    # The interface, drawn over everything (see engine.systems.gui); never in reflections.
    gui: GuiFrame = field(default_factory=GuiFrame)
    # The GUI's preview windows' scenes (see engine.systems.previews).
    previews: list[PreviewView] = field(default_factory=list)
    # The post effects to draw on the 3D frame (see engine.systems.post); default: none.
    post: PostSettings = field(default_factory=PostSettings)

    @property
    def draw_calls(self) -> int:
        return len(self.batches)

    @property
    def triangles(self) -> int:
        return sum(b.triangle_count for b in self.batches)
