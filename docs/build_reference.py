"""Build the API reference (HTML, with pdoc) from the docstrings: ``make docs``.

Usage: python docs/build_reference.py [OUT_DIR]   (default build/docs)

Every public module of ``engine`` gets a page, and ``engine`` itself lists the public API
(its ``__all__``). Any warning pdoc raises (a name in ``__all__`` that does not resolve, a
module that fails to import, a broken docstring) fails the build, so the reference never
silently loses a page.
"""

from __future__ import annotations

import pkgutil
import sys
import warnings
from pathlib import Path

import pdoc

import engine


def public_modules() -> list[str]:
    """``engine`` and its public modules and packages (pdoc walks into the packages; it
    would not from ``engine`` alone, whose ``__all__`` names no modules)."""
    children = pkgutil.iter_modules(engine.__path__, "engine.")
    return ["engine", *sorted(m.name for m in children if not m.name[7:].startswith("_"))]


def build(out: Path) -> list[str]:
    """Write the reference under ``out``; the warnings pdoc raised (empty: a clean build)."""
    for name in engine._LAZY:  # pdoc reads module dicts; the lazy names resolve on access
        setattr(engine, name, getattr(engine, name))
    pdoc.render.configure(docformat="markdown", footer_text="Natura API reference")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pdoc.pdoc(*public_modules(), output_directory=out)
    return [str(w.message) for w in caught]


def main(argv: list[str]) -> int:
    out = Path(argv[0] if argv else "build/docs")
    problems = build(out)
    for problem in problems:
        print(f"docs: {problem}", file=sys.stderr)
    if problems:
        return 1
    count = len(public_modules())
    print(f"docs: {out / 'index.html'} ({count} top-level modules and packages)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
