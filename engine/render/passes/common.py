"""What every scene shader reads: camera, lights, fog and the clip plane, written once a draw."""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from engine.assets.mesh import Material
from engine.color import srgb_to_linear
from engine.frame.queue import MAX_POINT_LIGHTS, Batch, Lights, RenderQueue

GL_CLIP_DISTANCE0 = 0x3000
PALETTE_UNIT = 7  # skin palettes; past every material, shadow and terrain unit
LOD_NEVER = 1e9  # metres: a fade edge no instance reaches, for a level with none
# Values compared with the last one written: plain numbers and tuples of them (arrays go as
# bytes).
_COMPARABLE = (int, float, bool, tuple)


def held_values(program: moderngl.Program) -> dict[str, object]:
    """What each uniform of ``program`` was last given through these helpers, which skip
    writing what it already holds: most draws repeat most of their program's uniforms, and
    on a CPU rasteriser each write costs the main thread Python, GL and a constants upload.
    Every uniform write in the engine goes through here, so what it holds is what GL has."""
    held = program.extra
    if held is None:
        held = program.extra = {}
    return held


def set_uniform(program: moderngl.Program, name: str, value: object) -> None:
    """Write a uniform if the program uses it (the compiler drops unused ones)."""
    held = held_values(program)
    comparable = type(value) in _COMPARABLE
    if comparable and name in held and held[name] == value:
        return
    member = program.get(name, None)
    if member is not None:
        member.value = value
    if comparable:
        held[name] = value
    else:
        held.pop(name, None)


def write_bytes(program: moderngl.Program, name: str, data: bytes) -> None:
    """Write a uniform's raw bytes (GL's layout) if the program uses it."""
    held = held_values(program)
    if held.get(name) == data:
        return
    member = program.get(name, None)
    if member is not None:
        member.write(data)
    held[name] = data


def set_matrix(program: moderngl.Program, name: str, matrix: np.ndarray) -> None:
    """Write a mat4 uniform (row-major numpy in, column-major GL out) if the program uses it;
    as bytes, which is several times cheaper than a tuple of 16 floats."""
    write_bytes(program, name, matrix_bytes(matrix))


def matrix_bytes(matrix: np.ndarray) -> bytes:
    """A mat4 as GL takes it: column-major float32."""
    return np.ascontiguousarray(matrix.T, dtype=np.float32).tobytes()


def write_array(program: moderngl.Program, name: str, values: np.ndarray) -> None:
    """Write a uniform array of rows, sized to what the compiler kept (it drops unreachable
    trailing elements, or the whole array)."""
    member = program.get(name, None)
    if member is not None:
        write_bytes(program, name, _rows_bytes(member, values))


def _rows_bytes(member, values: np.ndarray) -> bytes:
    rows = np.asarray(values, dtype=np.float32).reshape(-1, member.dimension)
    if len(rows) == member.array_length:  # the usual case: no padding to build
        return rows.tobytes()
    padded = np.zeros((member.array_length, member.dimension), dtype=np.float32)
    used = rows[: member.array_length]
    padded[: len(used)] = used
    return padded.tobytes()


def write_point_lights(program: moderngl.Program, lights: Lights, chosen: np.ndarray) -> None:
    """Upload the point lights ``chosen`` (indices into ``lights``) as the shader's array.

    The array may be compiled shorter than MAX_POINT_LIGHTS (or away entirely) in variants
    with fewer lights, so each write is sized to what the program has.
    """
    for name, values in (
        ("u_point_position", lights.point_positions),
        ("u_point_color", lights.point_colors),
        ("u_point_attenuation", lights.point_attenuation),
    ):
        member = program.get(name, None)
        if member is not None:
            write_bytes(program, name, _rows_bytes(member, values[chosen]))


def nearest_lights(lights: Lights, point: np.ndarray) -> np.ndarray:
    """Indices of the point lights nearest ``point``, at most MAX_POINT_LIGHTS."""
    d = np.sum((lights.point_positions - point) ** 2, axis=1)
    return np.argsort(d)[:MAX_POINT_LIGHTS]


@dataclass(frozen=True, slots=True)
class FrameUniforms:
    """Camera, sun, fog and clip plane as the bytes each uniform takes, worked out once a
    pass and written to every program it uses (a dozen, with their shader variants)."""

    values: tuple[tuple[str, bytes], ...]
    lights: Lights
    nearest: np.ndarray  # the point lights nearest the camera


def _floats(*values) -> bytes:
    return np.array(values, dtype=np.float32).tobytes()


def frame_uniforms(queue: RenderQueue) -> FrameUniforms:
    cam, lights = queue.camera, queue.lights
    values = (
        ("u_view_projection", matrix_bytes(cam.view_projection)),
        ("u_view", matrix_bytes(cam.view)),
        ("u_camera_position", _floats(*cam.position)),
        ("u_sun_direction", _floats(*lights.sun_direction)),
        ("u_sun_color", _floats(*lights.sun_color)),
        ("u_ambient", _floats(lights.ambient)),
        ("u_fog_linear", _floats(*srgb_to_linear(queue.fog_color))),
        ("u_fog_density", _floats(queue.fog_density)),
        ("u_fog_gradient", _floats(queue.fog_gradient)),
        ("u_clip_plane", _floats(*queue.clip_plane)),
        *wind_uniforms(queue),
    )
    return FrameUniforms(values, lights, nearest_lights(lights, cam.position))


def write_frame_uniforms(program: moderngl.Program, frame: FrameUniforms) -> None:
    """The same for every draw of the frame. Point lights nearest the camera are written
    too; passes that choose lights per draw overwrite them."""
    for name, data in frame.values:
        write_bytes(program, name, data)
    write_point_lights(program, frame.lights, frame.nearest)


class PassUniforms:
    """What a pass has given each program it drew with: the frame's uniforms on first use,
    and point lights again only when a draw needs others than the program holds (most
    draws in a row share a program and, lit by the same few lamps, their lights)."""

    def __init__(self, queue: RenderQueue) -> None:
        self.frame = frame_uniforms(queue)
        self._lights: dict[int, bytes] = {}  # id(program) -> indices of the lights it holds

    def first_use(self, program: moderngl.Program) -> bool:
        """Give ``program`` the frame's uniforms unless it has them; whether it was new."""
        if id(program) in self._lights:
            return False
        write_frame_uniforms(program, self.frame)
        self._lights[id(program)] = self.frame.nearest.tobytes()
        return True

    def point_lights(self, program: moderngl.Program, chosen: np.ndarray) -> None:
        """Give ``program`` the point lights ``chosen`` unless it holds them already."""
        key = chosen.tobytes()
        if self._lights.get(id(program)) != key:
            write_point_lights(program, self.frame.lights, chosen)
            self._lights[id(program)] = key


def skinning_defines(batch: Batch) -> dict[str, int]:
    """The SKINNED variant for a batch that carries palettes."""
    return {"SKINNED": 1} if batch.palettes is not None else {}


def bind_palette(renderer, program: moderngl.Program, batch: Batch) -> None:
    """Give a SKINNED program the batch's palette texture (uploaded once a version)."""
    if batch.palettes is None:
        return
    renderer.batch_palette(batch).use(PALETTE_UNIT)
    set_uniform(program, "u_palette", PALETTE_UNIT)


def lod_fade_defines(batch: Batch) -> dict[str, int]:
    """The LOD_FADE variant for a sub-batch in a cross-fade band."""
    return {"LOD_FADE": 1} if batch.fade is not None else {}


def lod_fade_edges(lower: float, upper: float, fraction: float) -> tuple[float, float, float]:
    """``u_lod_edges`` for a level fading in past ``lower`` and out past ``upper`` (either
    infinite for none: sent as a gap no instance reaches) over ``fraction`` of each."""
    lower, upper = max(lower, -LOD_NEVER), min(upper, LOD_NEVER)
    return (lower, upper, fraction)


def bind_lod_fade(renderer, program: moderngl.Program, batch: Batch, fraction: float) -> None:
    """Give a LOD_FADE program the batch's edges and its full mesh's bounds sphere (both
    levels of an instance measure its gap from the same sphere, so they dither apart)."""
    if batch.fade is None:
        return
    set_uniform(program, "u_lod_edges", lod_fade_edges(*batch.fade, fraction))
    centre, radius = renderer.gpu_mesh(batch.mesh).bounds
    set_uniform(program, "u_bounds", (*(float(v) for v in centre), float(radius)))


def wind_uniforms(queue: RenderQueue) -> tuple[tuple[str, bytes], ...]:
    """The wind field's uniforms as bytes (none in still air: no program reads them)."""
    if queue.wind is None:
        return ()
    return tuple((name, _floats(*values)) for name, values in queue.wind.uniforms)


def sways(material: Material, queue: RenderQueue, gap: float = 0.0) -> bool:
    """Whether a material's draws bend this frame: it sways, the air moves, and the draw's
    nearest instance (``gap`` metres off) is within the sway distance."""
    return material.sway > 0.0 and queue.wind is not None and gap < queue.wind.distance


def sway_defines(material: Material, queue: RenderQueue, gap: float = 0.0) -> dict[str, int]:
    """The SWAY variant for a swaying material in moving air; still draws keep the plain
    shader, so a calm frame or a rock pays nothing for the wind."""
    return {"SWAY": 1} if sways(material, queue, gap) else {}


def bind_sway(
    renderer, program: moderngl.Program, batch: Batch, queue: RenderQueue, gap: float
) -> None:
    """Give a SWAY program the batch material's sway and its full mesh's height span (both
    levels of detail bend alike)."""
    if sways(batch.material, queue, gap):
        write_sway(renderer, program, batch)


def write_sway(renderer, program: moderngl.Program, batch: Batch) -> None:
    """``u_sway`` (sway, flutter) and ``u_sway_span`` (the height bending is measured
    from and over: the material's, or its full mesh's lowest point and height)."""
    material = batch.material
    set_uniform(program, "u_sway", (material.sway, material.flutter))
    if material.sway_height > 0.0:
        span = (0.0, material.sway_height)
    else:
        span = renderer.gpu_mesh(batch.mesh).heights
    set_uniform(program, "u_sway_span", span)
