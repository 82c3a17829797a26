"""Many lights' flickers worked out together equal each worked out alone."""

import numpy as np

from engine.particles.flicker import flicker_signal


def test_broadcast_seeds_and_speeds_match_one_light_at_a_time():
    times = np.linspace(0.0, 40.0, 9)
    seeds = np.arange(9) % 4
    speeds = np.linspace(0.5, 2.0, 9)
    together = flicker_signal(times, seeds, speeds)
    triples = zip(times, seeds, speeds, strict=True)
    alone = [float(flicker_signal(t, int(s), float(v))) for t, s, v in triples]
    assert together.shape == (9,)
    assert np.array_equal(together, np.array(alone))
