"""Cube maps on the CPU: six square faces in OpenGL's order, and loading them from six images.

Faces are ``right, left, top, bottom, front, back`` (+X, -X, +Y, -Y, +Z, -Z), each an RGBA8
ImageData with rows top to bottom as image files store them; cube maps are uploaded without
the row flip 2D textures get, because OpenGL's cube-map face coordinates already run down
the image. Files may also be named ``px nx py ny pz nz``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from engine.assets.image import load_image
from engine.assets.mesh import ImageData
from engine.assets.paths import resolve_inside
from engine.errors import AssetError

FACE_NAMES: tuple[str, ...] = ("right", "left", "top", "bottom", "front", "back")
FACE_ALIASES: tuple[str, ...] = ("px", "nx", "py", "ny", "pz", "nz")
IMAGE_SUFFIXES: tuple[str, ...] = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".webp")


@dataclass(eq=False, slots=True)
class CubeMapData:
    """Six square RGBA8 faces of one size, in FACE_NAMES order; ``source`` names the origin."""

    faces: tuple[ImageData, ...]
    source: str = "<generated>"

    def __post_init__(self) -> None:
        self.faces = tuple(self.faces)
        if len(self.faces) != len(FACE_NAMES):
            raise AssetError(self.source, f"a cube map needs 6 faces, got {len(self.faces)}")
        first = self.faces[0]
        if first.width != first.height:
            raise AssetError(
                first.source, f"cube map face 'right' is {first.width}x{first.height}, not square"
            )
        for name, face in zip(FACE_NAMES[1:], self.faces[1:], strict=True):
            if (face.width, face.height) != (first.width, first.height):
                raise AssetError(
                    face.source,
                    f"cube map face {name!r} is {face.width}x{face.height} but 'right' "
                    f"({first.source}) is {first.width}x{first.height}; all six faces must "
                    "be the same size",
                )

    @property
    def size(self) -> int:
        return self.faces[0].width

    @classmethod
    def from_array(cls, pixels: np.ndarray, source: str = "<generated>") -> CubeMapData:
        """From a (6, N, N, 4) uint8 array, faces in FACE_NAMES order."""
        pixels = np.asarray(pixels, dtype=np.uint8)
        if pixels.ndim != 4 or pixels.shape[0] != 6 or pixels.shape[3] != 4:
            raise AssetError(source, f"cube map array must be (6, N, N, 4), got {pixels.shape}")
        faces = tuple(
            ImageData(np.ascontiguousarray(pixels[i]), f"{source}:{name}")
            for i, name in enumerate(FACE_NAMES)
        )
        return cls(faces, source)

    def to_array(self) -> np.ndarray:
        """The faces stacked as (6, N, N, 4) uint8."""
        return np.stack([face.pixels for face in self.faces])


def _find_face(folder: Path, index: int) -> Path:
    names = (FACE_NAMES[index], FACE_ALIASES[index])
    found = [
        path
        for path in sorted(folder.iterdir())
        if path.is_file() and path.stem.lower() in names and path.suffix.lower() in IMAGE_SUFFIXES
    ]
    if not found:
        tried = ", ".join(f"{n}.png" for n in names)
        raise AssetError(
            folder, f"cube map face {FACE_NAMES[index]!r} not found (expected {tried} or .jpg)"
        )
    if len(found) > 1:
        listed = ", ".join(p.name for p in found)
        raise AssetError(folder, f"cube map face {FACE_NAMES[index]!r} is ambiguous: {listed}")
    return resolve_inside(folder, found[0].name, folder)  # a face linked out is refused


def load_cubemap(folder: str | Path) -> CubeMapData:
    """Load the six faces ``right left top bottom front back`` (or ``px nx ...``) of a folder.

    Raises AssetError naming the folder for a missing or ambiguous face or one that is a
    symlink out of the folder, and naming the file for a face that cannot be decoded, is not
    square, or differs in size from the others.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise AssetError(folder, "cube map folder not found")
    paths = [_find_face(folder, i) for i in range(len(FACE_NAMES))]
    return load_cubemap_files(paths, source=str(folder))


def load_cubemap_files(paths: list[str | Path], source: str | None = None) -> CubeMapData:
    """Load a cube map from six image paths in FACE_NAMES order."""
    if len(paths) != len(FACE_NAMES):
        raise AssetError(source, f"a cube map needs 6 face images, got {len(paths)}")
    faces = tuple(load_image(path) for path in paths)
    return CubeMapData(faces, source or str(Path(paths[0]).parent))
