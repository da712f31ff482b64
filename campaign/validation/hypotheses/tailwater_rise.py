"""The tailwater rises with the flow and lowers the net head."""

from __future__ import annotations

from ...model.extensions.tailwater_rise import TailwaterRise
from .base import Hypothesis, Parameter, with_extension
from .turbine_characteristic import power_change_evidence


def _rise_start(plan):
    return 0.005


def _lag_start(plan):
    return 10.0


def apply(plan, v):
    return with_extension(plan, "tailwater_rise", TailwaterRise(
        rise_m_per_m3s=float(v["rise_m_per_m3s"]), lag_s=float(v["lag_s"])))


HYPOTHESIS = Hypothesis(
    "tailwater_rise",
    (Parameter("rise_m_per_m3s", 0.0, 0.05, _rise_start, "tailwater rise with flow",
               neutral=0.0),
     Parameter("lag_s", 0.0, 120.0, _lag_start, "time constant of the level",
               consistent=False)),
    apply,
    "the power settles below the model's after an opening (the net head falls with the flow)",
    "long steps with power feedback, or the steady-state monitoring at several flows",
    power_change_evidence,
)
