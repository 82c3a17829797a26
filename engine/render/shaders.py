"""GLSL loading: ``shaders/<name>.vert`` and ``.frag``, with ``#include "file.glsl"``.

Includes are expanded here with a line map kept beside the source, so a compile error from
the driver ("0:12(5): error: ...") is reported against the real file and line.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import moderngl

from engine.assets.registry import file_stamp
from engine.data_dirs import SHADER_DIR
from engine.errors import ShaderError

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$')
_LOCATION = re.compile(r"^\s*\d+:(\d+)\(\d+\):\s*(.*)$", re.MULTILINE)
_STAGES = {"vertex_shader": "vert", "fragment_shader": "frag", "geometry_shader": "geom"}


@dataclass(slots=True)
class ShaderSource:
    """Expanded GLSL text and, for each of its lines, the (file, line) it came from."""

    text: str
    origins: list[tuple[Path, int]]

    def origin(self, line: int) -> tuple[Path, int]:
        index = min(max(line - 1, 0), len(self.origins) - 1)
        return self.origins[index]


def load_source(path: Path, _seen: tuple[Path, ...] = ()) -> ShaderSource:
    """Read a shader file and expand its includes (relative to the including file)."""
    path = Path(path)
    if path in _seen:
        raise ShaderError(path, "include cycle: " + " -> ".join(p.name for p in (*_seen, path)))
    try:
        raw = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ShaderError(path, f"cannot read shader: {exc.strerror or exc}") from None
    lines: list[str] = []
    origins: list[tuple[Path, int]] = []
    for number, line in enumerate(raw.splitlines(), start=1):
        match = _INCLUDE.match(line)
        if match is None:
            lines.append(line)
            origins.append((path, number))
            continue
        included = (path.parent / match.group(1)).resolve()
        if not included.is_relative_to(path.parent.resolve()):
            raise ShaderError(path, f"include outside the shader folder: {match.group(1)}", number)
        inner = load_source(included, (*_seen, path))
        lines.extend(inner.text.splitlines())
        origins.extend(inner.origins)
    return ShaderSource("\n".join(lines) + "\n", origins)


def _compile_error(message: str, sources: dict[str, ShaderSource], fallback: Path) -> ShaderError:
    stage = next((s for s in _STAGES if s in message), None)
    source = sources.get(stage) if stage else None
    match = _LOCATION.search(message)
    if source is not None and match is not None:
        path, line = source.origin(int(match.group(1)))
        return ShaderError(path, match.group(2).strip(), line)
    detail = " ".join(message.split())
    return ShaderError(source.origins[0][0] if source else fallback, detail)


def with_defines(source: ShaderSource, defines: dict[str, int | float]) -> ShaderSource:
    """Insert ``#define`` lines after ``#version``; they map to the version line for errors.

    Variants with constant loop bounds matter on llvmpipe, where a loop bounded by a uniform
    costs several times the unrolled one.
    """
    if not defines:
        return source
    lines = source.text.splitlines()
    extra = [f"#define {key} {value}" for key, value in sorted(defines.items())]
    origins = [source.origins[0]] * len(extra)
    return ShaderSource(
        "\n".join([lines[0], *extra, *lines[1:]]) + "\n",
        [source.origins[0], *origins, *source.origins[1:]],
    )


def create_program(
    ctx: moderngl.Context,
    name: str,
    shader_dir: Path | None = None,
    defines: dict[str, int | float] | None = None,
    load: Callable[[Path], ShaderSource] = load_source,
) -> moderngl.Program:
    """Compile and link ``name``.vert/.frag (and .geom if present) from the shader folder;
    ``load`` reads and expands one file (a library passes one that remembers)."""
    folder = Path(shader_dir) if shader_dir is not None else SHADER_DIR
    sources: dict[str, ShaderSource] = {}
    for stage, ext in _STAGES.items():
        path = folder / f"{name}.{ext}"
        if path.exists():
            sources[stage] = with_defines(load(path), defines or {})
    for required in ("vertex_shader", "fragment_shader"):
        if required not in sources:
            missing = folder / f"{name}.{_STAGES[required]}"
            raise ShaderError(missing, "shader file not found")
    try:
        return ctx.program(**{stage: src.text for stage, src in sources.items()})
    except moderngl.Error as exc:
        raise _compile_error(str(exc), sources, folder / f"{name}.vert") from None


class ShaderLibrary:
    """Programs compiled once per context and shared by every pass that uses them; each file
    is read and expanded once, however many variants are compiled from it.

    Passes ask for their programs by name every frame, so :meth:`reload` can put a new
    program in an old one's place. One that fails to compile leaves the last good one in
    use and its error in :attr:`errors` until a later reload compiles. Replaced programs
    are released with the library, not at once: vertex arrays are cached by program name,
    which GL may give a new program again.
    """

    def __init__(self, ctx: moderngl.Context, shader_dir: Path | None = None) -> None:
        self.ctx = ctx
        self.shader_dir = shader_dir
        self._programs: dict[tuple, moderngl.Program] = {}
        self._sources: dict[Path, ShaderSource] = {}
        self._files: dict[tuple, set[Path]] = {}  # program key -> every file it was built from
        self._stamps: dict[Path, tuple[int, int] | None] = {}  # a file's stamp when read
        self._retired: list[moderngl.Program] = []
        self.errors: dict[tuple, ShaderError] = {}  # (name, defines) -> why its reload failed

    def _load(self, path: Path, used: set[Path]) -> ShaderSource:
        source = self._sources.get(path)
        if source is None:
            source = self._sources[path] = load_source(path)
            for file in {p for p, _ in source.origins}:
                self._stamps.setdefault(file, file_stamp(file))
        used.update(p for p, _ in source.origins)
        return source

    def get(self, name: str, **defines: int | float) -> moderngl.Program:
        """The program ``name`` compiled with ``defines`` (one compile per distinct set)."""
        key = (name, tuple(sorted(defines.items())))
        program = self._programs.get(key)
        if program is None:
            program = self._compile(key)
            self._programs[key] = program
        return program

    def _compile(self, key: tuple) -> moderngl.Program:
        used: set[Path] = set()
        name, defines = key
        load = functools.partial(self._load, used=used)
        program = create_program(self.ctx, name, self.shader_dir, dict(defines), load)
        self._files[key] = used
        return program

    def files(self) -> dict[Path, tuple[int, int] | None]:
        """Every shader file read (includes too), with its stamp when read."""
        return dict(self._stamps)

    def reload(self, changed: set[Path]) -> list[ShaderError]:
        """Compile again every program built from a file in ``changed``; returns the errors
        of those that failed (each keeps its last good program)."""
        changed = {Path(p) for p in changed}
        for path in changed:
            self._sources.pop(path, None)
            self._stamps.pop(path, None)
        stale = [key for key, used in self._files.items() if used & changed]
        for path in {p for key in stale for p in self._files[key]}:
            self._sources.pop(path, None)  # an including file is expanded again too
        failed = []
        for key in stale:
            try:
                program = self._compile(key)
            except ShaderError as exc:
                self.errors[key] = exc
                failed.append(exc)
                continue
            self.errors.pop(key, None)
            self._retired.append(self._programs[key])
            self._programs[key] = program
        return failed

    def release(self) -> None:
        for program in (*self._programs.values(), *self._retired):
            program.release()
        self._programs.clear()
        self._retired.clear()
        self._files.clear()
