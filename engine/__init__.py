"""Natura: a Python ECS engine for real-time natural environments.

The public API is re-exported here. ``App`` (and anything else touching OpenGL) is imported on
first use, so ``import engine.components`` in a unit test never loads moderngl or pyglet.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart
from engine.components import (
    Animator,
    Camera,
    DirectionalLight,
    Emitter,
    FreeFlyController,
    MeshRenderer,
    OnTerrain,
    OrbitController,
    PointLight,
    Skeleton,
    Sky,
    Terrain,
    TerrainLayer,
    Transform,
    WaterSurface,
)
from engine.errors import AssetError, ContextError, EngineError, ShaderError
from engine.instances import place_instances
from engine.resources import ActiveCamera, Clock, Environment, Input, TimeOfDay, Viewport
from engine.systems.base import ExtractionSystem, System
from engine.systems.shadow import ShadowSettings
from engine.world import World

if TYPE_CHECKING:
    from engine.app import App

__all__ = [
    "ActiveCamera",
    "Animator",
    "App",
    "AssetError",
    "Camera",
    "Clock",
    "ContextError",
    "DirectionalLight",
    "Emitter",
    "EngineError",
    "Environment",
    "ExtractionSystem",
    "FreeFlyController",
    "ImageData",
    "Input",
    "Material",
    "MeshData",
    "MeshRenderer",
    "Model",
    "ModelPart",
    "OnTerrain",
    "OrbitController",
    "PointLight",
    "ShaderError",
    "ShadowSettings",
    "Skeleton",
    "Sky",
    "System",
    "Terrain",
    "TerrainLayer",
    "TimeOfDay",
    "Transform",
    "Viewport",
    "WaterSurface",
    "World",
    "load_image",
    "load_model",
    "place_instances",
]

_LAZY = {
    "App": ("engine.app", "App"),
    "load_image": ("engine.assets.image", "load_image"),
    "load_model": ("engine.assets.loader", "load_model"),
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'engine' has no attribute {name!r}")
