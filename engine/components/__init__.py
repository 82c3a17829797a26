"""Components: plain data, no GL, no logic."""

from engine.components.camera import Camera, FreeFlyController, OrbitController
from engine.components.light import DirectionalLight, PointLight
from engine.components.mesh_renderer import MeshRenderer
from engine.components.transform import Transform

__all__ = [
    "Camera",
    "DirectionalLight",
    "FreeFlyController",
    "MeshRenderer",
    "OrbitController",
    "PointLight",
    "Transform",
]
