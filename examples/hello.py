"""A whole scene in a short script: a ground, ten spinning crates, a sun, a lamp, a camera."""

import sys
from dataclasses import dataclass

import engine as ng
from engine.assets.shapes import box, plane


@dataclass(slots=True)
class Spinning:  # a component is plain data...
    degrees_per_second: float = 45.0


class Spin(ng.System):  # ...and a system does one thing to every entity that has it
    def update(self, world, dt):
        time = world.resource(ng.Clock).time
        for _, (t, spin) in world.get_components(ng.Transform, Spinning):
            t.rotation = ng.rotation(yaw=time * spin.degrees_per_second)


app = ng.App(size=(960, 540), headless="--headless" in sys.argv or None)
world = app.world
grass = ng.Material(base_color=(0.3, 0.55, 0.25, 1))
wood = ng.Material(base_color=(0.7, 0.4, 0.2, 1), reflectivity=0.4)
world.create_entity(ng.Transform(), ng.MeshRenderer(ng.Model.single(plane(40, 40), grass)))
crate = ng.Model.single(box(1, 1, 1), wood)
for i in range(10):
    world.create_entity(
        ng.Transform(position=(i * 2 - 9, 0.5, -5)), ng.MeshRenderer(crate), Spinning()
    )
world.create_entity(ng.DirectionalLight(direction=(-0.4, -1, -0.3)))
world.create_entity(ng.Transform(position=(0, 1.5, -3)), ng.PointLight(color=(1, 0.6, 0.3)))
camera = world.create_entity(ng.Transform(position=(0, 3, 6)), ng.Camera(), ng.FreeFlyController())
app.set_camera(camera)
app.add_system(Spin())
app.run(frames=None if app.window else 30)
app.screenshot("hello.png")
