"""One triangle over the whole target (shaders/fullscreen.glsl makes it from gl_VertexID):
what every full-screen pass draws. No vertex buffer; a vertex array per program."""

from __future__ import annotations

import moderngl


class FullscreenTriangle:
    def __init__(self) -> None:
        self._vaos: dict[int, moderngl.VertexArray] = {}

    def draw(self, ctx: moderngl.Context, program: moderngl.Program) -> None:
        vao = self._vaos.get(program.glo)
        if vao is None:
            vao = self._vaos[program.glo] = ctx.vertex_array(program, [])
        vao.render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
