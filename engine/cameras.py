"""Which camera the frame is drawn from: one question the view system and picking both ask,
answered here so that neither reaches into the other (picking is no system)."""

from __future__ import annotations

from engine.components.camera import Camera
from engine.components.transform import Transform
from engine.resources import ActiveCamera
from engine.world import World


def active_camera(world: World) -> tuple[int | None, str | None]:
    """The entity the frame is drawn from: the ActiveCamera's when it has a Transform and a
    Camera, else the first entity that has both, else None; and what is wrong, if anything
    (None when the ActiveCamera names a camera, or names none and there is only one)."""
    active = world.try_resource(ActiveCamera)
    entity = active.entity if active else None
    if entity is not None:
        if (
            world.entity_exists(entity)
            and world.has_component(entity, Transform)
            and world.has_component(entity, Camera)
        ):
            return entity, None
        problem = f"the active camera, entity {entity}, has no Transform and Camera (deleted?)"
    else:
        problem = "no camera is active (app.set_camera(entity) was not called)"
    found = world.get_components(Transform, Camera)
    if len(found) == 1 and entity is None:
        return found[0][0], None  # the only camera: nothing to choose between
    if found:
        return found[0][0], f"{problem}; drawing from entity {found[0][0]}, the first camera"
    return None, (
        f"{problem} and no entity has a Transform and a Camera: the frame shows only fog. "
        "Create one, e.g. cam = world.create_entity(Transform(position=(0, 2, 8)), Camera()), "
        "then app.set_camera(cam)"
    )
