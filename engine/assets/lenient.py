"""What a model load puts up with, and the one warning line that says so.

Blender, assimp and three.js load an OBJ whose MTL file is gone, a material no library
defines or a texture that went missing: with a default material or a placeholder image, and a
warning. The engine's loaders do the same through a :class:`LoadContext`: each such problem is
noted, the load goes on, and at the end one warning line names the file and everything that
was missing (logger ``engine.assets``). With ``strict=True`` the first problem is an AssetError
instead. A texture named out of the asset's folder is such a problem too (it is never read,
and stands in as a missing one). What is never put up with: any other path out of the
folder, broken data, sizes over the limits. Those are errors either way.
"""

from __future__ import annotations

import functools
import logging
from pathlib import Path

from engine.assets.image import load_image
from engine.assets.mesh import ImageData, Model
from engine.assets.paths import resolve_inside
from engine.assets.textures import checker_texture
from engine.errors import AssetError

log = logging.getLogger("engine.assets")
MAGENTA = (255, 0, 255, 255)
# What to do about it, said once a load however many textures were missing.
MISSING_TEXTURE_HINT = (
    "missing textures are drawn as a magenta checker: load_model(path, texture=IMAGE) "
    "(python -m engine.viewer MODEL --texture IMAGE) paints them with an image of yours"
)
BLACK = (0, 0, 0, 255)


@functools.cache
def placeholder_texture() -> ImageData:
    """The image that stands in for a missing texture: a magenta and black checker, which no
    real material looks like, so a missing file is obvious on screen. One shared object."""
    image = checker_texture(64, 8, MAGENTA, BLACK)
    image.pixels.flags.writeable = False
    image.source = "<missing texture>"
    return image


class LoadContext:
    """The state of one model load shared by the format readers: strictness, the problems
    put up with so far, and the texture images read (each file once)."""

    def __init__(
        self, path: str | Path, strict: bool = False, missing_texture: ImageData | None = None
    ) -> None:
        self.path = Path(path)
        self.strict = strict
        self.missing_texture = missing_texture
        self.problems: list[str] = []
        self._images: dict[Path, ImageData] = {}
        self._textures_missing = False

    def problem(self, message: str, where: str | Path | None = None) -> None:
        """Something a lenient load puts up with: noted, or (strict) an AssetError naming
        ``where`` (default: the model file) and ``message``."""
        if self.strict:
            raise AssetError(where or self.path, message)
        self.problems.append(message)

    def note(self, message: str) -> None:
        """A remark for the warning line that is no problem, so strict loads make it too."""
        self.problems.append(message)

    def texture_at(self, folder: Path, reference: str, referrer: str) -> ImageData:
        """The texture file ``reference`` names in ``folder``. One the folder rule will not
        read (``..``, an absolute path, a URI: see engine.assets.paths) is never read: it
        is a problem, lenient (the stand-in, and the warning names it) or strict (an
        AssetError), as a missing file is; Blender and assimp load such models."""
        try:
            target = resolve_inside(folder, reference, self.path)
        except AssetError as refused:
            self.problem(f"{refused.problem} (referenced by {referrer})", self.path)
            self._textures_missing = True
            return self.missing_texture or placeholder_texture()
        return self.texture(target, referrer)

    def texture(self, target: Path, referrer: str) -> ImageData:
        """The image at ``target`` (already confined to the asset's folder); a missing file
        is a problem, and the stand-in (``missing_texture``, or the placeholder) is used."""
        image = self._images.get(target)
        if image is None:
            if not target.is_file():
                self.problem(f"texture {target} not found (referenced by {referrer})", target)
                self._textures_missing = True
                image = self.missing_texture or placeholder_texture()
            else:
                image = load_image(target)
            self._images[target] = image
        return image

    def finish(self, model: Model) -> Model:
        """Note an empty model, then log one line for everything put up with; ``model``."""
        if not model.parts:
            self.problem("holds no triangles, so the model draws nothing")
        if self._textures_missing and self.missing_texture is None:
            self.note(MISSING_TEXTURE_HINT)
        if self.problems:
            log.warning("%s: %s", self.path, "; ".join(self.problems))
        return model
