"""A ledger of the GL objects a context made and has not released, counted by kind.

moderngl offers no live count: ``ctx.objects`` lists only what its ``context_gc`` mode
collected, and under the default mode (``gc_mode`` None) a wrapper dropped without
``release()`` frees nothing on the GPU. So the ledger wraps the context's factory methods
and keeps every object they return until it is released, which is what a soak run and a
test need to see that GPU memory stays flat.

The ledger holds its objects strongly, not through weak references: under the default mode
an object whose wrapper was dropped unreleased is still alive on the GPU, and a weak set
would forget exactly the leaked objects it exists to count.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import moderngl

# Factory methods of moderngl.Context and the kind each object is counted under. Those that
# call another factory (vertex_array, simple_framebuffer) are wrapped too: an object is kept
# once, by identity.
FACTORIES = {
    "buffer": "buffer",
    "texture": "texture",
    "texture_array": "texture",
    "texture3d": "texture",
    "texture_cube": "texture",
    "depth_texture": "texture",
    "depth_texture_cube": "texture",
    "renderbuffer": "renderbuffer",
    "depth_renderbuffer": "renderbuffer",
    "framebuffer": "framebuffer",
    "simple_framebuffer": "framebuffer",
    "vertex_array": "vertex_array",
    "simple_vertex_array": "vertex_array",
    "program": "program",
    "compute_shader": "program",
    "sampler": "sampler",
    "query": "query",  # moderngl gives queries no release: they live as long as the context
    "scope": "scope",
}
_MIN_PRUNE = 256


def is_released(obj: Any) -> bool:
    """Whether a moderngl object was released (its ``mglo`` replaced by an invalid one)."""
    return type(obj.mglo).__name__ == "InvalidObject"


class GlObjects:
    """What one context made and still holds; install it with :meth:`of` before anything
    is made, or what came earlier goes uncounted."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self._live: dict[int, tuple[str, Any]] = {}
        self._prune_at = _MIN_PRUNE
        for name, kind in FACTORIES.items():
            original = getattr(ctx, name, None)
            if original is not None:
                setattr(ctx, name, self._tracking(original, kind))

    @classmethod
    def of(cls, ctx: moderngl.Context) -> GlObjects:
        """The ledger of ``ctx``, installed on first call (kept on the context itself, so
        every Renderer sharing a context shares its count)."""
        ledger = ctx.__dict__.get("_gl_objects")
        if ledger is None:
            ledger = ctx.__dict__["_gl_objects"] = cls(ctx)
        return ledger

    def _tracking(self, factory, kind: str):
        def make(*args, **kwargs):
            obj = factory(*args, **kwargs)
            self._live[id(obj)] = (kind, obj)
            if len(self._live) > self._prune_at:
                self._prune()
            return obj

        make.__doc__ = factory.__doc__
        return make

    def _prune(self) -> None:
        """Forget released objects; amortised, so a run that makes and releases one object
        a frame keeps the ledger as small as what is alive."""
        self._live = {k: v for k, v in self._live.items() if not is_released(v[1])}
        self._prune_at = max(_MIN_PRUNE, 2 * len(self._live))

    def counts(self) -> dict[str, int]:
        """Live objects per kind (kinds with none left out), sorted by kind."""
        self._prune()
        return dict(sorted(Counter(kind for kind, _ in self._live.values()).items()))

    @property
    def total(self) -> int:
        return sum(self.counts().values())

    def live(self, kind: str | None = None) -> list[Any]:
        """The live objects (of ``kind``), oldest first: what a test inspects after a leak."""
        self._prune()
        return [obj for k, obj in self._live.values() if kind is None or k == kind]
