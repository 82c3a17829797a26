"""Components: the data systems work on, no GL (a component never holds a GPU object).

A component holds numbers and references to assets. What code one has is about its own
fields, never the world: it checks them when made, so a mistake is an error naming the field
rather than a bad frame later (MeshRenderer, Emitter, Terrain...); it derives what follows
from them (``Terrain`` paints a blend map for the engine's ground layers when given none,
and drops that painting if its ``layers`` are changed to others); and it answers questions
or takes small steps on its own state (``Terrain.spacing``, ``Animator.play`` and
``advance``, ``Transform.look_at``). Everything done each step across entities is a
system's (``engine.systems``).
"""

from engine.components.animation import Animator, Skeleton
from engine.components.audio import Sound
from engine.components.camera import Camera, FreeFlyController, OrbitController
from engine.components.character import CharacterController, ChaseCamera
from engine.components.collider import Collider
from engine.components.grass import Grass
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
from engine.components.light import DirectionalLight, PointLight
from engine.components.mesh_renderer import MeshRenderer
from engine.components.particles import Emitter
from engine.components.sky import Sky
from engine.components.terrain import OnTerrain, Terrain, TerrainLayer
from engine.components.transform import Transform
from engine.components.water import WaterSurface

__all__ = [
    "Animator",
    "Camera",
    "CharacterController",
    "ChaseCamera",
    "Collider",
    "DirectionalLight",
    "Emitter",
    "FreeFlyController",
    "Grass",
    "GuiButton",
    "GuiGroup",
    "GuiImage",
    "GuiNode",
    "GuiPanel",
    "MeshRenderer",
    "OnTerrain",
    "OrbitController",
    "PointLight",
    "PreviewWindow",
    "Skeleton",
    "Sky",
    "Sound",
    "Terrain",
    "TerrainLayer",
    "TextBox",
    "TextLabel",
    "Transform",
    "WaterSurface",
]
