"""Benchmarks: ``python -m engine.bench scene`` renders a fixed scene and reports frame stats;
``shadows`` and ``pass NAME`` measure what shadows, or one render pass, cost a frame by A/B
within one run; ``ticks`` times systems per tick against a naive per-entity esper loop.

All are deterministic (seeded) so numbers from two commits compare. A system joins the ticks
table by registering a function ``(count, repeats) -> (ms, naive_ms)`` with
:func:`engine.bench.ticks.register_tick_benchmark` (in a module listed in
:data:`engine.bench.ticks.ENGINE_TICK_MODULES`); :func:`engine.bench.ticks.naive_repeats`
says how many naive ticks to afford.

One module per subcommand (:mod:`.scene`, :mod:`.shadows`, :mod:`.passes`, :mod:`.ticks`) and
:mod:`.core` for what they share. Nothing here loads GL: the command line imports a
subcommand's module only when it runs, so ``ticks`` works where no OpenGL does.
"""
