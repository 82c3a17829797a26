"""Render passes and the one place that names their order.

``pre`` passes draw what the main view needs first (shadow maps, water reflection and
refraction) and may call ``Renderer.draw_scene`` with their own camera and clip plane;
``scene`` passes draw the lit world into the main target front to back, sky last (reflections
reuse them); ``surface`` passes draw over it (water refraction and surface); ``transparent``
passes draw blended things that write no depth (particles) after the water, and inside
reflections after the scene passes. All of these draw at the render scale. ``post`` passes
work on the finished 3D frame: the effects (bloom, colour, blur) at the render scale, then
the upscale to the output size;
``overlay`` passes draw the interface on top (GUI, text last), after everything else and
never inside ``draw_scene``, so no reflection holds them.
"""

from __future__ import annotations

from engine.render.passes.base import RenderPass
from engine.render.passes.bloom import BloomPass
from engine.render.passes.entities import EntityPass
from engine.render.passes.grass import GrassPass
from engine.render.passes.gui import GuiPass
from engine.render.passes.impostors import ImpostorPass
from engine.render.passes.particles import ParticlePass
from engine.render.passes.post import BlurPass, ColorPass
from engine.render.passes.previews import PreviewPass
from engine.render.passes.shadow import ShadowPass
from engine.render.passes.sky import SkyPass
from engine.render.passes.terrain import TerrainPass
from engine.render.passes.upscale import UpscalePass
from engine.render.passes.water import WaterPass
from engine.render.passes.water_reflection import WaterReflectionPass
from engine.render.passes.water_refraction import WaterRefractionPass


def default_passes() -> dict[str, list[RenderPass]]:
    """A fresh set of passes per stage, in drawing order."""
    return {
        "pre": [ShadowPass(), WaterReflectionPass(), PreviewPass()],
        "scene": [EntityPass(), ImpostorPass(), TerrainPass(), GrassPass(), SkyPass()],
        "surface": [WaterRefractionPass(), WaterPass()],
        "transparent": [ParticlePass()],
        "post": [BloomPass(), ColorPass(), BlurPass(), UpscalePass()],
        "overlay": [GuiPass()],
    }
