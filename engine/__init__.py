"""Natura: a Python ECS engine for real-time natural environments.

The public API is re-exported here. ``App`` (and anything else touching OpenGL) is imported on
first use, so ``import engine.components`` in a unit test never loads moderngl or pyglet.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from engine.animation.events import AnimationEvent, AnimationEvents
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart
from engine.audio import SilentBackend, SoundSource, load_sound
from engine.collision import TriggerEvents
from engine.components import (
    Animator,
    Camera,
    CharacterController,
    ChaseCamera,
    Collider,
    DirectionalLight,
    Emitter,
    FreeFlyController,
    Grass,
    GuiButton,
    GuiGroup,
    GuiImage,
    GuiNode,
    GuiPanel,
    MeshRenderer,
    OnTerrain,
    OrbitController,
    PointLight,
    PreviewWindow,
    Skeleton,
    Sky,
    Sound,
    Terrain,
    TerrainLayer,
    TextBox,
    TextLabel,
    Transform,
    WaterSurface,
)
from engine.components.light import FlickerLight
from engine.deprecation import moved
from engine.errors import AssetError, ContextError, EngineError, ShaderError
from engine.gui.layout import Place
from engine.instances import place_instances
from engine.picking import RaycastHit
from engine.quality import QualitySettings
from engine.reload import DevSettings
from engine.resources import ActiveCamera, Clock, Environment, Input, TimeOfDay, Viewport
from engine.spawning import rotation, spawn
from engine.systems.animation import AnimationSystem
from engine.systems.audio import AudioSettings, AudioSystem, play_sound
from engine.systems.base import (
    FRAME_STAGES,
    SIMULATION_STAGES,
    ExtractionSystem,
    Stage,
    System,
)
from engine.systems.batches import BatchSystem
from engine.systems.camera import CameraSystem
from engine.systems.character import CharacterSystem
from engine.systems.chase import ChaseCameraSystem
from engine.systems.daynight import DayNightSystem
from engine.systems.flicker import FlickerSystem
from engine.systems.grass import GrassSystem
from engine.systems.gui import GuiRenderSystem, GuiSystem
from engine.systems.particle_draws import ParticleRenderSystem
from engine.systems.particles import ParticleSystem
from engine.systems.post import PostSystem
from engine.systems.previews import PreviewSystem
from engine.systems.reload_key import ReloadKey
from engine.systems.shadow import ShadowSettings, ShadowSystem
from engine.systems.skinned import SkinnedSystem
from engine.systems.sky import SkySystem
from engine.systems.terrain import TerrainSystem
from engine.systems.terrain_follow import TerrainFollowSystem
from engine.systems.transform import TransformSystem
from engine.systems.view import ViewSystem
from engine.systems.water import WaterSettings, WaterSystem
from engine.systems.weather import WeatherSystem
from engine.weather import Weather
from engine.wind import Wind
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
    "BatchSystem",
    "Camera",
    "CameraSystem",
    "CharacterController",
    "CharacterSystem",
    "ChaseCamera",
    "ChaseCameraSystem",
    "Clock",
    "Collider",
    "ContextError",
    "DayNightSystem",
    "DevSettings",
    "DirectionalLight",
    "Emitter",
    "EngineError",
    "Environment",
    "ExtractionSystem",
    "FlickerLight",
    "FlickerSystem",
    "FreeFlyController",
    "Grass",
    "GrassSystem",
    "GuiButton",
    "GuiGroup",
    "GuiImage",
    "GuiNode",
    "GuiPanel",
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
    "Place",
    "PointLight",
    "PostSystem",
    "PreviewSystem",
    "PreviewWindow",
    "QualitySettings",
    "RaycastHit",
    "ReloadKey",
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
    "TextBox",
    "TextLabel",
    "TimeOfDay",
    "Transform",
    "TransformSystem",
    "TriggerEvents",
    "ViewSystem",
    "Viewport",
    "WaterSettings",
    "WaterSurface",
    "WaterSystem",
    "Weather",
    "WeatherSystem",
    "Wind",
    "World",
    "load_image",
    "load_model",
    "load_sound",
    "place_instances",
    "play_sound",
    "rotation",
    "spawn",
]

_LAZY = {
    "App": ("engine.app", "App"),
    "load_image": ("engine.assets.image", "load_image"),
    "load_model": ("engine.assets.loader", "load_model"),
}


# Old names, for one release (each warns once).
_deprecated = moved("engine", {"RenderSystem": "engine.systems.batches:BatchSystem"})


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    return _deprecated(name)
