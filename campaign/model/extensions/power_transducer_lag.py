"""An extra first-order lag of the recorded and fed-back electric power."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from ..blocks import lag_gain, lag_step
from ..jit import compiled
from .base import Extension, lag_tf

GAIN = 0  # slot: the lag's update gain over one step


@compiled
def step(q, s, dt, pe):
    """The measured power; ``s`` is (the lag's output,)."""
    y = lag_step(s[0], pe, q[GAIN])
    return (y,), y


@compiled
def active(q):
    """With a lag: without (a gain of 1), :func:`step` is the identity."""
    return q[GAIN] < 1.0


EXTENSION = Extension(
    key="power_transducer_lag_s",
    annotation=float,
    field=Field(0.0, ge=0, le=60,
                description="Extra first-order lag of the recorded and fed-back power [s]."),
    slots=("A_PL",),
    pack=lambda value, k: (lag_gain(k.dt_s, value),),
    point="measured_power",
    functions={"step": step, "active": active},
    initial_state=lambda packed, k: np.array([k.power_pu]),
    scalars=("power_pu",),
    neutral=0.0,
    on=0.5,
    settings=lambda v, plan: [("Power transducer, extra lag", f"{v:g}", "s")],
    linear={"measured_power": lag_tf},
    describe="a first-order lag of the power measurement (recorded and fed back)",
)
