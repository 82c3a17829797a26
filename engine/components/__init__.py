"""Components: plain data, no GL, no logic."""

from engine.components.animation import Animator, Skeleton
from engine.components.audio import Sound
from engine.components.camera import Camera, FreeFlyController, OrbitController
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
    "DirectionalLight",
    "Emitter",
    "FreeFlyController",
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
