"""Image decoding and safe file references, shared by every model loader.

Images are decoded with Pillow into RGBA8 with rows top to bottom, as files store them; the
renderer flips rows on upload so that texture coordinates follow OpenGL (v = 0 at the bottom).
"""

from __future__ import annotations

import io
from pathlib import Path, PurePosixPath

import numpy as np
from PIL import Image, UnidentifiedImageError

from engine.assets.mesh import ImageData
from engine.errors import AssetError

# Pillow's decoders signal broken files with several unrelated exception types.
_DECODE_ERRORS = (OSError, ValueError, SyntaxError, EOFError, Image.DecompressionBombError)


def load_image(path: str | Path) -> ImageData:
    """Decode an image file so textures, heightmaps and fonts share one pixel format."""
    path = Path(path)
    if not path.is_file():
        raise AssetError(path, "image file not found")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise AssetError(path, f"cannot read image: {exc.strerror or exc}") from exc
    return image_from_bytes(data, str(path))


def image_from_bytes(data: bytes, source: str) -> ImageData:
    """Decode encoded image bytes (PNG, JPEG, ...), e.g. an image embedded in a glTF buffer."""
    if not data:
        raise AssetError(source, "image data is empty")
    try:
        with Image.open(io.BytesIO(data)) as img:
            rgba = img.convert("RGBA")
    except UnidentifiedImageError:
        # Pillow also lands here for headers it rejects, such as a zero width or height.
        raise AssetError(source, "not a recognised image, or its header is invalid") from None
    except _DECODE_ERRORS as exc:
        raise AssetError(source, f"cannot decode image: {exc}") from exc
    pixels = np.asarray(rgba, dtype=np.uint8).reshape(rgba.height, rgba.width, 4)
    return ImageData(np.ascontiguousarray(pixels), source)


def resolve_inside(folder: Path, reference: str, owner: str | Path) -> Path:
    """Turn a file reference from a model into a path, refusing any that escapes ``folder``.

    Models come from untrusted places, so ``../secret`` or ``/etc/passwd`` must never be read.
    Backslashes are treated as separators because Windows exporters write them.
    """
    rel = PurePosixPath(reference.strip().replace("\\", "/"))
    is_drive = len(reference) > 1 and reference[1] == ":"
    if not rel.parts or rel.is_absolute() or is_drive or ".." in rel.parts:
        raise AssetError(owner, f"refuses file reference {reference!r}: it must stay in {folder}")
    base = folder.resolve()
    target = (base / rel).resolve()
    if not target.is_relative_to(base):
        raise AssetError(owner, f"refuses file reference {reference!r}: it leads out of {folder}")
    return target


class TextureFiles:
    """The texture images of one model load, each file read once. A file that is not there
    is an AssetError naming it and who referenced it, unless a ``fallback`` image was given
    (the viewer's ``--texture``, for models whose images went missing)."""

    def __init__(self, fallback: ImageData | None = None) -> None:
        self.fallback = fallback
        self._images: dict[Path, ImageData] = {}

    def get(self, target: Path, referrer: str) -> ImageData:
        image = self._images.get(target)
        if image is None:
            if not target.is_file():
                if self.fallback is None:
                    raise AssetError(target, f"texture not found (referenced by {referrer})")
                return self.fallback
            image = self._images[target] = load_image(target)
        return image
