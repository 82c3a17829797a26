"""python -m engine.viewer MODEL: look at one model file, to check an asset before using it.

In a window, drag with the left mouse button to orbit and scroll to zoom; it runs until the
window closes (or for --frames N). Headless (--headless, or no display at all) it renders
--frames frames (1) and writes --screenshot (view.png). The camera frames the model's
bounding sphere over a plain grey background, with no ground, so any size of model fits.
Both sides of every face are drawn (the viewer only: a game culls back faces unless a
material is double-sided), so a face wound the wrong way or flipped normals still show.
A file that is valid but holds no triangles is said so, and the viewer exits with 0.
Missing textures show as a magenta and black checker, with a warning naming the file.

Animated models: --list-animations prints each clip's index, name and length;
--animation CLIP plays a clip (by name or index) from --time T, and headless shows the pose
at T; --dump-joints PATH writes every joint's world-space position at T as JSON
({name: [x, y, z]}), so another tool's answer can be compared with ours.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from engine.animation.clip import find_clip
from engine.animation.posing import pose_at
from engine.app import App
from engine.assets.bmfont import load_font
from engine.assets.loader import load_model
from engine.assets.mesh import Material, Model
from engine.cli import (
    CliParser,
    float_between,
    parse_size,
    positive_int,
    render_scale,
    run_cli,
)
from engine.components import (
    Animator,
    Camera,
    DirectionalLight,
    MeshRenderer,
    OrbitController,
    Skeleton,
    Transform,
)
from engine.font_viewer import build_font_scene
from engine.reload import DevSettings
from engine.resources import Environment, Viewport

BACKGROUND = (0.42, 0.43, 0.45)
FIT_MARGIN = 1.1
DEFAULT_SCREENSHOT = Path("view.png")
FONT_SAMPLE = "The quick brown fox jumps over the lazy dog. AVA Wo 0123"


def framing_distance(radius: float, fov_y: float, aspect: float) -> float:
    """How far from its centre a sphere of ``radius`` fills the narrower field of view."""
    half_y = math.radians(fov_y) / 2
    half_x = math.atan(math.tan(half_y) * aspect)
    return radius / math.sin(min(half_y, half_x)) * FIT_MARGIN


CLIP_SAMPLES = 24  # poses of a clip whose bounds the viewer frames


def clip_bounds(model: Model, clip: int) -> tuple[np.ndarray, float]:
    """The sphere round every pose of ``clip`` (sampled CLIP_SAMPLES times over its length,
    each part skinned as the GPU skins it), so a model that walks or swings stays in view
    all the clip long, not only at its rest pose."""
    skeleton, duration = model.skeleton, model.animations[clip].duration
    points = []
    for time in np.linspace(0.0, duration, CLIP_SAMPLES):
        _, palette = pose_at(skeleton, model.animations, clip, float(time))
        for part in model.parts:
            points.append(_posed(part, palette))
    every = np.concatenate(points)
    low, high = every.min(axis=0), every.max(axis=0)
    centre = (low + high) / 2
    return centre, float(np.linalg.norm(every - centre, axis=1).max())


def _posed(part, palette: np.ndarray) -> np.ndarray:
    """A part's vertices in the model's space, skinned by ``palette`` where it has joints."""
    mesh = part.mesh
    points = np.c_[mesh.positions.astype(np.float64), np.ones(len(mesh.positions))]
    if mesh.joints is None or mesh.weights is None:
        return (points @ np.asarray(part.matrix, np.float64).T)[:, :3]
    slots = np.minimum(mesh.joints.astype(np.int64), len(palette) - 1)
    matrices = np.einsum("vk,vkij->vij", mesh.weights.astype(np.float64), palette[slots])
    return np.einsum("vij,vj->vi", matrices, points)[:, :3]


def build_view_scene(
    app: App, model: Model, animator: Animator | None = None, clip: int | None = None
) -> int:
    """The model at the origin (posed by ``animator`` if given), a sun, and an orbit camera
    around its bounds (over the whole of ``clip`` when given); the camera."""
    world = app.world
    env = world.resource(Environment)
    env.fog_color, env.fog_density = BACKGROUND, 0.0
    centre, radius = model.bounds() if clip is None else clip_bounds(model, clip)
    radius = max(radius, 1e-3)
    shown = world.create_entity(Transform(), MeshRenderer(model))
    if animator is not None:
        world.add_component(shown, Skeleton(model.skeleton))
        world.add_component(shown, animator)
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


def clip_index(model: Model, clip: str) -> int:
    """The clip ``clip`` names (a name or an index); a ValueError lists the clips."""
    if not model.animations:
        raise ValueError(f"{model.source}: the model has no animations")
    try:
        return find_clip(model.animations, clip)
    except KeyError as exc:
        raise ValueError(f"{model.source}: {exc.args[0]}") from None


def animation_lines(model: Model) -> list[str]:
    """``index: name (length s)`` for each clip, for --list-animations."""
    return [f"{i}: {clip.name} ({clip.duration:.3f} s)" for i, clip in enumerate(model.animations)]


def joint_positions(model: Model, clip: int | None, time: float) -> dict[str, list[float]]:
    """Every skin joint's position at ``time`` of ``clip`` (the rest pose when None), the
    model standing at the origin: world space is model space."""
    skeleton = model.skeleton
    if skeleton is None:
        raise ValueError(f"{model.source}: the model has no skeleton")
    if clip is None:
        world = Skeleton(skeleton).world
    else:
        world, _ = pose_at(skeleton, model.animations, clip, time)
    nodes = dict.fromkeys(skeleton.joint_nodes.tolist())
    return {skeleton.names[n]: world[n, :3, 3].round(6).tolist() for n in nodes}


def show_both_sides(model: Model) -> None:
    """Make every part double-sided, so the viewer shows faces from behind too (parts that
    shared a material still share one)."""
    seen: dict[int, Material] = {}
    for part in model.parts:
        key = id(part.material)
        if key not in seen:
            seen[key] = replace(part.material, double_sided=True)
        part.material = seen[key]


def build_parser() -> argparse.ArgumentParser:
    parser = CliParser(
        prog="python -m engine.viewer",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "model", type=Path, nargs="?", help="a .obj, .gltf, .glb or .dae file (or --font)"
    )
    parser.add_argument("--font", type=Path, metavar="FNT", help="preview a BMFont .fnt instead")
    parser.add_argument("--text", default=FONT_SAMPLE, metavar="STRING", help="what --font sets")
    parser.add_argument(
        "--distance-range",
        type=float_between(0.0, 1000.0),
        metavar="PX",
        help="the font is a distance field spanning PX atlas pixels (for files that do not say)",
    )
    parser.add_argument(
        "--blank-pages",
        action="store_true",
        help="draw glyphs as boxes where the font's page images are missing",
    )
    parser.add_argument("--headless", action="store_true", help="render off-screen, no window")
    parser.add_argument(
        "--dev", action="store_true", help="hot reload the files shown as they change (F5: now)"
    )
    parser.add_argument(
        "--render-scale",
        type=render_scale,
        metavar="S|auto",
        help="the 3D view's scale of the window (auto: holds 30 fps on a CPU rasteriser)",
    )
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
        help="image for parts that have no texture (OBJs shipped without an MTL) or whose "
        "texture file is missing",
    )
    parser.add_argument("--animation", metavar="CLIP", help="play a clip, by name or index")
    parser.add_argument(
        "--time",
        type=float_between(0.0, 1e6),
        default=0.0,
        metavar="T",
        help="seconds into the clip: headless shows that pose, a window starts there (0)",
    )
    parser.add_argument(
        "--list-animations", action="store_true", help="print the clips and their lengths"
    )
    parser.add_argument(
        "--dump-joints",
        type=Path,
        metavar="PATH",
        help="write each joint's world position at --time as JSON {name: [x, y, z]}",
    )
    parser.add_argument(
        "--screenshot",
        type=Path,
        metavar="PATH",
        help=f"PNG written after the last frame (headless: {DEFAULT_SCREENSHOT})",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.font is not None:
        return _preview_font(args)
    if args.model is None:
        parser.error("give a MODEL file, or --font FILE.fnt")
    model = load_model(args.model, texture=args.texture)
    if not model.parts:
        print(f"{args.model}: the file holds no triangles; there is nothing to show")
        return 0
    if args.list_animations:
        print("\n".join(animation_lines(model)) or f"{args.model}: no animations")
        return 0
    clip = None if args.animation is None else clip_index(model, args.animation)
    if args.dump_joints is not None:
        joints = joint_positions(model, clip, args.time)
        args.dump_joints.write_text(json.dumps(joints, indent=1))
        print(f"wrote {args.dump_joints} ({len(joints)} joints)")
    show_both_sides(model)

    def build(app: App) -> None:
        animator = None
        if clip is not None:  # headless: held at --time; a window plays on from there
            playing = app.window is not None
            animator = Animator(model.animations, clip, time=args.time, playing=playing)
        build_view_scene(app, model, animator, clip)

    return _show(args, f"view {args.model.name}", build, model)


def _preview_font(args: argparse.Namespace) -> int:
    font = load_font(args.font, args.distance_range, blank_pages=args.blank_pages)
    return _show(args, f"font {args.font.name}", lambda app: build_font_scene(app, font, args.text))


def _show(args: argparse.Namespace, title: str, build, model: Model | None = None) -> int:
    """Open the App, ``build(app)`` what it shows, run it (headless: one frame and a
    screenshot; a window: until it closes) and close it. With ``--dev``, a reloaded
    ``model`` is made two-sided again."""
    app = App(size=args.size, title=title, headless=args.headless or None)
    try:
        build(app)
        if args.render_scale is not None:
            app.quality.render_scale = args.render_scale
        if args.dev:
            app.world.set_resource(DevSettings(hot_reload=True))
            if model is not None:
                app.hot_reload.listeners.append(lambda _: show_both_sides(model))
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
