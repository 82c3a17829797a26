"""Wavefront OBJ models with their MTL materials.

Conventions shared by every loader: texture coordinates are stored in OpenGL convention
(v = 0 at the bottom of the image), images stay top to bottom as files store them, and the
renderer flips image rows on upload. OBJ already puts v = 0 at the bottom, so its UVs are kept
as written (the glTF loader converts with v' = 1 - v).

Faces are grouped by material: ``g`` and ``o`` only name things, so each material in use gives
one ModelPart. Each distinct (position, uv, normal) corner becomes one vertex. Every file the
OBJ references must lie in its own folder, and every defect is reported with its line number.

Lenient, as Blender and assimp are (see :mod:`engine.assets.lenient`): a missing MTL file, a
``usemtl`` no MTL defines and a missing texture give a default material or the placeholder
texture and one warning; ``strict=True`` refuses them instead.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from engine.assets.image import read_asset_bytes
from engine.assets.lenient import LoadContext
from engine.assets.mesh import ImageData, Material, MeshData, Model, ModelPart, compute_normals
from engine.assets.paths import resolve_inside
from engine.errors import AssetError

_DEFAULT = "default"
_FLOAT32_MAX = float(np.finfo(np.float32).max)


def load_obj(
    path: str | Path, missing_texture: ImageData | None = None, *, strict: bool = False
) -> Model:
    """Load an OBJ (and its MTL files and textures) into one part per material used. What
    is missing (an MTL file, a material, a texture: ``missing_texture`` or the placeholder
    stands in) is one warning, or with ``strict`` an AssetError."""
    context = LoadContext(path, strict, missing_texture)
    return context.finish(read_obj(Path(path), context))


def read_obj(path: Path, context: LoadContext) -> Model:
    """:func:`load_obj` inside a load that ``context`` reports on."""
    parser = _ObjParser(path, context)
    for lineno, line in enumerate(_read_lines(path, "OBJ file"), 1):
        parser.feed(lineno, line)
    return parser.finish()


def _read_lines(path: Path, what: str) -> list[str]:
    return read_asset_bytes(path, what).decode("utf-8", errors="replace").splitlines()


def _rest_of(line: str) -> str:
    """Everything after the keyword, since names may contain spaces."""
    parts = line.split(None, 1)
    return parts[1].strip() if len(parts) > 1 else ""


def _floats(path: Path, lineno: int, fields: list[str], need: int, keep: int) -> list[float]:
    """Parse ``need``..``keep`` finite numbers (extra trailing fields such as w are ignored)."""
    if len(fields) < need:
        raise AssetError(path, f"line {lineno}: expected {need} numbers, found {len(fields)}")
    try:
        values = [float(f) for f in fields[:keep]]
    except ValueError as exc:
        raise AssetError(path, f"line {lineno}: malformed number ({exc})") from None
    if not all(abs(v) <= _FLOAT32_MAX for v in values):  # also false for NaN
        raise AssetError(path, f"line {lineno}: number is not finite in 32-bit floats")
    return values


class _ObjParser:
    """Line-by-line OBJ state: vertex pools, materials and the triangle corners per material."""

    def __init__(self, path: Path, context: LoadContext) -> None:
        self.path = path
        self.positions: list[list[float]] = []
        self.uvs: list[list[float]] = []
        self.normals: list[list[float]] = []
        self.materials: dict[str, Material] = {}
        self.context = context
        self.used: dict[str, int] = {}  # material name -> the line first using it
        self.corners: dict[str, list[tuple[int, int, int]]] = {}
        self.current = _DEFAULT

    def feed(self, lineno: int, line: str) -> None:
        """Handle one line; keywords that do not affect triangles (g, o, s, l, ...) are skipped."""
        fields = line.split()
        if not fields or fields[0].startswith("#"):
            return
        key, rest = fields[0], fields[1:]
        if key == "v":
            self.positions.append(_floats(self.path, lineno, rest, 3, 3))
        elif key == "vt":
            uv = _floats(self.path, lineno, rest, 1, 2)
            self.uvs.append(uv if len(uv) == 2 else [uv[0], 0.0])
        elif key == "vn":
            self.normals.append(_floats(self.path, lineno, rest, 3, 3))
        elif key == "f":
            self._face(lineno, rest)
        elif key == "usemtl":
            self._use_material(lineno, _rest_of(line))
        elif key == "mtllib":
            self._material_library(lineno, _rest_of(line))

    def _face(self, lineno: int, fields: list[str]) -> None:
        if len(fields) < 3:
            found = len(fields)
            raise AssetError(self.path, f"line {lineno}: a face needs 3 vertices, got {found}")
        ring = [self._corner(lineno, token) for token in fields]
        tris = self.corners.setdefault(self.current, [])
        for i in range(1, len(ring) - 1):  # fan: (0, i, i + 1) covers any convex polygon
            tris += (ring[0], ring[i], ring[i + 1])

    def _corner(self, lineno: int, token: str) -> tuple[int, int, int]:
        parts = token.split("/")
        if len(parts) > 3 or not parts[0]:
            raise AssetError(self.path, f"line {lineno}: malformed face vertex {token!r}")
        v = self._index(lineno, parts[0], len(self.positions), "vertex")
        t = self._index(lineno, parts[1], len(self.uvs), "uv") if len(parts) > 1 else -1
        n = self._index(lineno, parts[2], len(self.normals), "normal") if len(parts) > 2 else -1
        return v, t, n

    def _index(self, lineno: int, text: str, count: int, what: str) -> int:
        """0-based index from a 1-based or negative (relative to this line) OBJ index."""
        if not text:
            return -1
        try:
            i = int(text)
        except ValueError:
            raise AssetError(self.path, f"line {lineno}: malformed {what} index {text!r}") from None
        if i == 0:
            raise AssetError(self.path, f"line {lineno}: {what} index 0 (OBJ counts from 1)")
        resolved = i - 1 if i > 0 else count + i
        if not 0 <= resolved < count:
            raise AssetError(
                self.path, f"line {lineno}: {what} index {i} out of range ({count} defined so far)"
            )
        return resolved

    def _use_material(self, lineno: int, name: str) -> None:
        if not name:
            raise AssetError(self.path, f"line {lineno}: usemtl without a material name")
        self.current = name
        self.used.setdefault(name, lineno)

    def _material_library(self, lineno: int, names: str) -> None:
        """``mtllib`` may list several files; a single name with spaces is tried first."""
        if not names:
            raise AssetError(self.path, f"line {lineno}: mtllib without a file name")
        folder = self.path.parent
        whole = resolve_inside(folder, names, self.path)
        refs = [names] if whole.is_file() or " " not in names else names.split()
        for ref in refs:
            mtl = resolve_inside(folder, ref, self.path)
            if not mtl.is_file():
                self.context.problem(
                    f"MTL file {ref!r} not found (mtllib at {self.path}:{lineno}); its "
                    "materials are the default",
                    mtl,
                )
                continue
            lines = _read_lines(mtl, "MTL file")
            self.materials.update(_parse_mtl(mtl, lines, self.context))

    def finish(self) -> Model:
        """Turn the collected corners into de-duplicated meshes, one part per material."""
        for name, lineno in self.used.items():
            if name not in self.materials:
                self.context.problem(
                    f"line {lineno}: material {name!r} is not defined by any mtllib; it is "
                    "the default"
                )
        parts = [
            ModelPart(self._mesh(name, corners), self.materials.get(name) or Material())
            for name, corners in self.corners.items()
            if corners
        ]
        return Model(parts, str(self.path))

    def _mesh(self, name: str, corners: list[tuple[int, int, int]]) -> MeshData:
        table = np.asarray(corners, dtype=np.int64)
        unique, first, inverse = np.unique(table, axis=0, return_index=True, return_inverse=True)
        order = np.argsort(first)  # keep vertices in the order the file first uses them
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        unique = unique[order]
        indices = rank[inverse.reshape(-1)]
        positions = np.asarray(self.positions, dtype=np.float32)[unique[:, 0]]
        # A trailing zero row makes index -1 (no uv / no normal) pick a neutral value.
        uvs = np.vstack([np.asarray(self.uvs, np.float32).reshape(-1, 2), np.zeros((1, 2))])
        normals = np.vstack([np.asarray(self.normals, np.float32).reshape(-1, 3), np.zeros((1, 3))])
        vertex_normals = normals[unique[:, 2]]
        missing = unique[:, 2] < 0
        if missing.any():
            vertex_normals[missing] = compute_normals(positions, indices)[missing]
        return MeshData(
            positions,
            vertex_normals,
            uvs[unique[:, 1]],
            indices,
            name=f"{self.path.stem}/{name}",
            has_uvs=bool((unique[:, 1] >= 0).all()),
        )


def _parse_mtl(path: Path, lines: list[str], context: LoadContext) -> dict[str, Material]:
    """Read the Phong subset of MTL that the renderer uses; other statements are ignored."""
    materials: dict[str, Material] = {}
    current: Material | None = None
    for lineno, line in enumerate(lines, 1):
        fields = line.split()
        if not fields or fields[0].startswith("#"):
            continue
        key, rest = fields[0], fields[1:]
        if key == "newmtl":
            name = _rest_of(line)
            if not name:
                raise AssetError(path, f"line {lineno}: newmtl without a name")
            current = materials[name] = Material(name)
        elif key in ("Kd", "d", "Tr", "Ns", "Ks", "map_Kd"):
            if current is None:
                raise AssetError(path, f"line {lineno}: {key} before any newmtl")
            _apply_mtl(path, lineno, key, rest, current, context)
    return materials


def _apply_mtl(
    path: Path,
    lineno: int,
    key: str,
    fields: list[str],
    mat: Material,
    context: LoadContext,
) -> None:
    if key == "map_Kd":
        mat.texture = _texture(path, lineno, fields, context)
        return
    values = _floats(path, lineno, fields, 1, 3)
    if key == "Kd":
        rgb = values * 3 if len(values) == 1 else _floats(path, lineno, fields, 3, 3)
        mat.base_color = (rgb[0], rgb[1], rgb[2], mat.base_color[3])
    elif key in ("d", "Tr"):
        alpha = values[0] if key == "d" else 1.0 - values[0]
        mat.base_color = (*mat.base_color[:3], min(max(alpha, 0.0), 1.0))
    elif key == "Ns":
        mat.shine_damper = max(values[0], 1.0)
    else:  # Ks: the Phong shader has one scalar specular strength
        mat.reflectivity = float(np.mean(values * 3 if len(values) == 1 else values))


def _texture(path: Path, lineno: int, fields: list[str], context: LoadContext) -> ImageData:
    """Resolve ``map_Kd [-options] file`` next to the MTL, loading each image only once."""
    rest = list(fields)
    while rest and rest[0].startswith("-"):  # options such as -s 1 1 1 or -clamp on
        rest.pop(0)
        while rest and (rest[0] in ("on", "off") or _is_number(rest[0])):
            rest.pop(0)
    if not rest:
        raise AssetError(path, f"line {lineno}: map_Kd without a file name")
    return context.texture_at(path.parent, " ".join(rest), f"{path}:{lineno}")


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
