"""``soak``: a long headless run that makes and drops what a game makes and drops, to show
that GPU objects and memory stay flat.

Every frame a new model (a box of its own size and material) gets ENTITIES_PER_FRAME
entities and the oldest past MAX_ENTITIES are deleted; every LOAD_EVERY frames a textured
model is written as a .glb to a temporary folder, loaded back and placed, and the previous
one's entities deleted; shadows switch on or off every 50 frames; a water tile, a particle
emitter and a text label come and go; the render target is resized twice a cycle. All of
it repeats every CYCLE frames, so checkpoints on whole cycles find the caches that keep
something for a while after its last use (a texture idle for 120 frames) in the same phase
each time: past the warm-up, their GL object counts must be equal and memory within
MEMORY_BOUND_KIB.
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import os
import tempfile
import tracemalloc
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from engine.app import App
from engine.assets.gltf_write import save_glb
from engine.assets.loader import load_model
from engine.assets.mesh import ImageData, Material, MeshData, Model
from engine.assets.shapes import box
from engine.bench.core import SOAK_CYCLE, SOAK_FRAMES, SOAK_WARMUP
from engine.components import (
    Camera,
    DirectionalLight,
    Emitter,
    MeshRenderer,
    Transform,
    WaterSurface,
)
from engine.components.gui import GuiNode, TextLabel
from engine.frame.queue import Batch
from engine.gui.layout import Place
from engine.math.matrices import quat_from_yaw_pitch
from engine.render.gl_objects import GlObjects
from engine.systems.shadow import ShadowSettings
from engine.world import World

CYCLE = SOAK_CYCLE
DEFAULT_SIZE = (320, 240)
RESIZED = (288, 216)  # the other size the target takes each cycle
ENTITIES_PER_FRAME = 20
MAX_ENTITIES = 200
LOAD_EVERY = 25  # frames between glb models
LOADED_COPIES = 5
MEMORY_BOUND_KIB = 1024.0  # growth allowed from the first checkpoint to the last
# Python objects counted at each checkpoint: what a cache holding dropped assets would keep.
ASSET_TYPES = (Model, MeshData, Material, ImageData, Batch)


@dataclass(slots=True)
class Checkpoint:
    """What was alive after ``frame`` frames (a full collection first)."""

    frame: int
    gl: dict[str, int]
    rss_kib: float
    traced_kib: float
    objects: dict[str, int]

    @property
    def gl_total(self) -> int:
        return sum(self.gl.values())


def trim_heap() -> None:
    """Hand the C heap's free pages back to the system (glibc's ``malloc_trim``), so RSS
    counts what is held rather than what the allocator keeps free: measured over a soak,
    the heap's free space swung RSS by 2 MiB either way while what was in use stayed
    within 0.1 MiB. Elsewhere a no-op."""
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6").malloc_trim(0)


def rss_kib() -> float:
    """Resident memory of this process: /proc's current figure on Linux, else the peak."""
    try:
        with open("/proc/self/statm") as statm:
            pages = int(statm.read().split()[1])
        return pages * os.sysconf("SC_PAGE_SIZE") / 1024
    except (OSError, ValueError, IndexError):
        import resource

        return float(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def checkpoint(app: App, frame: int) -> Checkpoint:
    gc.collect()
    trim_heap()
    counts = dict.fromkeys((t.__name__ for t in ASSET_TYPES), 0)
    for obj in gc.get_objects():
        if type(obj) in ASSET_TYPES:
            counts[type(obj).__name__] += 1
    traced = tracemalloc.get_traced_memory()[0] / 1024 if tracemalloc.is_tracing() else 0.0
    return Checkpoint(frame, GlObjects.of(app.ctx).counts(), rss_kib(), traced, counts)


@dataclass(slots=True)
class Churn:
    """The soak's world: what it made and has not dropped yet."""

    app: App
    folder: Path
    boxes: list[int] = field(default_factory=list)
    loaded: list[int] = field(default_factory=list)
    water: int | None = None
    emitter: int | None = None
    label: int | None = None

    @property
    def world(self) -> World:
        return self.app.world

    def step(self, frame: int) -> None:
        """What frame ``frame`` (from 1) makes and drops before it renders."""
        phase = frame % CYCLE
        self._boxes(frame)
        if frame % LOAD_EVERY == 0:
            self._load_model(frame)
        if frame % 50 == 0:
            settings = self.world.resource(ShadowSettings)
            settings.enabled = not settings.enabled
        if phase == 1:
            self.water = self._swap(self.water, WaterSurface(size=12.0, height=-0.2))
        elif phase == 51:
            self.water = self._swap(self.water, None)
        elif phase == 10:
            self.emitter = self._swap(self.emitter, Emitter(rate=200.0, max_particles=300))
        elif phase == 60:
            self.emitter = self._swap(self.emitter, None)
        elif phase == 25:
            self.app.resize(*RESIZED)
        elif phase == 75:
            self.app.resize(*DEFAULT_SIZE)
        if phase == 5:
            self.label = self.world.create_entity(
                GuiNode(Place(8, 8, 200, 24)), TextLabel(f"frame {frame}")
            )
        elif phase == 55 and self.label is not None:
            self.world.delete_entity(self.label)
            self.label = None
        elif self.label is not None:
            self.world.component(self.label, TextLabel).text = f"frame {frame}"

    def _boxes(self, frame: int) -> None:
        # Sizes and colours repeat every cycle (culling, and so what is cached, with them).
        sx, sy, sz = 0.3 + 0.9 * ((np.array([7, 11, 13]) * frame) % CYCLE) / CYCLE
        colour = (0.2 + 0.7 * (frame % CYCLE) / CYCLE, 0.5, 0.4, 1.0)
        model = Model.single(box(sx, sy, sz), Material(base_color=colour))
        for i in range(ENTITIES_PER_FRAME):
            position = ((i % 10) - 4.5, 0.6 + frame % 5 * 0.3, -(i // 10) * 1.5)
            self.boxes.append(
                self.world.create_entity(Transform(position=position), MeshRenderer(model))
            )
        while len(self.boxes) > MAX_ENTITIES:
            self.world.delete_entity(self.boxes.pop(0))

    def _load_model(self, frame: int) -> None:
        """A textured model through the glb writer and loader, replacing the last one."""
        pixels = np.full((16, 16, 4), 255, dtype=np.uint8)
        pixels[..., 0] = np.arange(16, dtype=np.uint8) * 16
        pixels[..., 1] = frame % 256
        material = Material(texture=ImageData(pixels, f"soak-{frame}"), base_color=(1, 1, 1, 1))
        path = self.folder / "soak.glb"
        save_glb(Model.single(box(0.8, 0.8, 0.8), material), path)
        model = load_model(path)
        for entity in self.loaded:
            self.world.delete_entity(entity)
        self.loaded = [
            self.world.create_entity(
                Transform(position=(i * 1.6 - 3.2, 2.5, -3.0)), MeshRenderer(model)
            )
            for i in range(LOADED_COPIES)
        ]

    def _swap(self, entity: int | None, component: object | None) -> int | None:
        """Delete ``entity`` (if any) and make one holding ``component`` (if any)."""
        if entity is not None:
            self.world.delete_entity(entity)
        if component is None:
            return None
        position = (0.0, 1.0, -2.0) if isinstance(component, Emitter) else (0.0, 0.0, 0.0)
        return self.world.create_entity(Transform(position=position), component)


def build_soak(app: App) -> None:
    """The lasting part of the scene: a sun, shadow settings and a camera on the boxes."""
    world = app.world
    world.set_resource(ShadowSettings(map_size=512))
    world.create_entity(DirectionalLight(direction=(-0.4, -1.0, -0.3)))
    camera = world.create_entity(
        Transform(position=(0.0, 4.0, 9.0), rotation=quat_from_yaw_pitch(0.0, -20.0)), Camera()
    )
    app.set_camera(camera)


def run_soak(
    frames: int = SOAK_FRAMES,
    warmup: int = SOAK_WARMUP,
    every: int = 1000,
    folder: Path | None = None,
) -> dict:
    """Run the churn for ``frames`` frames and check it at ``warmup`` and every ``every``
    frames after (whole cycles), and at the last whole cycle; the .glb models are written
    in ``folder`` (a temporary one by default). Tracing Python allocations (tracemalloc)
    slows the run somewhat; it is what tells Python's growth from the allocator's and the
    driver's in RSS."""
    if warmup % CYCLE or every % CYCLE or warmup < CYCLE or frames < warmup + CYCLE:
        raise ValueError(
            f"soak: warm-up and checkpoints fall on whole cycles of {CYCLE} frames, and at "
            f"least one cycle follows the warm-up (frames {frames}, warm-up {warmup})"
        )
    last = frames - frames % CYCLE
    marks = {warmup, last, *range(warmup + every, last, every)}
    tracing = tracemalloc.is_tracing()
    if not tracing:
        tracemalloc.start()
    app = App(size=DEFAULT_SIZE, headless=True)
    # Scale 1: a checkpoint's GL objects must not hang on whether the auto scale had its own
    # target at that moment.
    app.quality.render_scale = 1.0
    checkpoints: list[Checkpoint] = []
    try:
        build_soak(app)
        with tempfile.TemporaryDirectory(prefix="natura-soak-") as temporary:
            churn = Churn(app, Path(folder or temporary))
            for frame in range(1, frames + 1):
                churn.step(frame)
                app.run(1)
                if frame in marks:
                    checkpoints.append(checkpoint(app, frame))
    finally:
        app.close()
        if not tracing:
            tracemalloc.stop()
    return soak_result(checkpoints, app.stats.errors)


def soak_result(checkpoints: list[Checkpoint], errors: list[str]) -> dict:
    """The JSON shape: every checkpoint, the first and last compared, and whether the run
    stayed flat (GL objects and asset objects equal, memory within MEMORY_BOUND_KIB)."""
    start, end = checkpoints[0], checkpoints[-1]
    growth = {
        "rss_kib": end.rss_kib - start.rss_kib,
        "traced_kib": end.traced_kib - start.traced_kib,
    }
    flat = (
        start.gl == end.gl
        and start.objects == end.objects
        and all(value <= MEMORY_BOUND_KIB for value in growth.values())
    )
    return {
        "checkpoints": [
            {
                "frame": c.frame,
                "gl": c.gl,
                "gl_total": c.gl_total,
                "rss_kib": c.rss_kib,
                "traced_kib": c.traced_kib,
                "objects": c.objects,
            }
            for c in checkpoints
        ],
        "growth": growth,
        "memory_bound_kib": MEMORY_BOUND_KIB,
        "flat": flat,
        "errors": list(errors),
    }


def soak_rows(result: dict) -> list[tuple[str, str, str]]:
    """(metric, first checkpoint, last checkpoint) rows for the table."""
    start, end = result["checkpoints"][0], result["checkpoints"][-1]
    rows = [("frame", str(start["frame"]), str(end["frame"]))]
    rows.append(("GL objects", str(start["gl_total"]), str(end["gl_total"])))
    for kind in sorted(start["gl"].keys() | end["gl"].keys()):
        rows.append((f"  {kind}", str(start["gl"].get(kind, 0)), str(end["gl"].get(kind, 0))))
    rows.append(("RSS KiB", f"{start['rss_kib']:.0f}", f"{end['rss_kib']:.0f}"))
    rows.append(("traced Python KiB", f"{start['traced_kib']:.0f}", f"{end['traced_kib']:.0f}"))
    for name in start["objects"]:
        rows.append((f"live {name}", str(start["objects"][name]), str(end["objects"][name])))
    rows.append(("flat", "", "yes" if result["flat"] else "NO"))
    return rows
