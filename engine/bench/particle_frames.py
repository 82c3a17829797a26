"""``particles``: what N visible particles cost a frame, from frames alternately with the
emitters in the world (stepped, extracted and drawn) and without them, in one App over
the bench scene. The emitters keep their particles while out, so each frame with them
has the full count."""

from __future__ import annotations

from collections.abc import Callable

from engine.app import App
from engine.bench.core import ab_summary, alternating_frames
from engine.bench.scene import scene_app
from engine.components import Emitter, Transform
from engine.particles.curves import Curve

PARTICLE_WARMUP_SECONDS = 3.0  # longer than a particle lives: the count is steady
EMITTERS = 10
LIFETIME = (1.5, 2.5)


def bench_emitters(count: int) -> list[Emitter]:
    """Emitters that keep ``count`` particles alive between them: half glowing (additive),
    half smoke-like (alpha blended, sorted), 1-2 m across, rising in front of the camera."""
    each = max(count // EMITTERS, 1)
    rate = each / (sum(LIFETIME) / 2.0)
    fade = Curve.keys((0.0, (1.0, 1.0, 1.0, 0.0)), (0.2, (1.0, 1.0, 1.0, 0.6)), (1.0, (1, 1, 1, 0)))
    return [
        Emitter(
            rate=rate,
            lifetime=LIFETIME,
            speed=(0.5, 1.5),
            cone=35.0,
            volume="sphere",
            extent=(1.0, 0.0, 0.0),
            gravity=-0.05,
            drag=0.4,
            size=(0.2, 0.5),
            color_over_life=fade,
            blend="additive" if i % 2 else "alpha",
            lit=i % 2 == 0,
            max_particles=each * 2,
            seed=i,
        )
        for i in range(EMITTERS)
    ]


def run_particle_cost(
    size: tuple[int, int], count: int, pairs: int, build: Callable[[App], object] | None = None
) -> dict:
    app = scene_app(size, build, moving=False)
    try:
        emitters = bench_emitters(count)
        entities = [
            app.world.create_entity(Transform(position=(-9.0 + 2.0 * i, 2.0, 14.0)), emitter)
            for i, emitter in enumerate(emitters)
        ]
        app.run(int(PARTICLE_WARMUP_SECONDS / app.clock.dt))
        live = sum(e.count for e in emitters)

        def switch(present: bool) -> None:
            for entity, emitter in zip(entities, emitters, strict=True):
                if present and not app.world.has_component(entity, Emitter):
                    app.world.add_component(entity, emitter)
                elif not present and app.world.has_component(entity, Emitter):
                    app.world.remove_component(entity, Emitter)

        times = alternating_frames(app, pairs, switch)
    finally:
        app.close()
    return {
        "particles": live,
        "emitters": EMITTERS,
        "size": list(size),
        "pairs": pairs,
        **ab_summary(times, "with", "without"),
    }


def particle_rows(result: dict) -> list[tuple[str, str]]:
    ms, n = result["frame_ms"], result["particles"]
    return [
        (f"frame_ms median, {n} particles", f"{ms['with']:.2f}"),
        ("frame_ms median, none", f"{ms['without']:.2f}"),
        ("ratio with / without", f"{result['ratio']:.3f}"),
        ("cost_ms (median of pair differences)", f"{result['paired_cost_ms']:+.2f}"),
    ]
