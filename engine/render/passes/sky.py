"""The skybox: the last scene pass, filling only the pixels nothing else drew.

The sky is drawn on a dome at infinity (``gl_Position = pos.xyww``, depth 1.0) with a
less-or-equal depth test and no depth writes: on the depth buffer the terrain and entities
filled, the sky's fragments are rejected before shading, so it costs only the visible sky.
Only the half above the horizon is drawn, because below it the sky is the fog colour the
scene was cleared to. What the dome shows (the time-of-day cube maps blended, the sun's
glow, the fog band) is baked into a 2D hemisphere map whenever it changes by a visible
step, so each pixel is a single tap; the sun and moon are two small squares drawn on top.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from engine.color import GAMMA, srgb_to_linear
from engine.frame.queue import CameraView, RenderQueue, SkyDraw
from engine.render.cubemap import GL_TEXTURE_CUBE_MAP_SEAMLESS, CubeMapCache
from engine.render.passes.base import RenderPass
from engine.render.passes.common import set_matrix, set_uniform

# Elevations (degrees) of the dome's rings, and its segments round. The baked map is drawn
# from these same triangles, so any tessellation shows the sky exactly: few triangles, as
# each costs setup on a CPU rasteriser, but enough that no one is wider than the view.
DOME_RINGS = (0.0, 10.0, 25.0, 45.0, 70.0)
DOME_SEGMENTS = 16
# Sun and moon squares: tangent of the half angle, and the disc's radius inside them.
SUN_SIZE, SUN_DISC = math.tan(math.radians(7.0)), 0.15
MOON_SIZE, MOON_DISC = math.tan(math.radians(2.5)), 0.36
SUN_CORE = 1.2  # the tight glow round the sun, times the halo colour
# The baked hemisphere map: about 4.5 texels a degree at the horizon and 2.2 at the zenith,
# next to the 2.8 of the 256-texel cube faces it is made from.
BAKE_SIZE = 512
# Steps the baked sky moves in: blend and colours in 1/255, the sun (in the sky's frame, as
# it turns) in 1/256 of a radian, where its wide glow moves by far less than a texel.
COLOR_STEPS = 255
SUN_STEPS = 256
MOON_CORE = 0.04
_CORNERS = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1]], dtype=np.float32)


def dome_mesh(
    rings: tuple[float, ...] = DOME_RINGS, segments: int = DOME_SEGMENTS
) -> tuple[np.ndarray, np.ndarray]:
    """(positions (N, 3) float32, indices (M,) uint32) of a unit dome over the horizon.

    Only the upper half of the sky: below the horizon the sky is the fog colour, which is
    what the scene was cleared to, so those pixels need no drawing (and no depth tests).
    """
    azimuth = np.linspace(0.0, 2.0 * math.pi, segments, endpoint=False)
    elevation = np.radians(np.asarray(rings, dtype=np.float64))
    ring = np.stack(
        [
            np.cos(elevation)[:, None] * np.cos(azimuth)[None, :],
            np.repeat(np.sin(elevation)[:, None], segments, axis=1),
            np.cos(elevation)[:, None] * np.sin(azimuth)[None, :],
        ],
        axis=-1,
    ).reshape(-1, 3)
    positions = np.vstack([ring, [[0.0, 1.0, 0.0]]]).astype(np.float32)
    index = np.arange(len(rings) * segments).reshape(len(rings), segments)
    nxt = np.roll(index, -1, axis=1)
    quads = np.stack(
        [index[:-1], nxt[:-1], index[1:], nxt[:-1], nxt[1:], index[1:]], axis=-1
    ).reshape(-1)
    pole = len(positions) - 1
    cap = np.stack([index[-1], nxt[-1], np.full(segments, pole)], axis=-1).reshape(-1)
    return positions, np.concatenate([quads, cap]).astype(np.uint32)


def rotation_y(angle: float) -> np.ndarray:
    """3x3 rotation by ``angle`` radians about +Y."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]], dtype=np.float32)


def to_sky_frame(direction, rotation: float) -> tuple[float, float, float]:
    """A world direction in the sky's own frame, which has turned by ``rotation`` about +Y:
    ``rotation_y(rotation).T @ direction``, in plain floats (it runs every frame)."""
    c, s = math.cos(rotation), math.sin(rotation)
    x, y, z = (float(v) for v in direction)
    return (c * x - s * z, y, s * x + c * z)


def sky_view_projection(camera: CameraView, rotation: float) -> np.ndarray:
    """Clip matrix of the sky's frame: the camera's rotation only, then the sky's turn."""
    view = np.eye(4, dtype=np.float32)
    view[:3, :3] = camera.view[:3, :3] @ rotation_y(rotation)
    return camera.projection @ view


def in_view(camera: CameraView, direction: np.ndarray, size: float) -> bool:
    """Whether a disc of half-size ``size`` (a tangent) round a world ``direction`` can show
    on screen: its angle from the view axis against the view's half diagonal."""
    fx, fy, fz = camera.view[2, :3].tolist()  # the view looks down -z
    x, y, z = (float(v) for v in direction)
    projection = camera.projection
    half_diagonal = math.hypot(1.0 / float(projection[0, 0]), 1.0 / float(projection[1, 1]))
    reach = math.atan(half_diagonal) + math.atan(size * math.sqrt(2.0))
    cosine = -(fx * x + fy * y + fz * z) / max(math.sqrt(x * x + y * y + z * z), 1e-9)
    return cosine >= math.cos(min(reach, math.pi))


class SkyPass(RenderPass):
    name = "sky"
    program_name = "sky"

    def __init__(self) -> None:
        self._cubemaps: CubeMapCache | None = None
        self._buffers: tuple[moderngl.Buffer, moderngl.Buffer] | None = None
        self._vaos: dict[int, moderngl.VertexArray] = {}
        self._triangles = 0
        self._disc_buffer: moderngl.Buffer | None = None
        self._disc_vao: moderngl.VertexArray | None = None
        self._baked: moderngl.Texture | None = None
        self._bake_fbo: moderngl.Framebuffer | None = None
        self._baked_key: tuple | None = None
        self.bakes = 0  # how many times the map was baked, for tests and stats

    def _vertex_array(self, ctx: moderngl.Context, program: moderngl.Program):
        vao = self._vaos.get(program.glo)
        if vao is None:
            if self._buffers is None:
                positions, indices = dome_mesh()
                self._buffers = (ctx.buffer(positions.tobytes()), ctx.buffer(indices.tobytes()))
                self._triangles = len(indices) // 3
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
        self._bake(renderer, queue, sky, target)
        program = renderer.shaders.get(self.program_name)
        matrix = sky_view_projection(queue.camera, sky.rotation)
        set_matrix(program, "u_sky_view_projection", matrix)
        set_uniform(program, "u_sky_now", 0)
        self._baked.use(0)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.depth_func = "<="
        target.depth_mask = False
        try:
            self._vertex_array(ctx, program).render(moderngl.TRIANGLES)
            renderer.count_draw(self._triangles)
            self._draw_discs(renderer, queue, sky, matrix)
        finally:
            ctx.disable(moderngl.BLEND)
            target.depth_mask = True
            ctx.depth_func = "<"

    def _draw_discs(self, renderer, queue: RenderQueue, sky: SkyDraw, matrix: np.ndarray) -> None:
        """The sun and the moon, screen-blended over the dome where they are above the horizon;
        ``matrix`` is the dome's clip matrix."""
        discs = (
            (sky.to_sun, SUN_SIZE, SUN_DISC, sky.sun_disc, sky.glow * SUN_CORE),
            (sky.to_moon, MOON_SIZE, MOON_DISC, sky.moon_disc, sky.moon_disc * MOON_CORE),
        )
        visible = [
            d
            for d in discs
            if d[0][1] > -SUN_SIZE and (d[3].any() or d[4].any()) and in_view(queue.camera, *d[:2])
        ]
        if not visible:
            return
        ctx = renderer.ctx
        program = renderer.shaders.get("sky_disc")
        if self._disc_vao is None:
            self._disc_buffer = ctx.buffer(_CORNERS.tobytes())
            self._disc_vao = ctx.vertex_array(program, [(self._disc_buffer, "2f", "in_corner")])
        set_matrix(program, "u_sky_view_projection", matrix)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_COLOR
        for direction, size, radius, disc, core in visible:
            set_uniform(program, "u_center", to_sky_frame(direction, sky.rotation))
            set_uniform(program, "u_size", size)
            set_uniform(program, "u_disc_radius", radius)
            set_uniform(program, "u_disc_color", tuple(disc))
            set_uniform(program, "u_core_color", tuple(core))
            self._disc_vao.render(moderngl.TRIANGLE_STRIP)
            renderer.count_draw(2)
        ctx.blend_func = moderngl.DEFAULT_BLENDING

    def _bake(self, renderer, queue: RenderQueue, sky: SkyDraw, target) -> None:
        """Bake the dome's sky into the hemisphere map, unless it would look the same."""
        to_sun = to_sky_frame(sky.to_sun, sky.rotation)  # the bake works in the sky's frame
        fog = srgb_to_linear(queue.fog_color)
        glow = sky.glow.tolist()
        blended = sky.blend > 0.0
        key = (
            id(sky.cubemaps[sky.first]),
            id(sky.cubemaps[sky.second]) if blended else None,
            round(float(sky.blend) * COLOR_STEPS),
            *(round(c * SUN_STEPS) for c in to_sun),
            *(round(c * COLOR_STEPS) for c in (*glow, *fog, sky.overcast)),
        )
        if key == self._baked_key and self._baked is not None:
            return
        ctx = renderer.ctx
        program = renderer.shaders.get("sky_bake", BLEND=int(blended))
        if self._baked is None:
            self._baked = ctx.texture((BAKE_SIZE, BAKE_SIZE), 4)
            self._baked.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self._baked.repeat_x = self._baked.repeat_y = False
            self._bake_fbo = ctx.framebuffer([self._baked])
        set_uniform(program, "u_sky_a", 0)
        set_uniform(program, "u_sky_b", 1)
        set_uniform(program, "u_blend", float(sky.blend))
        set_uniform(program, "u_fog_linear", fog)
        set_uniform(program, "u_to_sun", to_sun)
        set_uniform(program, "u_glow", tuple(glow))
        set_uniform(program, "u_overcast", float(sky.overcast))
        self._cubemaps.get(sky.cubemaps[sky.first]).use(0)
        if blended:
            self._cubemaps.get(sky.cubemaps[sky.second]).use(1)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
        self._bake_fbo.use()
        self._bake_fbo.clear(*(c ** (1.0 / GAMMA) for c in fog), 1.0)  # below the horizon
        self._vertex_array(ctx, program).render(moderngl.TRIANGLES)
        target.use()
        self._baked_key = key
        self.bakes += 1

    def release(self) -> None:
        if self._baked is not None:
            self._bake_fbo.release()
            self._baked.release()
            self._baked = self._bake_fbo = None
            self._baked_key = None
        if self._disc_vao is not None:
            self._disc_vao.release()
            self._disc_buffer.release()
            self._disc_vao = self._disc_buffer = None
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
