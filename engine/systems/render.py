"""Deprecated home of the batches system, kept for one release: ``RenderSystem`` is now
:class:`engine.systems.batches.BatchSystem` (it fills the batches section; the passes render)."""

from engine.deprecation import moved

__getattr__ = moved(__name__, {"RenderSystem": "engine.systems.batches:BatchSystem"})
