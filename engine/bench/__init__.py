"""Benchmarks: ``python -m engine.bench scene`` renders a fixed scene and reports frame stats;
``shadows`` and ``pass NAME`` measure what shadows, or one render pass, cost a frame by A/B
within one run; ``ticks`` times systems per tick against a naive per-entity esper loop.

All are deterministic (seeded) so numbers from two commits compare.

Your own system in the ``ticks`` table: register a function ``(count, repeats)`` returning
the median ms a tick (or ``(ms, naive_ms)`` with a naive version to compare against) with
:func:`engine.bench.ticks.register_tick_benchmark`, in a module of your own, and run
``python -m engine.bench ticks --module my_bench.py`` (a path or a module name; repeatable;
``--only-module`` leaves the engine's rows out; ``--counts 1000,10000 --repeats 3`` as for
the engine's)::

    import numpy as np
    from engine.bench.ticks import register_tick_benchmark, time_systems
    from engine.testing import make_world
    from my_game import Spinning, SpinSystem

    @register_tick_benchmark("spin", counts=(1_000, 10_000))
    def bench_spin(count, repeats):
        world = make_world()
        try:
            positions = np.random.default_rng(1).uniform(-50, 50, (count, 3))
            world.create_entities(count, [Spinning()] * count, positions=positions)
            return time_systems(world, [SpinSystem()], repeats)  # or (ms, naive_ms)
        finally:
            world.close()

What keeps a system fast at thousands of entities is what the engine's own do: no Python
per entity in the tick. Every Transform lives in ``world.transforms`` (a
:class:`engine.transform_store.TransformStore`): ``position`` (N, 3), ``rotation`` (N, 4,
xyzw) and ``scale`` (N, 3) are numpy views of its rows, ``rows_of(entities)`` maps entity
ids to rows once (keep it while the set is the same), ``alive`` masks the rows in use, and
writing those arrays in place (``store.position[rows] += velocity * dt``) is seen by the
TransformSystem like any change. Entities come in bulk from ``world.create_entities(count,
column, ..., positions=...)`` or ``engine.instances.place_instances``. A naive version (one
entity at a time in plain esper, as :class:`engine.bench.ticks.NaiveTransformWorld`) shows
what that buys; :func:`engine.bench.ticks.naive_repeats` says how many of its slow ticks
to afford.

One module per subcommand (:mod:`.scene`, :mod:`.shadows`, :mod:`.passes`, :mod:`.ticks`) and
:mod:`.core` for what they share. Nothing here loads GL: the command line imports a
subcommand's module only when it runs, so ``ticks`` works where no OpenGL does.
"""
