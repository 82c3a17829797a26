"""Uniform writes skip what a program holds: checked on a stand-in program, no GL."""

import numpy as np


def test_set_uniform_skips_repeats_of_plain_values():
    from engine.render.passes.common import set_uniform

    class Member:
        def __init__(self):
            self.values = []

        @property
        def value(self):
            return self.values[-1]

        @value.setter
        def value(self, value):
            self.values.append(value)

    class Program:
        extra = None

        def __init__(self):
            self.member = Member()

        def get(self, name, default):
            return self.member if name == "u_x" else default

    program = Program()
    for value in (1.0, 1.0, (1.0, 2.0), (1.0, 2.0), 2, np.float32(2.0)):
        set_uniform(program, "u_x", value)
    # numpy scalars are not compared (an array would not compare to one truth value).
    assert program.member.values == [1.0, (1.0, 2.0), 2, np.float32(2.0)]
    set_uniform(program, "u_x", np.float32(2.0))  # so they are always written
    assert len(program.member.values) == 5
    set_uniform(program, "u_missing", 3.0)  # absent: nothing to write
