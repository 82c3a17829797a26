"""Finding a system or a render pass by what a user names it with: its type, its name or
the object itself (``app.get_system(CameraSystem)``, ``app.get_pass("shadow")``)."""

from __future__ import annotations


def matches(item: object, which: object) -> bool:
    """Whether ``item`` is ``which``: an instance of it (a type), named it (a string), or
    the very object."""
    if isinstance(which, type):
        return isinstance(item, which)
    if isinstance(which, str):
        return getattr(item, "name", None) == which
    return item is which


def label(which: object) -> str:
    """``which`` as an error message names it."""
    if isinstance(which, type):
        return which.__name__
    return repr(which if isinstance(which, str) else getattr(which, "name", which))
