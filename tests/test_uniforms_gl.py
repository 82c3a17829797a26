"""Uniform writes shared by the passes: matrices as bytes, arrays sized to what GL kept."""

import numpy as np
import pytest

pytestmark = pytest.mark.gl

VERTEX = """#version 330 core
uniform mat4 u_matrix;
uniform vec3 u_rows[3];
out vec4 v_value;
void main() {
    v_value = u_matrix * vec4(u_rows[0] + u_rows[1] + u_rows[2], 1.0);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
"""
FRAGMENT = """#version 330 core
in vec4 v_value;
out vec4 out_color;
void main() { out_color = v_value; }
"""


@pytest.fixture
def program(ctx):
    made = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
    yield made
    made.release()


def _rows(program) -> np.ndarray:
    return np.frombuffer(program["u_rows"].read(), dtype=np.float32).reshape(3, 3)


def test_arrays_are_written_whole_padded_or_cut_to_the_uniform_length(program):
    from engine.render.passes.common import write_array

    full = np.arange(9, dtype=np.float32).reshape(3, 3)
    write_array(program, "u_rows", full)
    assert np.array_equal(_rows(program), full)
    write_array(program, "u_rows", full[:1] + 10)
    assert np.array_equal(_rows(program), np.vstack([full[:1] + 10, np.zeros((2, 3))]))
    write_array(program, "u_rows", np.vstack([full, full]) + 20)
    assert np.array_equal(_rows(program), full + 20)
    write_array(program, "u_missing", full)  # a uniform the program lacks is skipped


def test_matrices_reach_gl_column_major(program):
    from engine.render.passes.common import set_matrix

    matrix = np.arange(16, dtype=np.float64).reshape(4, 4)  # row-major, as numpy builds it
    set_matrix(program, "u_matrix", matrix)
    stored = np.frombuffer(program["u_matrix"].read(), dtype=np.float32).reshape(4, 4)
    assert np.array_equal(stored.T, matrix)
    set_matrix(program, "u_missing", matrix)


def test_a_value_the_program_holds_is_not_written_again(program, monkeypatch):
    import moderngl

    from engine.render.passes.common import set_matrix, write_array

    writes: list[str] = []
    real_write = moderngl.Uniform.write
    monkeypatch.setattr(
        moderngl.Uniform,
        "write",
        lambda self, data: writes.append(self.name) or real_write(self, data),
    )
    matrix, rows = np.eye(4), np.ones((3, 3), np.float32)
    for _ in range(2):  # the second round repeats what the program holds: nothing is written
        set_matrix(program, "u_matrix", matrix)
        write_array(program, "u_rows", rows)
    assert writes == ["u_matrix", "u_rows"]
    set_matrix(program, "u_matrix", matrix * 2.0)  # a change is written, and reaches GL
    write_array(program, "u_rows", rows * 3.0)
    assert writes[2:] == ["u_matrix", "u_rows"]
    assert np.array_equal(_rows(program), rows * 3.0)
