"""The frame's queue: plain data the extraction systems write and the render passes read.

Neither side owns it: systems import it to fill it, ``engine.render`` imports it to draw it,
and neither imports the other. No GL here, so a test can build and inspect a frame's queue
with no context.
"""
