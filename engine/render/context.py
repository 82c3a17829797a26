"""OpenGL contexts: a standalone EGL one for headless work, or the current window's."""

from __future__ import annotations

import ctypes
from collections.abc import Callable

import moderngl

from engine.errors import ContextError
from engine.render.gl_objects import GlObjects

REQUIRED_GL = 330


def create_headless_context() -> moderngl.Context:
    """An EGL context with no display (Mesa llvmpipe on CPU-only machines), its GL objects
    counted from the start (engine.render.gl_objects)."""
    try:
        ctx = moderngl.create_standalone_context(backend="egl", require=REQUIRED_GL)
    except Exception as exc:  # moderngl/glcontext raise several types for a missing EGL
        raise ContextError(
            f"cannot create a headless OpenGL {REQUIRED_GL // 100}.{REQUIRED_GL % 100 // 10} "
            f"context through EGL ({exc}); install Mesa's EGL and GL drivers (on Debian and "
            f"Ubuntu: apt install libegl1 libegl-mesa0 libgl1-mesa-dri)"
        ) from None
    GlObjects.of(ctx)
    return ctx


def attach_to_window() -> moderngl.Context:
    """Wrap the OpenGL context that the current pyglet window made current, its GL objects
    counted from the start."""
    try:
        ctx = moderngl.create_context(require=REQUIRED_GL)
    except Exception as exc:
        raise ContextError(f"the window's OpenGL context is unusable: {exc}") from None
    GlObjects.of(ctx)
    return ctx


def check_gl_error(ctx: moderngl.Context, where: str) -> None:
    """Raise if the driver recorded an error; used by tests and the profiling mode."""
    error = ctx.error
    if error != "GL_NO_ERROR":
        raise ContextError(f"OpenGL error {error} {where}")


_SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast")


def is_software_renderer(ctx: moderngl.Context) -> bool:
    """True on a CPU rasteriser (Mesa llvmpipe), where fill rate decides the defaults."""
    renderer = str(ctx.info.get("GL_RENDERER", "")).lower()
    return any(name in renderer for name in _SOFTWARE_RENDERERS)


# Where glFlush lives, by platform: moderngl offers only finish(), which also waits.
_GL_LIBRARIES = ("libGL.so.1", "libGL.so", "libOpenGL.so.0", "opengl32")


def flusher(ctx: moderngl.Context) -> Callable[[], None]:
    """A function that hands what the main thread has queued so far to the rasteriser
    without waiting for it (glFlush), on a CPU rasteriser; elsewhere, or where no GL library
    can be found, one that does nothing.

    llvmpipe rasterises a target's draws only once they are flushed, which otherwise
    happens when the next pass binds another target: flushing after each pass of the main
    view lets its threads draw the entities while the main thread queues the terrain.
    """
    if not is_software_renderer(ctx):
        return _nothing
    for name in _GL_LIBRARIES:
        try:
            return ctypes.CDLL(name).glFlush
        except (OSError, AttributeError):
            continue
    return _nothing


def _nothing() -> None:
    return None
