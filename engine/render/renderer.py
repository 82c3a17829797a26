"""The Renderer: GPU caches and the ordered passes that turn a RenderQueue into pixels."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import moderngl
import numpy as np

from engine.assets.mesh import MeshData
from engine.frame.queue import Batch, RenderQueue
from engine.quality import NATIVE, FrameQuality
from engine.render.context import flusher
from engine.render.framebuffer import RenderTarget, scaled, target_size
from engine.render.gl_objects import GlObjects
from engine.render.gpu_mesh import GpuMesh, instance_data
from engine.render.impostors import ImpostorCache
from engine.render.outputs import FrameOutputs
from engine.render.pass_stages import PassStages, PassWhich
from engine.render.passes import default_passes
from engine.render.passes.base import RenderPass
from engine.render.passes.common import GL_CLIP_DISTANCE0
from engine.render.post_targets import POST_KEEP_FRAMES, PostTargets
from engine.render.shaders import ShaderLibrary
from engine.render.textures import MIP_NEAREST, TextureCache

# Draws queued between flushes on a CPU rasteriser: the 1280x720 thesis preset and demo drew
# 5-7% faster flushing every 16 draws besides every scene pass, 10-20% faster flushing every
# pass than never (each flush costs the rasteriser a store and load of the target's tiles).
FLUSH_DRAWS = 16
log = logging.getLogger("engine")


@dataclass(slots=True)
class DrawStats:
    draw_calls: int = 0
    triangles: int = 0
    vertices: int = 0  # vertex shader runs submitted: a draw's mesh vertices x instances
    errors: list[str] = field(default_factory=list)  # passes that failed for the first time
    passes_ms: dict[str, float] = field(default_factory=dict)


@dataclass(slots=True)
class _InstanceBuffer:
    buffer: moderngl.Buffer
    version: int
    batch: Batch
    vaos: dict[tuple[int, int], moderngl.VertexArray] = field(default_factory=dict)
    palette: moderngl.Texture | None = None  # skinned batches: see Renderer.batch_palette
    palette_version: int = -1

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.buffer.release()
        if self.palette is not None:
            self.palette.release()


class Renderer:
    """Owns everything on the GPU; created once per context.

    What it keeps goes when nothing uses it any more, each cache by the cheapest sure test:
    instance buffers after every frame, against the batches the frame's queue kept alive
    (``live_batch_ids``), and meshes with the last batch drawing them; textures and
    impostor atlases once idle for some frames, since every pass fetches them through
    ``get`` and a sweep against the queue would have to know what each pass samples; each
    pass's own targets when its section of the queue is empty or changes size. Programs stay
    for the Renderer's life: a bounded set of shader variants, which vertex arrays are keyed
    by. ``release`` frees everything; ``gl_objects`` counts what is alive on the context.
    """

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.gl_objects = GlObjects.of(ctx)  # counts from here if the context came from elsewhere
        self.shaders = ShaderLibrary(ctx)
        self.textures = TextureCache(ctx)
        self._default_filter = self.textures.filter  # the context's: see default_filter
        self.impostors = ImpostorCache(ctx)  # far instances' baked views
        self.passes = PassStages(default_passes())
        self._meshes: dict[int, tuple[MeshData, GpuMesh]] = {}
        self._instances: dict[int, _InstanceBuffer] = {}
        self.profile = False
        self.strict = False  # a failing pass raises (App(strict=True)) instead of being reported
        self._failed_passes: set[str] = set()
        self.stats = DrawStats()
        self.outputs = FrameOutputs()
        self._scene_target: RenderTarget | None = None  # the 3D stages below output size
        self.post = PostTargets(ctx)  # the post effects' ping-pong, while one is on
        self._post_idle = POST_KEEP_FRAMES  # frames since a post effect was last on
        self._frame_scene: moderngl.Framebuffer | None = None  # where a begun frame draws
        self._flush = flusher(ctx)
        self._unflushed = 0  # draws queued since the last flush

    def gpu_mesh(self, mesh: MeshData) -> GpuMesh:
        entry = self._meshes.get(id(mesh))
        if entry is None or entry[0] is not mesh:
            entry = (mesh, GpuMesh(self.ctx, mesh))
            self._meshes[id(mesh)] = entry
        return entry[1]

    @property
    def mesh_count(self) -> int:
        return len(self._meshes)

    def batch_vertex_array(
        self, batch: Batch, program: moderngl.Program, mesh: MeshData | None = None
    ) -> moderngl.VertexArray:
        """The batch's VAO for ``program``, drawing ``mesh`` (the batch's own by default, or
        its LOD stand-in) over its instances; the instance buffer is rewritten only when the
        batch changed, and one VAO is kept per program and mesh."""
        entry = self._instance_entry(batch)
        mesh = mesh or batch.mesh
        vao = entry.vaos.get((program.glo, id(mesh)))
        if vao is None:
            vao = self.gpu_mesh(mesh).vertex_array(program, entry.buffer)
            entry.vaos[(program.glo, id(mesh))] = vao
        return vao

    def batch_palette(self, batch: Batch) -> moderngl.Texture:
        """A skinned batch's palettes as a float texture, uploaded once per batch version
        however many passes draw it: row i is instance i, three texels (matrix rows) a
        palette slot, which the vertex shader fetches by ``gl_InstanceID``."""
        entry = self._instance_entry(batch)
        if entry.palette_version != batch.version or entry.palette is None:
            count, slots = batch.palettes.shape[:2]
            size = (slots * 3, count)
            if entry.palette is None or entry.palette.size != size:
                if entry.palette is not None:
                    entry.palette.release()
                entry.palette = self.ctx.texture(size, 4, dtype="f4")
                entry.palette.filter = (moderngl.NEAREST, moderngl.NEAREST)
            entry.palette.write(np.ascontiguousarray(batch.palettes, dtype=np.float32))
            entry.palette_version = batch.version
        return entry.palette

    def _instance_entry(self, batch: Batch) -> _InstanceBuffer:
        entry = self._instances.get(batch.id)
        if entry is None or entry.version != batch.version:
            data = instance_data(batch.matrices, batch.atlas, batch.material.atlas_rows)
            if entry is None:
                entry = _InstanceBuffer(self.ctx.buffer(data), batch.version, batch)
                self._instances[batch.id] = entry
            else:
                if entry.buffer.size != len(data):
                    entry.buffer.orphan(len(data))
                entry.buffer.write(data)
                entry.version = batch.version
        return entry

    def count_draw(self, triangles: int, vertices: int | None = None) -> None:
        """Every pass counts each draw call here, with the triangles it drew and the vertices
        it submitted (on a CPU rasteriser each is shaded on the calling thread); a draw
        that does not say submits three a triangle, as an unindexed one does."""
        self.stats.draw_calls += 1
        self.stats.triangles += triangles
        self.stats.vertices += 3 * triangles if vertices is None else vertices
        self._unflushed += 1
        if self._unflushed >= FLUSH_DRAWS:
            self.flush()

    def flush(self) -> None:
        """Hand the draws queued so far to a CPU rasteriser's threads (engine.render.context
        .flusher): they draw while the main thread queues the next ones."""
        self._flush()
        self._unflushed = 0

    def pass_named(self, name: str) -> RenderPass | None:
        """A pass by name, for tools and tests that switch one off; passes never look each
        other up (what one hands another goes through ``outputs``)."""
        return self.passes.get(name)

    def add_pass(
        self, render_pass: RenderPass, stage: str, before: PassWhich | None = None
    ) -> RenderPass:
        """Draw ``render_pass`` from the next frame in ``stage`` (see PassStages.add)."""
        return self.passes.add(render_pass, stage, before)

    def remove_pass(self, which: PassWhich) -> RenderPass:
        """Stop drawing the pass matching ``which`` and release its GPU objects (a pass
        builds them on its first draw, so one added back draws again)."""
        removed = self.passes.remove(which)
        removed.release()
        return removed

    def replace_pass(self, render_pass: RenderPass, which: PassWhich | None = None) -> RenderPass:
        """Draw ``render_pass`` in the place of the one matching ``which`` (by default, the
        one of its name), whose GPU objects are released; a failure of the new one is
        reported even when the old one of its name had failed."""
        old = self.passes.replace(render_pass, which)
        old.release()
        self._failed_passes.discard(render_pass.name)
        return render_pass

    def draw_scene(
        self,
        queue: RenderQueue,
        target: moderngl.Framebuffer,
        label: str | None = None,
        transparent: bool = True,
    ) -> None:
        """Clear ``target`` to the fog colour and draw the scene passes into it, then (unless
        ``transparent`` is False) the transparent ones.

        Pre-passes call this with their own camera and clip plane (water reflections). The
        main view draws its transparent passes itself, after the water surface. With
        ``profile`` on and a ``label``, each scene pass is timed too, as ``label.pass``.
        """
        target.use()
        target.clear(*queue.fog_color, 1.0, depth=1.0)
        self.ctx.enable_direct(GL_CLIP_DISTANCE0)
        stages = ("scene", "transparent") if transparent else ("scene",)
        for render_pass in (p for stage in stages for p in self.passes[stage]):
            if not render_pass.enabled:
                continue
            timed = None if label is None else f"{label}.{render_pass.name}"
            self._draw_pass(render_pass, queue, target, timed)
            self.flush()  # the rasteriser starts on this pass while the next is queued
        self.ctx.disable_direct(GL_CLIP_DISTANCE0)

    def render(
        self, queue: RenderQueue, target: moderngl.Framebuffer, quality: FrameQuality = NATIVE
    ) -> DrawStats:
        """Pre passes, the scene, surface and transparent passes, all at ``quality.scale`` of
        ``target``'s size; then post passes (effects, then the upscale) and overlay passes at its
        size. With ``profile`` on, each is timed by finishing the GL queue around it (timer
        queries return nothing useful on llvmpipe). ``outputs`` starts empty: what a pass
        hands another is this frame's."""
        self.draw_opaque(queue, target, quality)
        return self.draw_rest(queue, target)

    def draw_opaque(
        self, queue: RenderQueue, target: moderngl.Framebuffer, quality: FrameQuality = NATIVE
    ) -> None:
        """The first part of :meth:`render`: the pre passes and the main view's scene passes.
        :meth:`draw_rest` with the same queue and target finishes the frame; in between, a
        CPU rasteriser's threads draw what was queued while the main thread does other work
        (the App simulates and extracts the next frame there)."""
        self.stats = DrawStats()
        self.outputs = FrameOutputs()
        self.textures.filter = self._texture_filter(quality.texture_filter)
        post = queue.post.active  # post effects need the 3D frame in a target of ours
        self._post_idle = 0 if post else self._post_idle + 1
        scene = self._scene_framebuffer(target, quality.scale, post)
        self._frame_scene = scene
        if scene is not target:
            self.outputs.scene, self.outputs.upscale = self._scene_target.color, quality
        self.post.begin(self._scene_target if post else None, self._post_recent)
        for render_pass in (p for p in self.passes if p.enabled):
            render_pass.begin_frame(self)
        for render_pass in self.passes["pre"]:
            if render_pass.enabled:
                self._draw_pass(render_pass, queue, scene, render_pass.name)
        self._timed("main", self._draw_main, queue, scene)

    def draw_rest(self, queue: RenderQueue, target: moderngl.Framebuffer) -> DrawStats:
        """The rest of the frame :meth:`draw_opaque` began: the surface and transparent
        passes, post and overlay; then what the frame's queue no longer holds is released."""
        scene, self._frame_scene = self._frame_scene, None
        if scene is None:
            raise RuntimeError("draw_rest without draw_opaque: no frame was begun")
        for stage, into in (("surface", scene), ("transparent", scene), ("post", target)):
            self._draw_stage(stage, queue, into)
        self._draw_stage("overlay", queue, target)
        self._evict(queue.live_batch_ids)
        self.textures.end_frame()
        self.impostors.end_frame()
        return self.stats

    def _draw_stage(self, stage: str, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        for render_pass in self.passes[stage]:
            if render_pass.enabled:
                target.use()
                self._draw_pass(render_pass, queue, target, render_pass.name)

    def _texture_filter(self, name: str) -> tuple[int, int] | None:
        if name == "trilinear":
            return None  # as uploaded
        if name == "mip_nearest":
            return MIP_NEAREST
        return self._default_filter

    def _scene_framebuffer(
        self, target: moderngl.Framebuffer, scale: float, offscreen: bool = False
    ) -> moderngl.Framebuffer:
        """Where the 3D stages draw: ``target`` itself at scale 1 (unless ``offscreen``:
        post effects read the frame), else a target of ours at the scaled size (kept while
        the size holds: the scale moves in a few steps)."""
        size = target_size(target)
        small = scaled(size, scale)
        if small == size and not offscreen:
            if not self._post_recent:
                self._release_scene_target()
            return target
        if self._scene_target is None or self._scene_target.size != small:
            self._release_scene_target()
            self._scene_target = RenderTarget(self.ctx, small)
            self._scene_target.color.filter = (moderngl.NEAREST, moderngl.NEAREST)
        return self._scene_target.fbo

    @property
    def _post_recent(self) -> bool:
        """Whether a post effect was on within POST_KEEP_FRAMES (its targets are kept)."""
        return self._post_idle < POST_KEEP_FRAMES

    def _release_scene_target(self) -> None:
        if self._scene_target is not None:
            self._scene_target.release()
            self._scene_target = None

    def _draw_main(self, _renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        self.draw_scene(queue, target, "main", transparent=False)

    def _draw_pass(
        self,
        render_pass: RenderPass,
        queue: RenderQueue,
        target: moderngl.Framebuffer,
        timed: str | None,
    ) -> None:
        """One pass's draw (timed under ``timed`` when profiling). A pass that raises is
        reported once, with its traceback, and the frame goes on without it, as it does
        without a failing system; with ``strict`` the exception propagates."""
        try:
            if timed is None:
                render_pass.draw(self, queue, target)
            else:
                self._timed(timed, render_pass.draw, queue, target)
        except Exception as exc:
            if self.strict:
                raise
            if render_pass.name not in self._failed_passes:
                self._failed_passes.add(render_pass.name)
                self.stats.errors.append(f"pass {render_pass.name}: {type(exc).__name__}: {exc}")
                log.error(
                    "render pass %s failed (%s: %s); frames go on without what it draws, "
                    "and later failures of it are not reported again. App(strict=True) "
                    "raises instead.",
                    render_pass.name,
                    type(exc).__name__,
                    exc,
                    exc_info=exc,
                )

    def _timed(self, name: str, draw, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        if not self.profile:
            draw(self, queue, target)
            return
        self.ctx.finish()
        start = time.perf_counter()
        draw(self, queue, target)
        self.ctx.finish()
        self.stats.passes_ms[name] = (time.perf_counter() - start) * 1000

    def _evict(self, live: set[int]) -> None:
        """Release instance buffers of batches that left, then meshes no batch uses; textures
        go by themselves once idle (TextureCache.end_frame)."""
        gone = [b for b in self._instances if b not in live]
        for batch_id in gone:
            self._instances.pop(batch_id).release()
        if not gone:
            return
        batches = [entry.batch for entry in self._instances.values()]
        used_meshes = {id(m) for b in batches for m in (b.mesh, b.lod_mesh) if m is not None}
        for key in [k for k in self._meshes if k not in used_meshes]:
            self._meshes.pop(key)[1].release()

    def release(self) -> None:
        for render_pass in self.passes:
            render_pass.release()
        self._evict(set())
        self._release_scene_target()
        self.post.release()
        for _, mesh in self._meshes.values():
            mesh.release()
        self._meshes.clear()
        self.impostors.release()
        self.textures.release()
        self.shaders.release()
