"""A linkage backlash between the servomotor and the gates."""

from __future__ import annotations

from .base import Hypothesis, Parameter, with_extension


def _start(plan):
    return 0.005


def apply(plan, v):
    return with_extension(plan, "backlash_pu", v["backlash_pu"])


HYPOTHESIS = Hypothesis(
    "backlash",
    (Parameter("backlash_pu", 0.0, 0.05, _start, "linkage backlash", neutral=0.0),),
    apply,
    "the power does not follow small reversals of the stroke; flat spots at each reversal",
    "the sinus (Test #3) or small steps of both signs",
)
