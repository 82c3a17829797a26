"""The one check every file reference inside an asset goes through.

Models, fonts and cube maps come from untrusted places, so a path one of them names (a glTF
buffer or image, an MTL file or texture, a BMFont page, a COLLADA image) is only ever read
from inside the asset's own folder: ``..`` steps, absolute paths, Windows drives, URI schemes
(``file:``, ``http:``, ...; glTF ``data:`` URIs never get here) and symlinks that resolve out
of the folder are refused with an AssetError naming the reference. A refused path is an error
even where a missing file would only be a warning: a missing texture is a mistake, a path out
of the folder is an attack.
"""

from __future__ import annotations

import re
from pathlib import Path, PurePosixPath

from engine.errors import AssetError

# RFC 3986 scheme, which also matches Windows drives ("C:"): both are refused.
_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


def has_scheme(reference: str) -> bool:
    """True for ``file:...``, ``http://...``, ``data:...`` or a drive such as ``C:``."""
    return bool(_SCHEME.match(reference.strip()))


def resolve_inside(folder: str | Path, reference: str, owner: str | Path) -> Path:
    """The file ``reference`` names, relative to ``folder``, refusing any way out of it.

    ``owner`` is the asset that holds the reference (the error names it and the reference).
    Backslashes count as separators because Windows exporters write them. The result is
    resolved (symlinks followed), so what is read is what was checked.
    """
    text = reference.strip() if isinstance(reference, str) else ""
    refused = f"refuses file reference {reference!r}"
    if not text or "\0" in text:
        raise AssetError(owner, f"{refused}: it is empty or holds a NUL")
    if has_scheme(text):
        raise AssetError(owner, f"{refused}: only relative paths inside {folder} are read")
    rel = PurePosixPath(text.replace("\\", "/"))
    if rel.is_absolute() or ".." in rel.parts:
        raise AssetError(owner, f"{refused}: it must stay in {folder}")
    base = Path(folder).resolve()
    try:
        target = (base / rel).resolve()
    except (OSError, RuntimeError) as exc:  # a symlink loop, a name too long
        raise AssetError(owner, f"{refused}: it cannot be resolved ({exc})") from None
    if not target.is_relative_to(base):
        raise AssetError(owner, f"{refused}: it leads out of {folder}")
    return target
