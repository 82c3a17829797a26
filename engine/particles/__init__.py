"""Particles in numpy: emitters' live particles as arrays, values over life, presets."""
