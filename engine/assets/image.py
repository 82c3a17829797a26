"""Image decoding, shared by every loader: textures, heightmaps, font pages, cube-map faces.

Images are decoded with Pillow into RGBA8 with rows top to bottom, as files store them; the
renderer flips rows on upload so that texture coordinates follow OpenGL (v = 0 at the bottom).
An image's declared size is checked against :mod:`engine.assets.limits` from its header,
before its pixels are decoded, and every decoding failure is an AssetError naming the source.
"""

from __future__ import annotations

import io
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from engine.assets import registry
from engine.assets.limits import check_image_size
from engine.assets.mesh import ImageData
from engine.errors import AssetError

# Pillow's decoders signal broken files with several unrelated exception types.
_DECODE_ERRORS = (OSError, ValueError, SyntaxError, EOFError, IndexError)


def load_image(path: str | Path) -> ImageData:
    """Decode an image file (PNG, JPEG, ...) into RGBA8, as textures and fonts use it; the
    image is tracked (engine.assets.registry), so a hot reload of the file updates it."""
    image = image_from_bytes(read_asset_bytes(path, "image file"), str(path))
    registry.track(path, image, lambda: load_image(path))
    return image


def read_asset_bytes(path: str | Path, what: str) -> bytes:
    """The bytes of an asset file, or an AssetError saying it is not there or unreadable."""
    path = Path(path)
    if not path.is_file():
        raise AssetError(path, f"{what} not found")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise AssetError(path, f"cannot read {what}: {exc.strerror or exc}") from exc


def image_from_bytes(data: bytes, source: str) -> ImageData:
    """Decode encoded image bytes (PNG, JPEG, ...), e.g. an image embedded in a glTF buffer."""
    with open_image(data, source) as img:
        rgba = img.convert("RGBA")
    pixels = np.asarray(rgba, dtype=np.uint8).reshape(rgba.height, rgba.width, 4)
    return ImageData(np.ascontiguousarray(pixels), source)


@contextmanager
def open_image(data: bytes, source: str) -> Iterator[Image.Image]:
    """A Pillow image of ``data`` whose size is within the limits; whatever Pillow raises
    inside the block (while decoding) becomes an AssetError naming ``source``."""
    if not data:
        raise AssetError(source, "image data is empty")
    try:
        with warnings.catch_warnings():
            # Sizes are checked against the engine's own limits just below.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            img = Image.open(io.BytesIO(data))
        with img:
            check_image_size(img.width, img.height, source, len(data))
            yield img
    except UnidentifiedImageError:
        # Pillow also lands here for headers it rejects, such as a zero width or height.
        raise AssetError(
            source, "not a recognised image, or its header is invalid (a zero size?)"
        ) from None
    except Image.DecompressionBombError as exc:
        raise AssetError(source, f"image is too large to decode safely ({exc})") from None
    except _DECODE_ERRORS as exc:
        raise AssetError(source, f"cannot decode image: {exc}") from exc
