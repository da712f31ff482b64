"""The gate opens slower than the plan's rate limit."""

from __future__ import annotations

from dataclasses import replace

from .base import Hypothesis, step_rows
from .parameters import PLAN_PARAMETERS, set_plan_values


def _start(plan):
    return 0.5 * plan.servo.opening_rate_pu_per_s


def apply(plan, v):
    return set_plan_values(plan, {"opening_rate_pu_per_s": v["opening_rate_pu_per_s"]})


def gate_speed_evidence(plan, traces, sims, values, tests):
    from ...analysis import step as st

    def measure(tr, sim, test, n):
        rm = st.max_rate_per_s(tr.time_s, tr.signals["gate"], test.start_s)
        rs = st.max_rate_per_s(sim.time_s, sim.signals["gate"], test.start_s)
        return f"{abs(rm):.3f} pu/s against the model's {abs(rs):.3f} pu/s in Test #{n}"

    rows = step_rows(plan, traces, sims, tests, measure)
    return "The gate's fastest speed is " + "; ".join(rows[:3]) + "." if rows else None


HYPOTHESIS = Hypothesis(
    "opening_rate_limit",
    (replace(PLAN_PARAMETERS["opening_rate_pu_per_s"], start=_start),),
    apply,
    "the gate opens along a straight line slower than the model; closing is right",
    "a large negative frequency step or positive load step",
    gate_speed_evidence,
)
