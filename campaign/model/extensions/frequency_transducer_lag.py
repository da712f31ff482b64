"""An extra first-order lag of the frequency signal into the governor."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from ..blocks import lag_gain, lag_step
from ..jit import compiled
from .base import Extension, lag_tf

GAIN = 0  # slot: the lag's update gain over one step


@compiled
def step(q, s, dt, f):
    """The frequency the governor sees; ``s`` is (the lag's output,)."""
    y = lag_step(s[0], f, q[GAIN])
    return (y,), y


@compiled
def active(q):
    """With a lag: without (a gain of 1), :func:`step` is the identity."""
    return q[GAIN] < 1.0


EXTENSION = Extension(
    key="frequency_transducer_lag_s",
    annotation=float,
    field=Field(0.0, ge=0, le=60,
                description="Extra first-order lag of the frequency signal into the governor [s]."),
    slots=("A_FL",),
    pack=lambda value, k: (lag_gain(k.dt_s, value),),
    point="governor_frequency",
    functions={"step": step, "active": active},
    initial_state=lambda packed, k: np.zeros(1),
    scalars=("frequency_pu",),
    neutral=0.0,
    on=0.5,
    settings=lambda v, plan: [("Frequency transducer, extra lag", f"{v:g}", "s")],
    diagram=lambda v, plan: f"1 / (1 + Tl·s)\nTl = {v:g} s",
    linear={"governor_frequency": lag_tf},
    describe="a first-order lag of the frequency measurement into the governor",
)
