"""The skybox: the last scene pass, filling only the pixels nothing else drew.

The cube is drawn at infinity (``gl_Position = pos.xyww``, depth 1.0) with a less-or-equal
depth test and no depth writes, so on a depth buffer the terrain and entities already
filled, the sky's fragments are rejected before shading and it costs only the visible sky.
One cube-map tap when a single time-of-day map shows, two while two are blended.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from engine.render.cubemap import GL_TEXTURE_CUBE_MAP_SEAMLESS, CubeMapCache
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_uniform
from engine.render.queue import CameraView, RenderQueue, SkyDraw

_CORNERS = np.array(
    [[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)], dtype=np.float32
)
# Two triangles per face; the cube is seen from inside with culling off, so winding is moot.
_FACES = np.array(
    [
        [0, 1, 3, 0, 3, 2],  # -X
        [4, 6, 7, 4, 7, 5],  # +X
        [0, 4, 5, 0, 5, 1],  # -Y
        [2, 3, 7, 2, 7, 6],  # +Y
        [0, 2, 6, 0, 6, 4],  # -Z
        [1, 5, 7, 1, 7, 3],  # +Z
    ],
    dtype=np.uint32,
)


def rotation_y(angle: float) -> np.ndarray:
    """3x3 rotation by ``angle`` radians about +Y."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]], dtype=np.float32)


def sky_view_projection(camera: CameraView, rotation: float) -> np.ndarray:
    """Clip matrix of the sky's frame: the camera's rotation only, then the sky's turn."""
    view = np.eye(4, dtype=np.float32)
    view[:3, :3] = camera.view[:3, :3]
    turn = np.eye(4, dtype=np.float32)
    turn[:3, :3] = rotation_y(rotation)
    return camera.projection @ view @ turn


class SkyPass(RenderPass):
    name = "sky"
    program_name = "sky"

    def __init__(self) -> None:
        self._cubemaps: CubeMapCache | None = None
        self._buffers: tuple[moderngl.Buffer, moderngl.Buffer] | None = None
        self._vaos: dict[int, moderngl.VertexArray] = {}

    def _vertex_array(self, ctx: moderngl.Context, program: moderngl.Program):
        vao = self._vaos.get(program.glo)
        if vao is None:
            if self._buffers is None:
                self._buffers = (ctx.buffer(_CORNERS.tobytes()), ctx.buffer(_FACES.tobytes()))
            vbo, ibo = self._buffers
            vao = ctx.vertex_array(program, [(vbo, "3f", "in_position")], ibo, 4)
            self._vaos[program.glo] = vao
        return vao

    def draw(self, renderer, queue: RenderQueue, target: moderngl.Framebuffer) -> None:
        sky = queue.sky
        if sky is None:
            return
        ctx = renderer.ctx
        if self._cubemaps is None:
            self._cubemaps = CubeMapCache(ctx)
        self._cubemaps.retain({id(m) for m in sky.cubemaps})
        program = renderer.shaders.get(self.program_name, BLEND=int(sky.blend > 0.0))
        self._write_uniforms(program, queue, sky)
        self._cubemaps.get(sky.cubemaps[sky.first]).use(0)
        if sky.blend > 0.0:
            self._cubemaps.get(sky.cubemaps[sky.second]).use(1)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
        ctx.depth_func = "<="
        target.depth_mask = False
        try:
            self._vertex_array(ctx, program).render(moderngl.TRIANGLES)
        finally:
            target.depth_mask = True
            ctx.depth_func = "<"
        renderer.stats.draw_calls += 1
        renderer.stats.triangles += len(_FACES) * 2

    @staticmethod
    def _write_uniforms(program: moderngl.Program, queue: RenderQueue, sky: SkyDraw) -> None:
        matrix = sky_view_projection(queue.camera, sky.rotation)
        set_uniform(program, "u_sky_view_projection", tuple(matrix.T.flatten()))
        set_uniform(program, "u_fog_color", tuple(queue.fog_color))
        set_uniform(program, "u_sky_a", 0)
        set_uniform(program, "u_sky_b", 1)
        set_uniform(program, "u_blend", float(sky.blend))
        # The shader works in the sky's frame: turn world directions back by the rotation.
        to_sky = rotation_y(sky.rotation).T
        set_uniform(program, "u_to_sun", tuple(to_sky @ sky.to_sun))
        set_uniform(program, "u_to_moon", tuple(to_sky @ sky.to_moon))
        set_uniform(program, "u_sun_disc", tuple(sky.sun_disc))
        set_uniform(program, "u_moon_disc", tuple(sky.moon_disc))
        set_uniform(program, "u_glow", tuple(sky.glow))

    def release(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        if self._buffers is not None:
            for buffer in self._buffers:
                buffer.release()
            self._buffers = None
        if self._cubemaps is not None:
            self._cubemaps.release()
            self._cubemaps = None
