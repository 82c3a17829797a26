"""Instanced quads: four corners drawn as a strip once per instance row, the shape both the
particle billboards and the GUI's rectangles and glyphs are made of. One instance buffer,
grown when a draw needs more and rewritten per draw; one vertex array per program."""

from __future__ import annotations

import moderngl
import numpy as np


class InstancedQuads:
    def __init__(
        self, corners: np.ndarray, instance_format: str, instance_names: tuple[str, ...]
    ) -> None:
        self._corner_data = np.ascontiguousarray(corners, dtype=np.float32)
        self._format = instance_format + "/i"
        self._names = instance_names
        self._corners: moderngl.Buffer | None = None
        self._instances: moderngl.Buffer | None = None
        self._vaos: dict[int, moderngl.VertexArray] = {}

    def draw(self, ctx: moderngl.Context, program: moderngl.Program, rows: np.ndarray) -> None:
        """Upload ``rows`` (N, width) float32 and draw N quads with ``program``."""
        data = np.ascontiguousarray(rows, dtype=np.float32)
        if self._instances is None or self._instances.size < data.nbytes:
            if self._instances is not None:
                self._instances.release()
                self._release_vaos()
            self._instances = ctx.buffer(reserve=max(data.nbytes, 4096) * 2)
        self._instances.write(data.tobytes())
        self._vao(ctx, program).render(moderngl.TRIANGLE_STRIP, vertices=4, instances=len(data))

    def _vao(self, ctx: moderngl.Context, program: moderngl.Program) -> moderngl.VertexArray:
        vao = self._vaos.get(program.glo)
        if vao is None:
            if self._corners is None:
                self._corners = ctx.buffer(self._corner_data.tobytes())
            content = [
                (self._corners, "2f", "in_corner"),
                (self._instances, self._format, *self._names),
            ]
            vao = self._vaos[program.glo] = ctx.vertex_array(program, content)
        return vao

    def _release_vaos(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()

    def release(self) -> None:
        self._release_vaos()
        for buffer in (self._corners, self._instances):
            if buffer is not None:
                buffer.release()
        self._corners = self._instances = None
