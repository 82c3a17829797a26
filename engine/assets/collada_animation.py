"""COLLADA animations: key-framed transform elements of scene nodes, turned into TRS clips.

pycollada reads an ``<animation>``'s sources but not its samplers or channels, so those are read
here from its XML. A channel targets ``node-id/sid`` (a ``<matrix>``, ``<translate>``,
``<rotate>`` or ``<scale>`` of that node, whole) or one member of it (``.X``/``.Y``/``.Z``/
``.ANGLE`` or ``(i)``). Every animated node's local matrix is rebuilt from its transform stack
at the union of its channels' key times, converted to the engine's up axis and decomposed into
translation, rotation and scale channels (LINEAR, or STEP when every sampler of that node
says STEP; BEZIER and the other curves are sampled at their keys, i.e. as LINEAR).

Clips: each ``<animation_clip>`` of ``library_animation_clips`` becomes one clip of the
animations it instances, its key times measured from its ``start``; a file without clips gets
one clip holding every animation, named after the file.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.etree.ElementTree import Element

import numpy as np

from engine.animation.clip import AnimationClip, Channel
from engine.animation.sampling import Track
from engine.errors import AssetError
from engine.math.transforms import decompose

_SIZES = {"matrix": 16, "translate": 3, "rotate": 4, "scale": 3}
_MEMBERS = {"X": 0, "Y": 1, "Z": 2, "ANGLE": 3}
_TARGET = re.compile(r"^([^/]+)/([^./()]+)(?:\.(\w+)|\((\d+)\))?$")


def element_matrices(tag: str, values: np.ndarray) -> np.ndarray:
    """Matrices (K, 4, 4) of a transform element's values (K, n): rotate is axis + degrees."""
    values = np.asarray(values, dtype=np.float64)
    count = len(values)
    if tag == "matrix":
        return values.reshape(count, 4, 4).copy()
    out = np.repeat(np.eye(4)[None], count, axis=0)
    if tag == "translate":
        out[:, :3, 3] = values
    elif tag == "scale":
        out[:, [0, 1, 2], [0, 1, 2]] = values
    else:  # rotate: Rodrigues' formula
        axis = values[:, :3]
        length = np.linalg.norm(axis, axis=1, keepdims=True)
        x, y, z = (axis / np.where(length > 1e-12, length, 1.0)).T
        angle = np.radians(values[:, 3])
        c, s = np.cos(angle), np.sin(angle)
        t = 1.0 - c
        out[:, :3, :3] = np.stack(
            [
                np.stack([t * x * x + c, t * x * y - s * z, t * x * z + s * y], -1),
                np.stack([t * x * y + s * z, t * y * y + c, t * y * z - s * x], -1),
                np.stack([t * x * z - s * y, t * y * z + s * x, t * z * z + c], -1),
            ],
            axis=1,
        )
    return out


def local_name(element: Element) -> str:
    """An element's tag without its XML namespace."""
    return element.tag.rsplit("}", 1)[-1]


def element_values(element: Element, path: Path) -> np.ndarray:
    """The numbers a transform element holds, checked against its kind's size."""
    tag = local_name(element)
    try:
        values = np.array([float(v) for v in (element.text or "").split()], dtype=np.float64)
    except ValueError:
        raise AssetError(path, f"<{tag}> holds something that is not a number") from None
    if len(values) != _SIZES[tag] or not np.isfinite(values).all():
        raise AssetError(path, f"<{tag}> needs {_SIZES[tag]} finite numbers, has {len(values)}")
    return values


@dataclass(slots=True)
class _Keys:
    """One channel: which element (and component, or all) it sets, at which times."""

    element: Element
    component: int | None
    times: np.ndarray
    values: np.ndarray  # (K, n)
    step: bool


@dataclass(slots=True)
class ClipKeys:
    """A clip before it meets the skeleton: channels per scene-node index."""

    name: str
    nodes: dict[int, list[_Keys]] = field(default_factory=dict)


class AnimationReader:
    """Reads the animation library against the scene: ``node_ids`` maps a node id to the
    scene-node indices it names (an instanced library node can appear twice) and ``stacks``
    holds every scene node's transform elements with their static matrices."""

    def __init__(
        self,
        doc: Any,
        path: Path,
        node_ids: dict[str, list[int]],
        stacks: list[list[tuple[Element, np.ndarray]]],
    ) -> None:
        self.doc, self.path = doc, path
        self.node_ids, self.stacks = node_ids, stacks
        root = doc.xmlnode.getroot()
        self.all_ids = {e.get("id") for e in root.iter() if e.get("id")}
        self.by_id: dict[str, tuple[Element, dict]] = {}
        for animation in doc.animations:
            for element in animation.xmlnode.iter(doc.tag("animation")):
                if element.get("id"):
                    self.by_id[element.get("id")] = (element, animation.sourceById)
        self.clip_elements = [
            clip
            for library in root.findall(doc.tag("library_animation_clips"))
            for clip in library.findall(doc.tag("animation_clip"))
        ]

    def clips(self, stem: str) -> list[ClipKeys]:
        if not self.clip_elements:
            everything = [(a.xmlnode, a.sourceById) for a in self.doc.animations]
            clips = [self._clip(stem or "default", everything, 0.0)]
        else:
            clips = [self._clip_element(i, c) for i, c in enumerate(self.clip_elements)]
        return [clip for clip in clips if clip.nodes]

    def _clip_element(self, index: int, element: Element) -> ClipKeys:
        name = element.get("name") or element.get("id") or f"clip{index}"
        try:
            start = float(element.get("start") or 0.0)
        except ValueError:
            raise AssetError(self.path, f"animation clip {name!r} has a bad start") from None
        parts = []
        for instance in element.findall(self.doc.tag("instance_animation")):
            url = instance.get("url") or ""
            if not url.startswith("#") or url[1:] not in self.by_id:
                raise AssetError(self.path, f"animation clip {name!r} instances missing {url!r}")
            parts.append(self.by_id[url[1:]])
        return self._clip(name, parts, start)

    def _clip(self, name: str, parts: list[tuple[Element, dict]], start: float) -> ClipKeys:
        clip = ClipKeys(name)
        for element, sources in parts:
            samplers = {s.get("id"): s for s in element.iter(self.doc.tag("sampler"))}
            for channel in element.iter(self.doc.tag("channel")):
                self._channel(clip, channel, samplers, sources, start)
        return clip

    def _channel(self, clip: ClipKeys, channel: Element, samplers, sources, start) -> None:
        target = channel.get("target") or ""
        match = _TARGET.match(target)
        if match is None:
            raise AssetError(self.path, f"animation channel target {target!r} is not supported")
        node_id, sid, member, index = match.groups()
        if node_id not in self.node_ids:
            if node_id in self.all_ids:
                return  # animates a camera, light or material: not something the engine moves
            raise AssetError(self.path, f"animation channel targets missing node {node_id!r}")
        source = (channel.get("source") or "").lstrip("#")
        if source not in samplers:
            raise AssetError(self.path, f"animation channel {target!r}: no sampler {source!r}")
        times, values, step = self._sampler(samplers[source], sources, target)
        for node in self.node_ids[node_id]:
            element = next((e for e, _ in self.stacks[node] if e.get("sid") == sid), None)
            if element is None:
                raise AssetError(
                    self.path, f"animation channel {target!r}: node has no transform {sid!r}"
                )
            tag = local_name(element)
            if tag not in _SIZES:
                raise AssetError(self.path, f"animation channel {target!r}: cannot animate <{tag}>")
            component = self._component(tag, member, index, target)
            width = 1 if component is not None else _SIZES[tag]
            if values.size != len(times) * width:
                raise AssetError(
                    self.path,
                    f"animation channel {target!r}: {values.size} output numbers for "
                    f"{len(times)} keys of {width}",
                )
            keys = _Keys(element, component, times - start, values.reshape(len(times), width), step)
            clip.nodes.setdefault(node, []).append(keys)

    def _component(self, tag: str, member, index, target: str) -> int | None:
        if member is None and index is None:
            return None
        component = _MEMBERS.get(member.upper(), -1) if member else int(index)
        if (
            tag == "matrix"
            or not 0 <= component < _SIZES[tag]
            or (tag != "rotate" and member == "ANGLE")
        ):
            raise AssetError(self.path, f"animation channel {target!r}: unsupported member")
        return component

    def _sampler(
        self, sampler: Element, sources: dict, target: str
    ) -> tuple[np.ndarray, np.ndarray, bool]:
        inputs = {i.get("semantic"): (i.get("source") or "").lstrip("#") for i in sampler}
        found = {}
        for semantic in ("INPUT", "OUTPUT", "INTERPOLATION"):
            ref = inputs.get(semantic)
            if ref is None:
                if semantic == "INTERPOLATION":
                    continue
                raise AssetError(
                    self.path, f"animation channel {target!r}: sampler lacks {semantic}"
                )
            if ref not in sources:
                raise AssetError(self.path, f"animation channel {target!r}: no source {ref!r}")
            found[semantic] = sources[ref].data
        try:
            times = np.asarray(found["INPUT"], dtype=np.float64).reshape(-1)
            values = np.asarray(found["OUTPUT"], dtype=np.float64).reshape(-1)
        except (TypeError, ValueError):
            raise AssetError(
                self.path, f"animation channel {target!r}: keys are not numbers"
            ) from None
        if not len(times) or not np.isfinite(times).all() or np.any(np.diff(times) <= 0.0):
            raise AssetError(
                self.path, f"animation channel {target!r}: key times are not increasing"
            )
        if not np.isfinite(values).all():
            raise AssetError(self.path, f"animation channel {target!r}: values are not finite")
        names = np.asarray(found.get("INTERPOLATION", ["LINEAR"])).reshape(-1)
        return times, values, bool(len(names)) and all(str(n) == "STEP" for n in names)


def build_clip(
    clip: ClipKeys,
    stacks: list[list[tuple[Element, np.ndarray]]],
    skeleton_index: dict[int, int],
    convert: Callable[[np.ndarray], np.ndarray],
    path: Path,
) -> AnimationClip:
    """The clip's channels on skeleton nodes: each animated node's local matrix at the union
    of its key times, converted by ``convert`` and decomposed into TRS."""
    channels: list[Channel] = []
    for node, keys in clip.nodes.items():
        times = np.unique(np.concatenate([k.times for k in keys]))
        local = np.repeat(np.eye(4)[None], len(times), axis=0)
        for element, static in stacks[node]:
            mine = [k for k in keys if k.element is element]
            if not mine:
                local = local @ static
                continue
            values = np.repeat(element_values(element, path)[None], len(times), axis=0)
            for k in mine:
                sampled = _sample(k, times)
                if k.component is None:
                    values = sampled
                else:
                    values[:, k.component] = sampled[:, 0]
            local = local @ element_matrices(local_name(element), values)
        translations, rotations, scales = decompose(convert(local))
        interpolation = "STEP" if all(k.step for k in keys) else "LINEAR"
        target = skeleton_index[node]
        for name, values in (
            ("translation", translations),
            ("rotation", rotations),
            ("scale", scales),
        ):
            channels.append(Channel(target, name, Track(times, values, interpolation)))
    return AnimationClip(clip.name, channels)


def _sample(keys: _Keys, times: np.ndarray) -> np.ndarray:
    """A channel's values (T, n) at ``times``: held outside its keys, LINEAR or STEP between."""
    k = np.clip(np.searchsorted(keys.times, times, side="right") - 1, 0, len(keys.times) - 1)
    if keys.step or len(keys.times) == 1:
        return keys.values[k]
    k = np.minimum(k, len(keys.times) - 2)
    t0, t1 = keys.times[k], keys.times[k + 1]
    s = np.clip((times - t0) / (t1 - t0), 0.0, 1.0)[:, None]
    return keys.values[k] + s * (keys.values[k + 1] - keys.values[k])
