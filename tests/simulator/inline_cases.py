"""Functions for the inliner's tests (campaign.simulator.inline), marked inline by hand so that
the simulator's loop does not register them."""

import numpy as np

SCALE = 3


def _mark(f):
    f._campaign_inline = True
    return f


@_mark
def running_sum(values, x):
    """A loop, locals named like the caller's, a module constant and numpy."""
    i = 0
    total = 0.0
    for i in range(values.shape[0]):
        total += values[i] * x
    return total * SCALE + np.sqrt(float(i))


@_mark
def clamp_in_place(s, lo):
    """A parameter assigned in the body, an array changed in place, no return."""
    lo = lo * 2.0
    for k in range(s.shape[0]):
        if s[k] < lo:
            s[k] = lo


@_mark
def pair(a, b):
    """Two results."""
    c = a + b
    return c, a * b


@_mark
def outer(s, lo):
    clamp_in_place(s, lo)
    return s[0]


@_mark
def early(x):
    if x > 0:
        return x
    return -x


@_mark
def keyword(x, *, y):
    return x + y
