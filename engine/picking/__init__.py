"""Raycasts against the terrain and the entities, and picking what is under a pixel.

``world.raycast(origin, direction, max_distance=...)`` and ``app.pick(x, y)`` are the usual
doors in; see :mod:`engine.picking.rays`.
"""

from engine.picking.rays import RaycastHit, pick, raycast, screen_ray

__all__ = ["RaycastHit", "pick", "raycast", "screen_ray"]
