"""python -m engine.view MODEL: look at one model file, to check an asset before using it.

In a window, drag with the left mouse button to orbit and scroll to zoom; it runs until the
window closes (or for --frames N). Headless (--headless, or no display at all) it renders
--frames frames (1) and writes --screenshot (view.png). The camera frames the model's
bounding sphere over a plain grey background, with no ground, so any size of model fits.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from engine.app import App
from engine.assets.image import load_image
from engine.assets.loader import load_model
from engine.assets.mesh import ImageData, Model
from engine.cli import CliParser, parse_size, positive_int, run_cli
from engine.components import Camera, DirectionalLight, MeshRenderer, OrbitController, Transform
from engine.resources import Environment, Viewport

BACKGROUND = (0.42, 0.43, 0.45)
FIT_MARGIN = 1.1
DEFAULT_SCREENSHOT = Path("view.png")


def framing_distance(radius: float, fov_y: float, aspect: float) -> float:
    """How far from its centre a sphere of ``radius`` fills the narrower field of view."""
    half_y = math.radians(fov_y) / 2
    half_x = math.atan(math.tan(half_y) * aspect)
    return radius / math.sin(min(half_y, half_x)) * FIT_MARGIN


def build_view_scene(app: App, model: Model) -> int:
    """The model at the origin, a sun, and an orbit camera around its bounds; the camera."""
    world = app.world
    env = world.resource(Environment)
    env.fog_color, env.fog_density = BACKGROUND, 0.0
    centre, radius = model.bounds()
    radius = max(radius, 1e-3)
    world.create_entity(Transform(), MeshRenderer(model))
    world.create_entity(DirectionalLight())
    target = world.create_entity(Transform(position=centre))
    camera = Camera(near=radius * 0.01, far=radius * 40.0)
    distance = framing_distance(radius, camera.fov_y, world.resource(Viewport).aspect)
    orbit = OrbitController(
        target=target,
        distance=distance,
        yaw=30.0,
        height=0.0,
        min_distance=radius * 0.2,
        max_distance=radius * 20.0,
    )
    entity = world.create_entity(Transform(), camera, orbit)
    app.set_camera(entity)
    return entity


def apply_texture(model: Model, image: ImageData) -> None:
    """Give every untextured part ``image``, keeping its other material settings."""
    for part in model.parts:
        if part.material.texture is None:
            part.material = replace(part.material, texture=image)


def build_parser() -> argparse.ArgumentParser:
    parser = CliParser(
        prog="python -m engine.view",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("model", type=Path, help="a .obj, .gltf or .glb file")
    parser.add_argument("--headless", action="store_true", help="render off-screen, no window")
    parser.add_argument(
        "--size", type=parse_size, default=(1024, 768), metavar="WxH", help="(1024x768)"
    )
    parser.add_argument(
        "--frames",
        type=positive_int,
        metavar="N",
        help="frames to run (headless: 1; window: until closed)",
    )
    parser.add_argument(
        "--texture",
        type=Path,
        metavar="PATH",
        help="image for parts that have no texture (OBJs shipped without an MTL)",
    )
    parser.add_argument(
        "--screenshot",
        type=Path,
        metavar="PATH",
        help=f"PNG written after the last frame (headless: {DEFAULT_SCREENSHOT})",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    model = load_model(args.model)
    if args.texture is not None:
        apply_texture(model, load_image(args.texture))
    app = App(size=args.size, title=f"view {args.model.name}", headless=args.headless or None)
    try:
        build_view_scene(app, model)
        headless = app.window is None
        app.run(args.frames if args.frames is not None else (1 if headless else None))
        screenshot = args.screenshot or (DEFAULT_SCREENSHOT if headless else None)
        if screenshot is not None:
            print(f"wrote {app.screenshot(screenshot)}")
    finally:
        app.close()
    return 0


if __name__ == "__main__":
    sys.exit(run_cli(main, "view"))
