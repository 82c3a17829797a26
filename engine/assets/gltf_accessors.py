"""The binary side of glTF: GLB container, buffers, buffer views and accessors.

Every size a file declares is checked against the bytes really present before numpy looks at
them, so a broken or hostile file fails with a message naming the offending object instead of
reading garbage or another object's memory.
"""

from __future__ import annotations

import base64
import binascii
import struct
from pathlib import Path
from typing import Any
from urllib.parse import unquote, unquote_to_bytes

import numpy as np
from pygltflib import GLTF2

from engine.assets.limits import check_elements
from engine.assets.paths import has_scheme, resolve_inside
from engine.errors import AssetError

GLB_MAGIC = b"glTF"
_CHUNK_JSON = 0x4E4F534A
_CHUNK_BIN = 0x004E4942
_STRIDES = range(4, 253, 4)

COMPONENTS: dict[int, np.dtype] = {
    5120: np.dtype("<i1"),
    5121: np.dtype("<u1"),
    5122: np.dtype("<i2"),
    5123: np.dtype("<u2"),
    5125: np.dtype("<u4"),
    5126: np.dtype("<f4"),
}
UNSIGNED = frozenset({5121, 5123, 5125})
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
# Normalised integers map their full range onto [0, 1] (unsigned) or [-1, 1] (signed).
_NORM_SCALE = {"i1": 127.0, "u1": 255.0, "i2": 32767.0, "u2": 65535.0, "u4": 4294967295.0}


def split_glb(data: bytes, path: Path) -> tuple[str, bytes | None]:
    """Check a GLB header and chunk table; return the JSON text and the BIN chunk if any."""
    if not data:
        raise AssetError(path, "file is empty")
    if len(data) < 12:
        raise AssetError(path, f"GLB header truncated ({len(data)} of 12 bytes)")
    magic, version, length = struct.unpack_from("<4sII", data)
    if magic != GLB_MAGIC:
        raise AssetError(path, f"not a GLB file (magic {magic!r}, expected {GLB_MAGIC!r})")
    if version != 2:
        raise AssetError(path, f"unsupported GLB version {version} (only 2 is supported)")
    if length != len(data):
        raise AssetError(path, f"GLB header declares {length} bytes but the file has {len(data)}")
    chunks: list[tuple[int, bytes]] = []
    offset = 12
    while offset < length:
        if offset + 8 > length:
            raise AssetError(path, f"GLB chunk {len(chunks)} header truncated")
        size, kind = struct.unpack_from("<II", data, offset)
        start = offset + 8
        if start + size > length:
            raise AssetError(
                path, f"GLB chunk {len(chunks)} declares {size} bytes, {length - start} remain"
            )
        chunks.append((kind, data[start : start + size]))
        offset = start + size
    if not chunks or chunks[0][0] != _CHUNK_JSON:
        raise AssetError(path, "GLB does not start with a JSON chunk")
    binary = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == _CHUNK_BIN else None
    return decode_json_text(chunks[0][1], path), binary


def decode_json_text(raw: bytes, path: Path) -> str:
    """glTF JSON is UTF-8 (a byte-order mark is tolerated)."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise AssetError(
            path, f"JSON is not valid UTF-8 ({exc.reason} at byte {exc.start})"
        ) from None


def integer(value: Any, what: str, path: Path, minimum: int = 0) -> int:
    """A JSON integer field, refusing strings, floats, booleans and out-of-range values."""
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise AssetError(path, f"{what} must be an integer >= {minimum}, got {value!r}")
    return value


_PLURALS = {"mesh": "meshes"}


def pick(
    items: list | None, index: Any, owner: str, kind: str, path: Path, holder: str = "the file"
) -> Any:
    """``items[index]`` for a reference from ``owner`` to a ``kind`` ("node 0" to a "skin")
    that ``holder`` defines, with an error saying what was referred to and what there is."""
    items = items or []
    plural = _PLURALS.get(kind, f"{kind}s")
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(items):
        if not items:
            has = f"{holder} defines no {plural}"
        elif len(items) == 1:
            has = f"{holder} defines only {kind} 0"
        else:
            has = f"{holder} defines only {plural} 0..{len(items) - 1}"
        raise AssetError(path, f"{owner} refers to {kind} {index!r}, but {has}")
    if items[index] is None:
        raise AssetError(path, f"{owner} refers to {kind} {index}, which is null")
    return items[index]


def local_file(uri: Any, folder: Path, path: Path, what: str) -> Path:
    """The file a buffer or image URI names, confined to ``folder`` (URIs are %-encoded)."""
    if not isinstance(uri, str) or not uri:
        raise AssetError(path, f"{what} has an invalid uri {uri!r}")
    if has_scheme(uri):
        raise AssetError(path, f"{what}: refuses uri {uri[:80]!r} (only relative files and data:)")
    return resolve_inside(folder, unquote(uri), path)


def fetch_uri(uri: Any, folder: Path, path: Path, what: str) -> tuple[bytes, str]:
    """Bytes behind a buffer URI, and a name for them; only data: or local files."""
    if isinstance(uri, str) and uri.startswith("data:"):
        return decode_data_uri(uri, path, what), f"{path} ({what}, data URI)"
    target = local_file(uri, folder, path, what)
    if not target.is_file():
        raise AssetError(target, f"file not found ({what} of {path})")
    try:
        return target.read_bytes(), str(target)
    except OSError as exc:
        raise AssetError(target, f"cannot read ({what} of {path}): {exc.strerror}") from exc


def decode_data_uri(uri: str, path: Path, what: str) -> bytes:
    """The payload of a ``data:[type][;base64],payload`` URI."""
    header, comma, payload = uri[5:].partition(",")
    if not comma:
        raise AssetError(path, f"{what}: data URI has no ',' before its payload")
    if not header.endswith(";base64"):
        return unquote_to_bytes(payload)
    try:
        return base64.b64decode(payload, validate=True)
    except (binascii.Error, ValueError) as exc:
        raise AssetError(path, f"{what}: data URI is not valid base64 ({exc})") from None


class BinaryData:
    """Bounds-checked access to one document's buffers; each buffer is read at most once."""

    def __init__(self, gltf: GLTF2, path: Path, glb_binary: bytes | None) -> None:
        self.gltf = gltf
        self.path = path
        self._glb_binary = glb_binary
        self._buffers: dict[int, bytes] = {}

    def buffer(self, index: int, what: str) -> bytes:
        """A buffer's bytes, which must match its declared byteLength."""
        buf = pick(self.gltf.buffers, index, what, "buffer", self.path)
        if index not in self._buffers:
            declared = integer(buf.byteLength, f"buffer {index} byteLength", self.path, 1)
            if buf.uri is None:
                data = self._glb_buffer(index, declared)
            else:
                data, _ = fetch_uri(buf.uri, self.path.parent, self.path, f"buffer {index}")
                if len(data) != declared:
                    raise AssetError(
                        self.path, f"buffer {index} declares {declared} bytes but has {len(data)}"
                    )
            self._buffers[index] = data
        return self._buffers[index]

    def _glb_buffer(self, index: int, declared: int) -> bytes:
        if index != 0 or self._glb_binary is None:
            raise AssetError(self.path, f"buffer {index} has no uri and no GLB BIN chunk backs it")
        if len(self._glb_binary) < declared:
            found = len(self._glb_binary)
            raise AssetError(
                self.path, f"buffer 0 declares {declared} bytes, the GLB BIN chunk has {found}"
            )
        return self._glb_binary[:declared]

    def view(self, index: Any, what: str) -> tuple[memoryview, int | None]:
        """The bytes of a bufferView and its byteStride (None when tightly packed)."""
        bv = pick(self.gltf.bufferViews, index, what, "bufferView", self.path)
        name = f"bufferView {index}"
        data = self.buffer(bv.buffer, name)
        offset = integer(bv.byteOffset or 0, f"{name} byteOffset", self.path)
        length = integer(bv.byteLength, f"{name} byteLength", self.path, 1)
        if offset + length > len(data):
            raise AssetError(
                self.path,
                f"{name} spans bytes {offset}..{offset + length} "
                f"but buffer {bv.buffer} has {len(data)}",
            )
        stride = bv.byteStride
        if stride is not None and integer(stride, f"{name} byteStride", self.path) not in _STRIDES:
            raise AssetError(
                self.path, f"{name} byteStride {stride} is not a multiple of 4 in 4..252"
            )
        return memoryview(data)[offset : offset + length], stride

    def floats(self, index: Any, types: tuple[str, ...], what: str) -> np.ndarray:
        """An accessor as float32, applying ``normalized`` to integer components; NaN and
        infinity are refused (no attribute, matrix or key may hold them)."""
        raw, accessor = self._read(index, types, what)
        values = raw.astype(np.float32)
        if raw.dtype.kind == "f":
            if not np.isfinite(values).all():
                raise AssetError(self.path, f"accessor {index} ({what}) holds NaN or infinity")
            return values
        if accessor.normalized:
            values = np.maximum(values / _NORM_SCALE[raw.dtype.str[1:]], -1.0)
        return values

    def integers(
        self, index: Any, types: tuple[str, ...], components: frozenset[int], what: str
    ) -> np.ndarray:
        """An accessor of unsigned integers (indices, joints) restricted to ``components``."""
        return self._read(index, types, what, components)[0].astype(np.int64)

    def _read(
        self,
        index: Any,
        types: tuple[str, ...],
        what: str,
        components: frozenset[int] = frozenset(COMPONENTS),
    ) -> tuple[np.ndarray, Any]:
        accessor = pick(self.gltf.accessors, index, what, "accessor", self.path)
        name = f"accessor {index} ({what})"
        ctype = accessor.componentType
        if not isinstance(ctype, int) or ctype not in components:
            raise AssetError(
                self.path, f"{name}: componentType {ctype!r} is not one of {sorted(components)}"
            )
        dtype = COMPONENTS[ctype]
        if accessor.type not in types:
            raise AssetError(self.path, f"{name}: type {accessor.type!r}, expected {types}")
        width = _WIDTHS[accessor.type]
        count = integer(accessor.count, f"{name} count", self.path, 1)
        check_elements(count * width, name, self.path)
        if accessor.bufferView is None:
            values = np.zeros((count, width), dtype)
        else:
            offset = integer(accessor.byteOffset or 0, f"{name} byteOffset", self.path)
            values = self._strided(accessor.bufferView, offset, (count, width), dtype, name, False)
        if accessor.sparse is not None:
            self._apply_sparse(values, accessor.sparse, name)
        return values, accessor

    def _strided(
        self,
        view: Any,
        offset: int,
        shape: tuple[int, int],
        dtype: np.dtype,
        name: str,
        packed: bool,
    ) -> np.ndarray:
        """Copy ``shape`` elements out of a bufferView, honouring its byteStride."""
        data, stride = self.view(view, name)
        count, width = shape
        element = width * dtype.itemsize
        step = element if packed or stride is None else stride
        if step < element:
            raise AssetError(self.path, f"{name}: byteStride {step} < element size {element}")
        end = offset + step * (count - 1) + element
        if end > len(data):
            raise AssetError(
                self.path,
                f"{name} needs bytes {offset}..{end} of bufferView {view}, which has {len(data)}",
            )
        strides = (step, dtype.itemsize)
        return np.ndarray(shape, dtype, buffer=data, offset=offset, strides=strides).copy()

    def _apply_sparse(self, values: np.ndarray, sparse: Any, name: str) -> None:
        """Overwrite the elements a sparse accessor lists (indices and values are packed)."""
        count = integer(sparse.count, f"{name} sparse count", self.path, 1)
        if count > len(values):
            raise AssetError(
                self.path, f"{name}: sparse count {count} is more than its {len(values)} elements"
            )
        if sparse.indices is None or sparse.values is None:
            raise AssetError(self.path, f"{name}: sparse needs both indices and values")
        ctype = sparse.indices.componentType
        if not isinstance(ctype, int) or ctype not in UNSIGNED:
            raise AssetError(self.path, f"{name}: sparse indices componentType {ctype!r}")
        where = integer(sparse.indices.byteOffset or 0, f"{name} sparse offset", self.path)
        rows = self._strided(
            sparse.indices.bufferView, where, (count, 1), COMPONENTS[ctype], name, True
        ).reshape(-1)
        if int(rows.max()) >= len(values):
            raise AssetError(
                self.path, f"{name}: sparse index {int(rows.max())} >= count {len(values)}"
            )
        at = integer(sparse.values.byteOffset or 0, f"{name} sparse values offset", self.path)
        shape = (count, values.shape[1])
        values[rows] = self._strided(sparse.values.bufferView, at, shape, values.dtype, name, True)
