"""Every shader in shaders/ compiles; a broken one raises ShaderError naming file and line."""

import pytest

from engine.data_dirs import SHADER_DIR
from engine.errors import ShaderError
from engine.render.shaders import create_program, load_source

pytestmark = pytest.mark.gl


def _programs():
    return sorted({p.stem for p in SHADER_DIR.glob("*.vert")})


@pytest.mark.parametrize("name", _programs())
def test_every_shader_compiles_and_links(ctx, name):
    program = create_program(ctx, name)
    program.release()


def test_every_shader_starts_with_version_330_core():
    for path in list(SHADER_DIR.glob("*.vert")) + list(SHADER_DIR.glob("*.frag")):
        assert path.read_text().splitlines()[0] == "#version 330 core", path


def _write(tmp_path, name, vert, frag):
    (tmp_path / f"{name}.vert").write_text(vert)
    (tmp_path / f"{name}.frag").write_text(frag)


VERT = (
    "#version 330 core\nin vec3 in_position;\nvoid main() { gl_Position = vec4(in_position, 1); }\n"
)


def test_compile_error_names_file_and_line(ctx, tmp_path):
    frag = "#version 330 core\nout vec4 c;\nvoid main() {\n    c = vec4(1)\n}\n"
    _write(tmp_path, "bad", VERT, frag)
    with pytest.raises(ShaderError) as info:
        create_program(ctx, "bad", tmp_path)
    assert info.value.path.endswith("bad.frag")
    assert info.value.line in (4, 5)
    assert "bad.frag:" in str(info.value)


def test_error_inside_include_points_at_included_file(ctx, tmp_path):
    (tmp_path / "common.glsl").write_text("float helper() {\n    return undefined_name;\n}\n")
    frag = (
        '#version 330 core\n#include "common.glsl"\nout vec4 c;\n'
        "void main() { c = vec4(helper()); }\n"
    )
    _write(tmp_path, "inc", VERT, frag)
    with pytest.raises(ShaderError) as info:
        create_program(ctx, "inc", tmp_path)
    assert info.value.path.endswith("common.glsl")
    assert info.value.line == 2


def test_link_error_is_a_shader_error(ctx, tmp_path):
    vert = (
        "#version 330 core\nout vec3 v_a;\nvoid main() { v_a = vec3(1); gl_Position = vec4(0); }\n"
    )
    frag = "#version 330 core\nin vec4 v_a;\nout vec4 c;\nvoid main() { c = v_a; }\n"
    _write(tmp_path, "link", vert, frag)
    with pytest.raises(ShaderError):
        create_program(ctx, "link", tmp_path)


def test_missing_shader_file(tmp_path, ctx):
    (tmp_path / "half.vert").write_text(VERT)
    with pytest.raises(ShaderError, match=r"half\.frag: shader file not found"):
        create_program(ctx, "half", tmp_path)


def test_include_cycle_and_escape_are_refused(tmp_path):
    (tmp_path / "a.glsl").write_text('#include "b.glsl"\n')
    (tmp_path / "b.glsl").write_text('#include "a.glsl"\n')
    with pytest.raises(ShaderError, match="include cycle"):
        load_source(tmp_path / "a.glsl")
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "x.frag").write_text('#include "../a.glsl"\n')
    with pytest.raises(ShaderError, match="outside the shader folder"):
        load_source(sub / "x.frag")


@pytest.mark.parametrize("lights", range(5))
def test_entity_variants_for_each_point_light_count(ctx, lights):
    program = create_program(ctx, "entity", defines={"POINT_LIGHTS": lights})
    assert ("u_point_position" in program) == (lights > 0)
    program.release()


def test_error_line_is_right_in_a_variant_with_defines(ctx, tmp_path):
    frag = "#version 330 core\nout vec4 c;\nvoid main() {\n    c = vec4(X)\n}\n"
    _write(tmp_path, "def", VERT, frag)
    with pytest.raises(ShaderError) as info:
        create_program(ctx, "def", tmp_path, defines={"X": 1, "Y": 2})
    assert info.value.line in (4, 5)


def test_library_reads_each_file_once_across_variants(ctx, tmp_path, monkeypatch):
    import engine.render.shaders as shaders

    (tmp_path / "common.glsl").write_text("float half_of(float x) { return x * 0.5; }\n")
    (tmp_path / "s.vert").write_text(
        "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0, 1); }\n"
    )
    (tmp_path / "s.frag").write_text(
        '#version 330 core\n#include "common.glsl"\nout vec4 c;\n'
        "void main() { c = vec4(half_of(float(K))); }\n"
    )
    reads = []
    real = shaders.load_source
    monkeypatch.setattr(
        shaders, "load_source", lambda path, *seen: reads.append(path) or real(path, *seen)
    )
    library = shaders.ShaderLibrary(ctx, tmp_path)
    first, second = library.get("s", K=1), library.get("s", K=2)
    assert first is not second and library.get("s", K=1) is first
    assert sorted(p.name for p in reads) == ["common.glsl", "s.frag", "s.vert"]
    library.release()
