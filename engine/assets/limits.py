"""Size limits every loader checks before it allocates, in one place.

A file may declare sizes its bytes cannot back (an accessor of 10^12 elements in a 1 KiB
glTF, a 65535 x 65535 font page) or sizes no game needs; either is refused with an AssetError
before numpy or Pillow allocates anything, so a hostile or broken file cannot exhaust memory.
The limits are generous for real assets and can be changed for a whole program with
:func:`set_asset_limits`, or for a block with :func:`asset_limits`.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path

from engine.errors import AssetError


@dataclass(frozen=True, slots=True)
class AssetLimits:
    """``max_elements``: numbers in one array a file declares (an accessor's count times its
    width, a font's page area); ``max_image_side`` and ``max_image_pixels``: an image's
    width or height, and width times height (Pillow's own decompression-bomb limit,
    ``PIL.Image.MAX_IMAGE_PIXELS`` doubled, also applies and is reported the same way);
    ``max_image_expansion``: decoded RGBA bytes per byte of the encoded image, past the first
    ``SMALL_IMAGE_BYTES`` (no codec Pillow reads compresses a real image 4096 to 1, so a
    small file declaring a big image is a truncated or hostile one, refused before its
    pixels are allocated)."""

    max_elements: int = 10**8
    max_image_side: int = 16384
    max_image_pixels: int = 16384 * 16384
    max_image_expansion: int = 4096


SMALL_IMAGE_BYTES = 16 * 2**20


_current = [AssetLimits()]


def current_limits() -> AssetLimits:
    """The limits loaders check now."""
    return _current[0]


def set_asset_limits(limits: AssetLimits) -> AssetLimits:
    """Make ``limits`` the ones every loader checks; returns the previous ones."""
    if not isinstance(limits, AssetLimits):
        raise TypeError(f"expected AssetLimits, got {limits!r}")
    previous, _current[0] = _current[0], limits
    return previous


@contextmanager
def asset_limits(**changes: int) -> Iterator[AssetLimits]:
    """``with asset_limits(max_elements=10**6): ...`` checks tighter (or looser) limits
    inside the block and restores the previous ones after it."""
    previous = set_asset_limits(replace(current_limits(), **changes))
    try:
        yield current_limits()
    finally:
        set_asset_limits(previous)


def check_elements(count: int, what: str, source: str | Path | None) -> None:
    """Refuse an array of ``count`` numbers over the limit, before it is allocated."""
    limit = current_limits().max_elements
    if count > limit:
        raise AssetError(source, f"{what} declares {count} elements, over the limit of {limit}")


def check_image_size(
    width: int, height: int, source: str | Path | None, encoded_bytes: int | None = None
) -> None:
    """Refuse an image whose declared width, height or area is over the limits, or (given
    the size of its encoded data) that could not have been encoded in so few bytes."""
    limits = current_limits()
    side = limits.max_image_side
    if width > side or height > side or width * height > limits.max_image_pixels:
        raise AssetError(
            source,
            f"image is {width}x{height} pixels, over the limit of {side} a side and "
            f"{limits.max_image_pixels} pixels",
        )
    decoded = width * height * 4
    if encoded_bytes is not None and decoded > max(
        SMALL_IMAGE_BYTES, encoded_bytes * limits.max_image_expansion
    ):
        raise AssetError(
            source,
            f"image declares {width}x{height} pixels in only {encoded_bytes} bytes: "
            "truncated, or not a real image",
        )
