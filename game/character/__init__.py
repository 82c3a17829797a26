"""The demo's own animated character: a hiker in a felt hat, flannel shirt and boots, with a
backpack and bedroll, skinned to a 17-joint skeleton, with "idle", "walk" and "run" clips.

Everything is generated, geometry, texture and key frames alike, one concern per module:
``skeleton`` (measurements, joints, bind pose), ``texture`` (the 128x128 texture), ``loft``
and ``body`` (the lofted, skinned mesh), ``gait`` (the walk and run with their leg IK) and
``clips`` (the idle pose and the key frames). This module puts them together into one Model
and keeps the names the game and the tests use. ``python -m game.character OUT.glb`` writes
the character as binary glTF.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from engine.assets.mesh import Material, Model, ModelPart
from engine.cli import CliParser
from game.character.body import LOD_DETAIL, build_mesh
from game.character.clips import (
    CLIP_NAMES,
    IDLE,
    IDLE_PERIOD,
    KEYS_PER_CYCLE,
    RUN,
    WALK,
    build_clips,
)
from game.character.gait import RUN_PERIOD, RUN_SPEED, WALK_PERIOD, WALK_SPEED
from game.character.skeleton import HEIGHT, JOINT_NAMES, build_skeleton
from game.character.store import cached_parts
from game.character.texture import build_texture

__all__ = [
    "CLIP_NAMES",
    "HEIGHT",
    "IDLE",
    "IDLE_PERIOD",
    "JOINT_NAMES",
    "KEYS_PER_CYCLE",
    "LOD_DETAIL",
    "RUN",
    "RUN_PERIOD",
    "RUN_SPEED",
    "WALK",
    "WALK_PERIOD",
    "WALK_SPEED",
    "build_character",
    "main",
]


def build_character() -> Model:
    """The hiker: one skinned part (identity matrix) with one textured material and a coarser
    stand-in (``build_mesh(LOD_DETAIL)``) for distance and the far shadow cascades, its
    skeleton and the idle, walk and run clips. Faces +Z, feet at y = 0, about 1.82 m tall."""
    material = Material("hiker", texture=build_texture(), shine_damper=8.0, reflectivity=0.04)
    (mesh, lod), clips = cached_parts(lambda: [build_mesh(), build_mesh(LOD_DETAIL)], build_clips)
    return Model(
        [ModelPart(mesh, material, lod_mesh=lod)],
        source="<procedural hiker>",
        skeleton=build_skeleton(),
        animations=clips,
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = CliParser(
        prog="python -m game.character",
        description="Write the demo's animated hiker as a binary glTF (.glb) file.",
    )
    parser.add_argument("output", type=Path, help="the .glb file to write")
    args = parser.parse_args(argv)
    from engine.assets.gltf_write import save_glb  # pygltflib: only when writing one

    print(save_glb(build_character(), args.output))
    return 0
