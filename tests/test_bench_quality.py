"""``engine.bench quality``: every knob measured against the defaults in one App, and the
App's settings as they were afterwards."""

from __future__ import annotations

import math

from engine.bench.quality import knobs, quality_rows, run_quality
from tests.conftest import require_gl


def test_every_knob_is_measured_and_the_settings_are_put_back(monkeypatch):
    require_gl()
    seen = []
    import engine.bench.quality as quality

    real = quality._measure

    def measure(app, knob, defaults, blocks):
        row = real(app, knob, defaults, blocks)
        for kind, reference in defaults.items():
            assert app.world.resource(kind) is reference  # each variant undone
        seen.append(knob.name)
        return row

    monkeypatch.setattr(quality, "_measure", measure)
    result = run_quality((64, 48), blocks=1, reference_scale=0.5)
    names = [k.name for k in knobs(0.5)]
    assert seen == names and [row[0] for row in quality_rows(result)] == names
    assert "upscale bilinear" in names and "render_scale 0.5" not in names
    assert "upscale bilinear" not in [k.name for k in knobs(1.0)]
    for row in result["knobs"]:
        assert all(math.isfinite(v) and v > 0 for v in row["frame_ms"].values())
