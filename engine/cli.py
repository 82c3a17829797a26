"""Shared plumbing for the command-line tools (bench, view, the game).

Every tool reports a mistake the same way: one ``NAME: error: MESSAGE`` line on stderr and a
non-zero exit, never a traceback, whether the mistake is a bad flag (exit 2) or a file or
engine failure found while running (exit 1).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from engine.errors import EngineError

EXIT_FAILURE = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


class UsageError(Exception):
    """A bad command line; raised by :class:`CliParser` instead of printing usage and exiting."""


class CliParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors reach :func:`run_cli` as one line, without the usage dump."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def parse_size(text: str) -> tuple[int, int]:
    """``"1280x720"`` -> ``(1280, 720)``; an argparse ``type=`` so bad sizes are usage errors."""
    width, sep, height = text.lower().partition("x")
    if sep and width.isdigit() and height.isdigit() and int(width) > 0 and int(height) > 0:
        return int(width), int(height)
    raise argparse.ArgumentTypeError(f"bad size {text!r}: expected WIDTHxHEIGHT, e.g. 1280x720")


def render_scale(text: str) -> float | str:
    """``--render-scale``: ``auto`` or a number in [0.125, 1], as an argparse ``type=``."""
    from engine.quality import parse_render_scale

    try:
        return parse_render_scale(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _int_at_least(minimum: int) -> Callable[[str], int]:
    """An argparse ``type=`` for whole numbers >= ``minimum`` with a readable refusal."""

    def parse(text: str) -> int:
        if text.strip().lstrip("-").isdigit() and int(text) >= minimum:
            return int(text)
        raise argparse.ArgumentTypeError(f"expected an integer >= {minimum}, got {text!r}")

    return parse


positive_int = _int_at_least(1)
non_negative_int = _int_at_least(0)


def float_between(minimum: float, maximum: float) -> Callable[[str], float]:
    """An argparse ``type=`` for a number from ``minimum`` to ``maximum`` (inclusive)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if math.isfinite(value) and minimum <= value <= maximum:
            return value
        raise argparse.ArgumentTypeError(
            f"expected a number from {minimum:g} to {maximum:g}, got {text!r}"
        )

    return parse


def int_list(text: str) -> list[int]:
    """``"1000,10000"`` -> ``[1000, 10000]`` (each at least 1)."""
    try:
        return [positive_int(part.strip()) for part in text.split(",")]
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated positive integers, got {text!r}"
        ) from None


def _describe(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.filename is not None and exc.strerror:
        return f"{exc.filename}: {exc.strerror.lower()}"
    return str(exc) or type(exc).__name__


def run_cli(
    main: Callable[[Sequence[str] | None], int | None],
    name: str,
    argv: Sequence[str] | None = None,
) -> int:
    """Run ``main(argv)`` and turn expected failures into one stderr line and an exit code.

    Use as ``sys.exit(run_cli(main, "bench"))``; ``main`` returns an exit code or None (0).
    Unexpected exceptions (bugs) still show their traceback.
    """
    try:
        return main(argv) or 0
    except UsageError as exc:
        code, message = EXIT_USAGE, str(exc)
    except (EngineError, OSError, ValueError) as exc:
        code, message = EXIT_FAILURE, _describe(exc)
    except KeyboardInterrupt:
        code, message = EXIT_INTERRUPTED, "interrupted"
    one_line = " ".join(line.strip() for line in message.splitlines() if line.strip())
    print(f"{name}: error: {one_line}", file=sys.stderr)
    return code
