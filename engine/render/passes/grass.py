"""Grass: a scene pass after the terrain, each tile of blades one instanced draw of a
triangle, the blades' share thinned by distance.

Each tile's blades are uploaded once into a buffer (``GrassTileDraw.key`` names it), kept
while the tile is drawn and for KEEP_FRAMES after (a camera turning back finds it), then
released. Blades receive the sun's
shadows per vertex (their triangles are a few pixels across) and bend in the wind in the
SWAY variant, chosen only when the air moves. Not drawn in reflections (a view with a clip
plane), where the lake's edge would pay for a second field.
"""

from __future__ import annotations

import moderngl
import numpy as np

from engine.color import srgb_to_linear
from engine.frame.grass import GrassField, GrassFrame
from engine.frame.queue import RenderQueue
from engine.render.passes.base import RenderPass
from engine.render.passes.common import PassUniforms, set_uniform, write_bytes
from engine.render.passes.shadow import receivers

# A blade: x across (-0.5, 0.5), y from root (0) to tip (1): one triangle. On a CPU
# rasteriser each triangle's setup is paid on the main thread, so a three-triangle blade cost
# about three times as much (measured on the demo: 28 ms against 9 at the same count).
BLADE = np.array([[-0.5, 0.0], [0.5, 0.0], [0.0, 1.0]], dtype=np.float32)
KEEP_FRAMES = 120  # frames a tile's buffer outlives its last draw


class GrassPass(RenderPass):
    name = "grass"

    def __init__(self) -> None:
        self._blade: moderngl.Buffer | None = None
        self._tiles: dict[tuple, moderngl.Buffer] = {}
        self._vaos: dict[tuple, moderngl.VertexArray] = {}
        self._drawn: dict[tuple, int] = {}  # tile key -> the frame it was last drawn in
        self._frame = 0

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        grass = queue.grass
        if grass is None:
            self.release()
            return
        if np.any(queue.clip_plane[:3]):  # a reflection or refraction: no grass there
            return
        ctx = renderer.ctx
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND | moderngl.CULL_FACE)
        try:
            self._draw_fields(renderer, queue, grass)
        finally:
            ctx.enable(moderngl.CULL_FACE)

    def _draw_fields(self, renderer, queue: RenderQueue, grass: GrassFrame) -> None:
        shadows = receivers(renderer, queue)
        defines = dict(shadows.defines(0.0, vertex_shadows=True))
        if queue.wind is not None:
            defines["SWAY"] = 1
        program = renderer.shaders.get("grass", **defines)
        uniforms = PassUniforms(queue)
        if uniforms.first_use(program) and "SHADOW_CASCADES" in defines:
            renderer.outputs.shadows.bind(program, queue.shadows)
        set_uniform(program, "u_fade", (float(grass.distance), float(grass.full)))
        write_bytes(program, "u_pushers", np.ascontiguousarray(grass.pushers, np.float32).tobytes())
        self._frame += 1
        for field in grass.fields:
            self._field_uniforms(program, field)
            for tile in field.tiles:
                self._drawn[tile.key] = self._frame
                vao = self._vertex_array(renderer.ctx, program, tile.key, tile.blades)
                vao.render(moderngl.TRIANGLES, vertices=len(BLADE), instances=tile.count)
                renderer.count_draw(tile.count, len(BLADE) * tile.count)
        self._drop({k for k, frame in self._drawn.items() if self._frame - frame <= KEEP_FRAMES})

    @staticmethod
    def _field_uniforms(program: moderngl.Program, field: GrassField) -> None:
        set_uniform(program, "u_width", float(field.width))
        set_uniform(program, "u_sway", float(field.sway))
        set_uniform(program, "u_base_linear", srgb_to_linear(field.base_color))
        set_uniform(program, "u_tip_linear", srgb_to_linear(field.tip_color))

    def _vertex_array(self, ctx, program, key: tuple, blades: np.ndarray) -> moderngl.VertexArray:
        vao = self._vaos.get((key, program.glo))
        if vao is not None:
            return vao
        if self._blade is None:
            self._blade = ctx.buffer(BLADE.tobytes())
        buffer = self._tiles.get(key)
        if buffer is None:
            buffer = self._tiles[key] = ctx.buffer(np.ascontiguousarray(blades).tobytes())
        content = [(self._blade, "2f", "in_local"), (buffer, "3f 4f/i", "in_root", "in_blade")]
        vao = self._vaos[key, program.glo] = ctx.vertex_array(program, content)
        return vao

    def _drop(self, live: set[tuple]) -> None:
        """Release the buffers of tiles no longer drawn, and their vertex arrays."""
        for key in [k for k in self._vaos if k[0] not in live]:
            self._vaos.pop(key).release()
        for key in [k for k in self._tiles if k not in live]:
            self._tiles.pop(key).release()
        self._drawn = {k: frame for k, frame in self._drawn.items() if k in live}

    def release(self) -> None:
        self._drop(set())
        if self._blade is not None:
            self._blade.release()
            self._blade = None
