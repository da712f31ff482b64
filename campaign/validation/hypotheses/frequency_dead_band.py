"""A frequency dead band in the governor that the plan does not have (or another width)."""

from __future__ import annotations

from dataclasses import replace

from .base import Hypothesis
from .parameters import PLAN_PARAMETERS, set_plan_values


def _start(plan):
    return 0.0005


def apply(plan, v):
    return set_plan_values(plan, {"dead_band_pu": v["dead_band_pu"]})


HYPOTHESIS = Hypothesis(
    "frequency_dead_band",
    (replace(PLAN_PARAMETERS["dead_band_pu"], start=_start),),
    apply,
    "small frequency deviations give a smaller response than the model, large ones a shifted one",
    "the +/-0.001 pu steps beside the +/-0.005 pu ones",
)
