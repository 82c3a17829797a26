"""App: a window or a headless context, the fixed-step loop, and one render per frame.

pyglet's clock and event loop own the scheduling in a window; headless, frames run back to
back and each advances the simulation by exactly one fixed step, so renders are reproducible.

On a CPU rasteriser the frame's pixels are drawn by the rasteriser's threads after the main
thread has queued the draws, and a pass that samples what an earlier one drew (the water's
refraction, the upscale) waits for it. So a frame is drawn in two parts: the shadow maps,
reflections and the opaque scene are queued, then the next frame is simulated and extracted
while the rasteriser draws them, and only then are the water, particles, upscale and GUI
queued and the frame shown. The two overlap instead of taking turns.
"""

from __future__ import annotations

import logging
import os
import time
from pathlib import Path

import numpy as np

from engine.extraction import default_extraction
from engine.input_events import InputQueue
from engine.picking import RaycastHit
from engine.quality import FrameQuality, QualitySettings, default_quality
from engine.reload import DevSettings, HotReload, ReloadReport
from engine.render.context import is_software_renderer
from engine.render.framebuffer import RenderTarget, read_pixels, save_png
from engine.render.pass_stages import PassWhich
from engine.render.passes.base import RenderPass
from engine.render.renderer import Renderer
from engine.resolution import DynamicResolution
from engine.resources import ActiveCamera, Clock, Environment, Input, Viewport
from engine.schedule import Which
from engine.screen import Point, screen_to_world, world_to_screen
from engine.simulation import DEFAULT_MAX_STEPS, DEFAULT_STEP, FixedStep, default_simulation
from engine.stats import FrameStats
from engine.systems.audio import AudioSystem
from engine.systems.base import ExtractionSystem, System
from engine.systems.reload_key import ReloadKey
from engine.world import World

AnySystem = System | ExtractionSystem
log = logging.getLogger("engine")


def display_available() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class App:
    """Owns the world, the systems, the GL context and the loop.

    A system that raises is reported once, with its traceback, and the game goes on without
    it (a game should not die of one bad script mid-play); with ``strict=True`` the
    exception propagates out of ``run``/``frame`` instead, as it does from
    ``engine.testing.tick``, so a script or test fails where the fault is.
    """

    def __init__(
        self,
        size: tuple[int, int] = (1280, 720),
        title: str = "Natura",
        headless: bool | None = None,
        step: float = DEFAULT_STEP,
        max_steps: int = DEFAULT_MAX_STEPS,
        vsync: bool = True,
        strict: bool = False,
    ) -> None:
        width, height = int(size[0]), int(size[1])
        if width <= 0 or height <= 0:
            raise ValueError(f"window size must be positive, got {width}x{height}")
        self.size = (width, height)
        self.strict = strict
        self.headless = (not display_available()) if headless is None else headless
        self.world = World()
        self.input = Input()
        self.events = InputQueue()  # the window's events (and engine.testing's), until a frame
        self.clock = Clock(dt=step)
        for resource in (self.input, self.clock, ActiveCamera(), Viewport(width, height)):
            self.world.set_resource(resource)
        self.world.set_resource(Environment())
        self.fixed = FixedStep(step, max_steps)
        self.scheduler = default_simulation()
        self.extraction = default_extraction()
        self.stats = FrameStats()
        self.frames_done = 0
        self._pending: tuple | None = None  # (queue, target) of the frame begun, not finished
        self._stopping = False  # stop() was called: run returns after this frame
        self._window = None
        self._target: RenderTarget
        self._open_context(title, vsync)
        audio = self.scheduler.get(AudioSystem)
        if not self.headless and audio is not None:
            audio.use_device()
        self.renderer = Renderer(self.ctx)
        self.renderer.strict = strict
        self.software = is_software_renderer(self.ctx)
        self.resolution = DynamicResolution()
        self.hot_reload = HotReload(self.world, self.renderer.shaders)
        self.extraction.add(ReloadKey(self.hot_reload))

    def _open_context(self, title: str, vsync: bool) -> None:
        if not self.headless:
            try:
                self._open_window(title, vsync)
                return
            except Exception as exc:  # no display, no GLX visual, an old driver...
                self._close_window()
                log.warning(
                    "cannot open a window (%s: %s); running headless instead",
                    type(exc).__name__,
                    exc,
                )
                self.headless = True
        from engine.render.context import create_headless_context

        self.ctx = create_headless_context()
        self._target = RenderTarget(self.ctx, self.size)

    def _close_window(self) -> None:
        window, self._window = self._window, None
        if window is not None:
            try:
                window.close()
            except Exception:  # half-open: whatever it made is gone with it
                log.debug("closing a window that failed to open", exc_info=True)

    def _open_window(self, title: str, vsync: bool) -> None:
        import pyglet

        from engine.render.context import attach_to_window
        from engine.window_input import connect

        config = pyglet.gl.Config(
            double_buffer=True, depth_size=24, major_version=3, minor_version=3
        )
        self._window = pyglet.window.Window(
            *self.size, caption=title, resizable=True, vsync=vsync, config=config
        )
        self.ctx = attach_to_window()
        self._target = RenderTarget(self.ctx, self._window.get_framebuffer_size())
        connect(self._window, self.events)
        self._window.on_draw = lambda: None
        self._window.on_resize = self._on_resize

    def _on_resize(self, width: int, height: int) -> None:
        """Follow the window: the viewport resource and an off-screen target of its size."""
        viewport = self.world.resource(Viewport)
        fb_w, fb_h = self._window.get_framebuffer_size() if self._window else (width, height)
        viewport.width, viewport.height = max(fb_w, 1), max(fb_h, 1)
        size = (viewport.width, viewport.height)
        if self._target.size != size:
            self.complete_frame()  # into the target it began in, before that goes
            self._target.release()
            self._target = RenderTarget(self.ctx, size)
        self.ctx.viewport = (0, 0, *size)

    def resize(self, width: int, height: int) -> None:
        """Render at ``width`` x ``height`` from the next frame: the viewport and a new
        off-screen target (the old one released). A window follows the size of its own
        framebuffer instead, as it does when the player resizes it."""
        if width <= 0 or height <= 0:
            raise ValueError(f"size must be positive, got {width}x{height}")
        self._on_resize(width, height)
        self.size = self._target.size

    # building the game

    def add_system(self, system: AnySystem) -> AnySystem:
        """Add a system in its stage's place: a System runs every fixed step, an
        ExtractionSystem once per rendered frame."""
        return self._schedule_for(system).add(system)

    def get_system(self, which: Which) -> AnySystem | None:
        """The system of that type or name (simulation or frame), or None."""
        return self.scheduler.get(which) or self.extraction.get(which)

    def remove_system(self, which: Which) -> AnySystem:
        """Take a system out (e.g. ``app.remove_system(ShadowSystem)``: no shadows)."""
        found = self.get_system(which)
        if found is None:
            return self.scheduler.remove(which)  # a KeyError naming what was missing
        return self._schedule_for(found).remove(found)

    def replace_system(self, system: AnySystem, which: Which | None = None) -> AnySystem:
        """Put ``system`` in the place of the one matching ``which`` (by default, the one of
        its own type)."""
        return self._schedule_for(system).replace(system, which)

    def add_pass(
        self, render_pass: RenderPass, stage: str, before: PassWhich | None = None
    ) -> RenderPass:
        """Draw ``render_pass`` every frame from the next one, at the end of ``stage``
        (``"pre"``, ``"scene"``, ``"surface"``, ``"transparent"``, ``"post"``, ``"overlay"``)
        or just before the pass matching ``before`` in it. A ValueError names an unknown
        stage or a pass name already taken; a TypeError, what is not a RenderPass."""
        return self.renderer.add_pass(render_pass, stage, before)

    def get_pass(self, which: PassWhich) -> RenderPass | None:
        """The render pass of that type or name (e.g. ``"shadow"``), or None."""
        return self.renderer.passes.get(which)

    def remove_pass(self, which: PassWhich) -> RenderPass:
        """Stop drawing a pass (its GPU objects are released); a KeyError if there is none."""
        return self.renderer.remove_pass(which)

    def replace_pass(self, render_pass: RenderPass, which: PassWhich | None = None) -> RenderPass:
        """Draw ``render_pass`` in the place of the one matching ``which`` (by default, the
        one of its name); a KeyError if there is none."""
        return self.renderer.replace_pass(render_pass, which)

    def _schedule_for(self, system: AnySystem):
        return self.extraction if isinstance(system, ExtractionSystem) else self.scheduler

    def set_camera(self, entity: int) -> None:
        """Draw the frame from ``entity``'s Camera (it needs a Transform and a Camera)."""
        self.world.resource(ActiveCamera).entity = entity

    def pick(self, x: float, y: float, max_distance: float | None = None) -> RaycastHit | None:
        """The entity or ground under screen pixel (``x``, ``y``) (x from the left, y down
        from the top, as ``Input.mouse_x`` and ``mouse_y`` give them and the GUI counts),
        seen from the active camera: a RaycastHit (``entity`` None for the ground), or None
        over the sky. See :func:`engine.picking.pick`."""
        from engine.picking import pick

        return pick(self.world, x, y, max_distance)

    def world_to_screen(self, point: Point) -> np.ndarray:
        """Where world ``point`` (3,) or points (N, 3) show on the output, through the active
        camera: screen pixels (x, y) as :meth:`pick` takes them, NaN behind the camera (a
        label over a head, a marker at the edge). See :func:`engine.screen.world_to_screen`."""
        return world_to_screen(self.world, point)

    def screen_to_world(self, x: float, y: float, distance: float) -> np.ndarray:
        """The world point ``distance`` from the active camera's eye under screen pixel
        (``x``, ``y``): the inverse of :meth:`world_to_screen`; :meth:`pick` finds what is
        there instead."""
        return screen_to_world(self.world, x, y, distance)

    # the loop

    @property
    def window(self):
        return self._window

    def frame(self, frame_dt: float) -> None:
        """Simulate whole fixed steps for ``frame_dt`` seconds, then render once: finish the
        last frame (see :meth:`complete_frame`) and queue this one's opaque scene, whose
        rest the next call (or ``run``, ``screenshot``, ``complete_frame``) draws."""
        start, cpu_start = time.perf_counter(), time.thread_time()
        catch = not self.strict
        steps = self.fixed.advance(frame_dt)
        if steps:  # a frame with no step leaves the events to the next: each is seen once
            self.events.apply(self.input)
            self.extraction.run_input(self.world, self.stats, catch=catch)
        for _ in range(steps):
            self.scheduler.step(self.world, self.fixed.step, self.stats, catch=catch)
        self._poll_files()
        queue = self.extraction.run(self.world, self.stats, catch=catch)
        self.complete_frame()
        self._begin_draw(queue, self._target.fbo)
        self.clock.frame += 1
        self.frames_done += 1
        frame_ms = (time.perf_counter() - start) * 1000
        self.stats.cpu_ms.append((time.thread_time() - cpu_start) * 1000)
        self.stats.frame_ms.append(frame_ms)
        self.resolution.observe(frame_ms, self._frame_quality(), self.software)

    def reload(self) -> ReloadReport:
        """Load again now every shader, texture, model and font file changed since the game
        read it (:mod:`engine.reload`): what failed keeps its last good version and is
        logged and shown on screen until mended. F5 does this with ``DevSettings``."""
        return self.hot_reload.reload()

    def _poll_files(self) -> None:
        """With ``DevSettings(hot_reload=True)``: its key (seen by ReloadKey) reloads now,
        and changed files are picked up within ``poll_interval`` seconds; before the frame
        is extracted, so it draws what was reloaded."""
        dev = self.world.try_resource(DevSettings)
        requested, self.hot_reload.requested = self.hot_reload.requested, False
        if dev is None or not dev.hot_reload:
            return
        if requested:
            self.reload()
        else:
            self.hot_reload.poll(time.monotonic(), dev.poll_interval)

    @property
    def quality(self) -> QualitySettings:
        """The world's QualitySettings (made with the defaults if it has none)."""
        settings = self.world.try_resource(QualitySettings)
        if settings is None:
            settings = default_quality()
            self.world.set_resource(settings)
        return settings

    @property
    def render_scale(self) -> float:
        """The scale the next frame's 3D stages draw at (``QualitySettings.render_scale``,
        or what ``auto`` chose)."""
        return self.resolution.scale(self._frame_quality(), self.software)

    def _frame_quality(self) -> QualitySettings:
        """The world's settings if they hold (a field written after they were made is not
        checked then), else the defaults for this frame, with the fault reported once
        (``strict``: raised), so a bad knob never stops a frame mid-way."""
        settings = self.quality
        try:
            settings.validate()
        except ValueError as exc:
            if self.strict:
                raise
            message = f"QualitySettings: {exc}"
            if message not in self.stats.errors:
                log.error("%s; frames are drawn with the defaults until it is mended", message)
                self.stats.errors.append(message)
            return default_quality()
        return settings

    def complete_frame(self) -> None:
        """Draw the rest of the frame begun last (water, particles, upscale, GUI) and, in a
        window, show it. ``frame`` does this once the next frame is extracted; ``run``,
        ``screenshot`` and a resize do it so what they leave or read is whole."""
        pending, self._pending = self._pending, None
        if pending is None:
            return
        queue, target = pending
        draw = self.renderer.draw_rest(queue, target)
        self.stats.draw_calls, self.stats.triangles = draw.draw_calls, draw.triangles
        self.stats.vertices = draw.vertices
        self.stats.culled_batches = queue.culled_batches
        self.stats.grass_blades = queue.grass.blades if queue.grass is not None else 0
        self.stats.errors.extend(draw.errors)  # a failing pass's first error, as a system's
        for name, ms in draw.passes_ms.items():
            self.stats.passes_ms[name].append(ms)
        if self._window is not None:
            self._present()
        else:
            # As showing it in a window does, wait until the frame is drawn: no more than a
            # frame is ever in the GL queue, and a frame's time is its own, not a share of a
            # backlog the rasteriser is still working through.
            self.ctx.finish()

    def _present(self) -> None:
        """Copy the last frame's colour to the window and show it. Rendering off-screen in a
        window too keeps one path for both modes: passes can read the target's depth (water
        refraction), and a screenshot is the frame the player saw."""
        screen = self.ctx.screen
        screen.use()
        self.ctx.copy_framebuffer(screen, self._target.color_only)
        self._window.flip()

    def _render(self, target) -> None:
        self._begin_draw(self.extraction.run(self.world, self.stats, catch=not self.strict), target)
        self.complete_frame()

    def _begin_draw(self, queue, target) -> None:
        scale = self.render_scale
        self.stats.render_scale.append(scale)
        self.renderer.draw_opaque(queue, target, FrameQuality.of(self._frame_quality(), scale))
        self._pending = (queue, target)

    def run(self, frames: int | None = None) -> FrameStats:
        """Run until the window closes, or for ``frames`` frames (always, headless)."""
        if frames is not None and frames < 0:
            raise ValueError("frames must be >= 0")
        try:
            if self._window is not None:
                return self._run_window(frames)
            for _ in range(1 if frames is None else frames):
                self.frame(self.fixed.step)
                if self._stopping:
                    break
            self.complete_frame()
            return self.stats
        finally:
            self._stopping = False

    def stop(self) -> None:
        """End ``run`` once the frame in progress is drawn (a Quit button's ``on_click``, a
        script that is done); the App stays open, so ``screenshot`` and ``run`` still work,
        until ``close``."""
        self._stopping = True

    def _run_window(self, frames: int | None) -> FrameStats:
        import pyglet

        if frames == 0:
            return self.stats
        self.fixed.accumulator = self.fixed.step
        last = [time.perf_counter()]
        window = self._window

        def tick(_dt: float) -> None:
            now = time.perf_counter()
            window.switch_to()
            self.frame(now - last[0])
            last[0] = now
            if self._stopping or (frames is not None and self.frames_done >= frames):
                self.complete_frame()  # the last frame, which no later one will show
                pyglet.app.exit()

        # The App draws and shows frames itself (frame, _present), as often as it can:
        # pyglet's own redraw would flip the window again after each.
        pyglet.clock.schedule(tick)
        try:
            pyglet.app.run(None)
        finally:
            pyglet.clock.unschedule(tick)
        return self.stats

    def screenshot(self, path: str | Path) -> Path:
        """Save the last frame as a PNG (rendering one first if none was drawn yet), written
        atomically: a temporary file renamed into place, never a half-written PNG."""
        path = Path(path)
        self.complete_frame()
        if self.frames_done == 0:
            self._render(self._target.fbo)
        save_png(read_pixels(self._target.fbo), str(path))
        return path

    def close(self) -> None:
        self._pending = None  # a begun frame no one will see
        audio = self.scheduler.get(AudioSystem)
        if audio is not None:
            audio.close()
        self.renderer.release()
        self._target.release()
        if self._window is not None:
            self._window.close()
            self._window = None
        self.ctx.release()
        self.world.close()
