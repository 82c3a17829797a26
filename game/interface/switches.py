"""What the interface's buttons switch: shadows, water reflections, particles, the hour.

- Shadows: the ``ShadowSettings`` resource's ``enabled`` (made when the world has none).
- Reflections: the ``QualitySettings`` resource's ``water_reflections`` (made when the world
  has none): off, the WaterSystem asks for no mirrored view and the water is shaded without
  a reflection (``WaterSettings.enabled`` would take the whole lake away). A world with no
  water has nothing to reflect, and the button is disabled.
- Particles: off takes every ``Emitter`` component off its entity and keeps it aside, so
  neither the ParticleSystem nor the ParticleRenderSystem sees it (nothing simulated,
  nothing drawn); on puts them back with no particles alive, to grow again. Emitters that
  come with a regenerated world are taken off too while particles are off
  (:meth:`Switches.reapply`).
- The hour: ``set_time`` one hour on or back, applied at once.
- The weather: the next of clear, cloudy, rain and snow, eased in (as the R key).
"""

from __future__ import annotations

from engine.components.particles import Emitter
from engine.components.water import WaterSurface
from engine.quality import QualitySettings
from engine.resources import TimeOfDay
from engine.systems.daynight import set_time
from engine.systems.shadow import ShadowSettings
from engine.weather import Weather
from game.controls import next_weather


class Switches:
    """The interface's switches for one app (an App, or anything with a ``world``)."""

    def __init__(self, app) -> None:
        self.app = app
        self.particles = True
        self.stashed: dict[int, Emitter] = {}

    @property
    def world(self):
        return self.app.world

    # shadows

    @property
    def shadows(self) -> bool:
        settings = self.world.try_resource(ShadowSettings)
        return True if settings is None else bool(settings.enabled)

    def _settings(self, kind: type):
        """The world's resource of ``kind``, made with its defaults when it has none."""
        settings = self.world.try_resource(kind)
        if settings is None:
            settings = kind()
            self.world.set_resource(settings)
        return settings

    def toggle_shadows(self) -> bool:
        settings = self._settings(ShadowSettings)
        settings.enabled = not settings.enabled
        return settings.enabled

    # reflections

    @property
    def can_reflect(self) -> bool:
        return bool(self.world.get_component(WaterSurface))

    @property
    def reflections(self) -> bool:
        settings = self.world.try_resource(QualitySettings)
        return self.can_reflect and (settings is None or settings.water_reflections)

    def toggle_reflections(self) -> bool:
        if not self.can_reflect:
            return False
        settings = self._settings(QualitySettings)
        settings.water_reflections = not settings.water_reflections
        return settings.water_reflections

    # particles

    def toggle_particles(self) -> bool:
        self.particles = not self.particles
        if self.particles:
            world = self.world
            for entity, emitter in self.stashed.items():
                if world.entity_exists(entity) and not world.has_component(entity, Emitter):
                    emitter.state.clear()
                    world.add_component(entity, emitter)
            self.stashed.clear()
        else:
            self.reapply()
        return self.particles

    def reapply(self) -> None:
        """Take off the emitters in the world while particles are off (after a
        regeneration: the emitters kept aside from the old world are dropped)."""
        world = self.world
        self.stashed = {e: em for e, em in self.stashed.items() if world.entity_exists(e)}
        if self.particles:
            return
        for entity, emitter in list(world.get_component(Emitter)):
            world.remove_component(entity, Emitter)
            self.stashed[entity] = emitter

    # the hour

    @property
    def hours(self) -> float | None:
        time = self.world.try_resource(TimeOfDay)
        return None if time is None else float(time.hours)

    def step_hours(self, hours: float) -> float:
        """Move the time of day ``hours`` on (back when negative), at once."""
        set_time(self.world, (self.hours or 0.0) + hours)
        return self.hours or 0.0

    # the weather

    @property
    def weather(self) -> str:
        """The weather the world is in or heading to ("clear" without a Weather)."""
        weather = self.world.try_resource(Weather)
        return "clear" if weather is None else weather.state

    def next_weather(self) -> str:
        return next_weather(self.world)
