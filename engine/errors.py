"""Typed errors: every failure names the file (or thing) and what is wrong with it."""

from __future__ import annotations

from pathlib import Path


class EngineError(Exception):
    """Base of every error the engine raises on purpose."""


class AssetError(EngineError):
    """A model, image, font or other asset could not be loaded."""

    def __init__(self, path: str | Path | None, problem: str) -> None:
        self.path = None if path is None else str(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}" if self.path else problem)


class ShaderError(EngineError):
    """A shader failed to compile or link; ``line`` is the first failing source line."""

    def __init__(self, path: str | Path, problem: str, line: int | None = None) -> None:
        self.path = str(path)
        self.line = line
        self.problem = problem
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {problem}")


class ContextError(EngineError):
    """No OpenGL 3.3 context could be created (no display, no EGL, too old a driver)."""
