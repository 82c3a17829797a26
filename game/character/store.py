"""The hiker's generated meshes and clips through the asset cache: lofting, skinning and
solving the gait's leg IK take about 0.1 s, a tenth of the demo's start-up, and always give
the same arrays. The cache key covers the source of every module that makes them, so
editing the character invalidates its entry."""

from __future__ import annotations

import sys
from collections.abc import Callable

import numpy as np

from engine.animation import clip as clip_module
from engine.animation import sampling as sampling_module
from engine.animation import skeleton as skeleton_module
from engine.animation.clip import PATHS, AnimationClip, Channel
from engine.animation.sampling import Track
from engine.assets import mesh as mesh_module
from engine.assets import noise as noise_module
from engine.assets.cache import MESH_ARRAYS, Arrays, cached_arrays, mesh_arrays, mesh_from_arrays
from engine.assets.mesh import MeshData

_CLIP_FIELDS = ("nodes", "paths", "interpolations", "keys", "times", "values")
_MAKERS = (".body", ".clips", ".gait", ".loft", ".skeleton", ".texture")


def cached_parts(
    build_meshes: Callable[[], list[MeshData]], build_clips: Callable[[], list[AnimationClip]]
) -> tuple[list[MeshData], list[AnimationClip]]:
    """``build_meshes()`` and ``build_clips()``, or the same read back from the cache."""
    made: list[tuple[list[MeshData], list[AnimationClip]]] = []

    def build() -> Arrays:
        made.append((build_meshes(), build_clips()))
        return _to_arrays(*made[-1])

    makers = [sys.modules[f"game.character{name}"] for name in ("", *_MAKERS)]
    engine_makers = [mesh_module, noise_module, clip_module, sampling_module, skeleton_module]
    sources = [*makers, *engine_makers, sys.modules[__name__]]  # and this layout
    arrays = cached_arrays("hiker", 1, build, sources, _valid)
    return made[0] if made else _from_arrays(arrays)


def _to_arrays(meshes: list[MeshData], clips: list[AnimationClip]) -> Arrays:
    arrays: Arrays = {}
    for m, mesh in enumerate(meshes):
        arrays |= mesh_arrays(mesh, f"mesh{m}")
    for c, clip in enumerate(clips):
        arrays[f"clip{c}.name"] = np.array(clip.name)
        arrays[f"clip{c}.nodes"] = np.array([ch.node for ch in clip.channels], np.int64)
        arrays[f"clip{c}.paths"] = np.array([ch.path for ch in clip.channels])
        arrays[f"clip{c}.interpolations"] = np.array(
            [ch.track.interpolation for ch in clip.channels]
        )
        # Each clip's key times and values run end to end in one array apiece: a few large
        # members read back faster than one pair per channel.
        arrays[f"clip{c}.keys"] = np.array([len(ch.track.times) for ch in clip.channels])
        arrays[f"clip{c}.times"] = np.concatenate([ch.track.times for ch in clip.channels])
        arrays[f"clip{c}.values"] = np.concatenate(
            [ch.track.values.reshape(-1) for ch in clip.channels]
        )
    return arrays


def _count(arrays: Arrays, prefix: str) -> int:
    return sum(1 for key in arrays if key.startswith(prefix) and key.endswith(".name"))


def _valid(arrays: Arrays) -> bool:
    meshes, clips = _count(arrays, "mesh"), _count(arrays, "clip")
    need = [f"mesh{m}.{name}" for m in range(meshes) for name in MESH_ARRAYS]
    need += [f"clip{c}.{name}" for c in range(clips) for name in _CLIP_FIELDS]
    return meshes > 0 and clips > 0 and all(name in arrays for name in need)


def _from_arrays(arrays: Arrays) -> tuple[list[MeshData], list[AnimationClip]]:
    meshes = [mesh_from_arrays(arrays, f"mesh{m}") for m in range(_count(arrays, "mesh"))]
    clips = []
    for c in range(_count(arrays, "clip")):
        nodes, paths = arrays[f"clip{c}.nodes"], arrays[f"clip{c}.paths"]
        interpolations = arrays[f"clip{c}.interpolations"]
        times = np.split(arrays[f"clip{c}.times"], np.cumsum(arrays[f"clip{c}.keys"])[:-1])
        values, start, channels = arrays[f"clip{c}.values"], 0, []
        for node, path, interpolation, when in zip(
            nodes, paths, interpolations, times, strict=True
        ):
            width = PATHS[str(path)]
            size = len(when) * width * (3 if interpolation == "CUBICSPLINE" else 1)
            track = Track(when, values[start : start + size].reshape(-1, width), str(interpolation))
            channels.append(Channel(int(node), str(path), track))
            start += size
        clips.append(AnimationClip(str(arrays[f"clip{c}.name"]), channels))
    return meshes, clips
