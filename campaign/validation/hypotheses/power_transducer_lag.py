"""A lag of the power measurement that the plan does not have."""

from __future__ import annotations

from .base import Hypothesis, Parameter, with_extension


def _start(plan):
    return 0.2


def apply(plan, v):
    return with_extension(plan, "power_transducer_lag_s", v["lag_s"])


HYPOTHESIS = Hypothesis(
    "power_transducer_lag",
    (Parameter("lag_s", 0.0, 2.0, _start, "first-order lag of the power measurement",
               neutral=0.0),),
    apply,
    "the measured power lags the model's mechanical power by a fixed time constant",
    "the sweep (phase of power above 0.5 Hz) or a gate-control ramp",
    delays=("TU_pelec",),
)
