"""Natura: a Python ECS engine for real-time natural environments.

The public API is re-exported here. ``App`` (and anything else touching OpenGL) is imported on
first use, so ``import engine.components`` in a unit test never loads moderngl or pyglet.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from engine.animation.events import AnimationEvent, AnimationEvents
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart
from engine.audio import SilentBackend, SoundSource, load_sound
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
    Sound,
    Terrain,
    TerrainLayer,
    Transform,
    WaterSurface,
)
from engine.errors import AssetError, ContextError, EngineError, ShaderError
from engine.instances import place_instances
from engine.particles.flicker import FlickerSystem
from engine.picking import RaycastHit
from engine.quality import QualitySettings
from engine.resources import ActiveCamera, Clock, Environment, Input, TimeOfDay, Viewport
from engine.spawning import spawn
from engine.systems.animation import AnimationSystem
from engine.systems.audio import AudioSettings, AudioSystem, play_sound
from engine.systems.base import (
    FRAME_STAGES,
    SIMULATION_STAGES,
    ExtractionSystem,
    Stage,
    System,
)
from engine.systems.camera import CameraSystem
from engine.systems.daynight import DayNightSystem
from engine.systems.gui import GuiRenderSystem, GuiSystem
from engine.systems.particle_draws import ParticleRenderSystem
from engine.systems.particles import ParticleSystem
from engine.systems.previews import PreviewSystem
from engine.systems.render import RenderSystem
from engine.systems.shadow import ShadowSettings, ShadowSystem
from engine.systems.skinned import SkinnedSystem
from engine.systems.sky import SkySystem
from engine.systems.terrain import TerrainFollowSystem, TerrainSystem
from engine.systems.transform import TransformSystem
from engine.systems.view import ViewSystem
from engine.systems.water import WaterSettings, WaterSystem
from engine.world import World

if TYPE_CHECKING:
    from engine.app import App

__all__ = [
    "FRAME_STAGES",
    "SIMULATION_STAGES",
    "ActiveCamera",
    "AnimationEvent",
    "AnimationEvents",
    "AnimationSystem",
    "Animator",
    "App",
    "AssetError",
    "AudioSettings",
    "AudioSystem",
    "Camera",
    "CameraSystem",
    "Clock",
    "ContextError",
    "DayNightSystem",
    "DirectionalLight",
    "Emitter",
    "EngineError",
    "Environment",
    "ExtractionSystem",
    "FlickerSystem",
    "FreeFlyController",
    "GuiRenderSystem",
    "GuiSystem",
    "ImageData",
    "Input",
    "Material",
    "MeshData",
    "MeshRenderer",
    "Model",
    "ModelPart",
    "OnTerrain",
    "OrbitController",
    "ParticleRenderSystem",
    "ParticleSystem",
    "PointLight",
    "PreviewSystem",
    "QualitySettings",
    "RaycastHit",
    "RenderSystem",
    "ShaderError",
    "ShadowSettings",
    "ShadowSystem",
    "SilentBackend",
    "Skeleton",
    "SkinnedSystem",
    "Sky",
    "SkySystem",
    "Sound",
    "SoundSource",
    "Stage",
    "System",
    "Terrain",
    "TerrainFollowSystem",
    "TerrainLayer",
    "TerrainSystem",
    "TimeOfDay",
    "Transform",
    "TransformSystem",
    "ViewSystem",
    "Viewport",
    "WaterSettings",
    "WaterSurface",
    "WaterSystem",
    "World",
    "load_image",
    "load_model",
    "load_sound",
    "place_instances",
    "play_sound",
    "spawn",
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
