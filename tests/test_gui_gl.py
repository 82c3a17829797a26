"""The GUI on a headless context: plain and distance-field text, buttons in each state and a
preview window, as golden images, with checks that can fail beside each."""

from __future__ import annotations

import numpy as np
import pytest

from engine.components import (
    GuiButton,
    GuiNode,
    GuiPanel,
    MeshRenderer,
    PreviewWindow,
    TextLabel,
    Transform,
)
from engine.components.animation import Animator, Skeleton
from engine.extraction import default_extraction
from engine.gui.layout import Place
from engine.gui.style import TextStyle
from engine.render.framebuffer import RenderTarget, read_pixels
from engine.render.renderer import Renderer
from engine.resources import Environment
from engine.systems.animation import AnimationSystem
from engine.testing import make_world, tick

pytestmark = pytest.mark.gl

SIZE = (256, 128)
TEXT = "Natura: AV Wo 42"


def _render(ctx, world, size=SIZE) -> np.ndarray:
    schedule, renderer, target = default_extraction(), Renderer(ctx), RenderTarget(ctx, size)
    try:
        schedule.run_input(world)
        renderer.render(schedule.run(world), target.fbo)
        return read_pixels(target.fbo)
    finally:
        target.release()
        renderer.release()


def _world(size=SIZE):
    world = make_world(size)
    env = world.resource(Environment)
    env.fog_color, env.fog_density = (0.18, 0.2, 0.25), 0.0
    return world


def _label(world, y: float, size: float, style: TextStyle, font=None) -> None:
    world.create_entity(
        GuiNode(Place(8, y, 240, size * 1.3)),
        TextLabel(TEXT, font=font, size_px=size, style=style),
    )


def test_golden_plain_bitmap_text(ctx, golden):
    from engine.assets.fontgen import generate_font
    from tests.helpers import dejavu_font

    bitmap = generate_font(dejavu_font(), 20, sdf=False)
    assert not bitmap.sdf
    world = _world()
    _label(world, 8, 20, TextStyle(), bitmap)
    _label(world, 40, 20, TextStyle(color=(1.0, 0.8, 0.3, 1.0)), bitmap)
    pixels = _render(ctx, world)
    golden("gui_text_plain", pixels)
    row = pixels[8:30].astype(int)
    assert (row.min(axis=2) > 200).sum() > 80  # white glyph pixels in the first line
    assert (pixels[8:30, 200:] == pixels[0, 0]).all()  # nothing past the text's end


def test_golden_sdf_text_outlined_and_shadowed_at_two_sizes(ctx, golden):
    world = _world()
    fancy = TextStyle(
        outline_width=0.18,
        outline_color=(0.0, 0.0, 0.0, 1.0),
        shadow_offset=(3.0, 3.0),
        shadow_color=(0.0, 0.0, 0.0, 0.6),
    )
    _label(world, 4, 18, fancy)
    _label(world, 34, 56, fancy)
    pixels = _render(ctx, world)
    golden("gui_text_sdf", pixels)
    big = pixels[34:110].astype(int)
    assert (big.min(axis=2) > 220).sum() > 500  # the glyphs' white insides
    assert (big.max(axis=2) < 15).sum() > 300  # their black outline and shadow
    # Crisp when scaled up: few in-between greys at the big glyphs' edges.
    luma = big.mean(axis=2)
    soft = ((luma > 60) & (luma < 190)).sum()
    assert soft < 0.5 * (luma >= 190).sum()


def test_golden_a_button_in_each_state(ctx, golden):
    world = _world()
    for i, state in enumerate(("released", "hover", "pressed", "disabled")):
        world.create_entity(
            GuiNode(Place(8 + i * 62, 40, 56, 36)),
            GuiButton(state.title(), size_px=12, state=state, enabled=state != "disabled"),
        )
    pixels = _render(ctx, world)
    golden("gui_buttons", pixels)
    centres = [pixels[44, 12 + i * 62].astype(int) for i in range(4)]  # inside, off the label
    assert len({tuple(c) for c in centres}) == 4  # each state its own look
    assert (pixels[20, :] == pixels[0, 0]).all()  # nothing above the buttons


def test_golden_a_preview_window_of_the_hiker(ctx, golden):
    from game.character import build_character

    world = _world((160, 200))
    hiker = build_character()
    walker = world.create_entity(
        Transform(position=(30.0, 0.0, 0.0)),
        MeshRenderer(hiker),
        Skeleton(hiker.skeleton),
        Animator(hiker.animations, "walk", time=0.3, playing=False),
    )
    tick(world, AnimationSystem())
    world.create_entity(GuiNode(Place.fill()), GuiPanel(color=(0.1, 0.1, 0.12, 1.0)))
    world.create_entity(
        GuiNode(Place(10, 10, 140, 180)),
        PreviewWindow(entity=walker, distance=3.2, yaw=35.0, pitch=-8.0),
    )
    pixels = _render(ctx, world, (160, 200))
    golden("gui_preview", pixels)
    inside = pixels[10:190, 10:150].astype(int)
    shirt = (inside[..., 0] - inside[..., 2] > 60).sum()  # the red plaid
    assert shirt > 150
    assert (pixels[2, :] == pixels[2, 0]).all()  # the panel round the window is plain
