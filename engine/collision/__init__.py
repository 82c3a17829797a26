"""Colliders for moving characters: world shapes, a numpy grid broad phase, push-out, and
the trigger events a step reports.

The CharacterSystem (:mod:`engine.systems.character`) uses :class:`StaticColliders` to move
CharacterControllers through the Colliders of everything else; :class:`TriggerEvents` is the
resource it fills; ``world.raycast`` hits the same shapes (:mod:`engine.picking.colliders`).
"""

from engine.collision.events import TriggerEvents
from engine.collision.statics import StaticColliders

__all__ = ["StaticColliders", "TriggerEvents"]
