"""The water starting time Tw is not the plan's."""

from __future__ import annotations

from dataclasses import replace

from .base import Hypothesis, step_rows
from .parameters import PLAN_PARAMETERS, set_plan_values


def _start(plan):
    return 1.2 * plan.unit.tw_s


def apply(plan, v):
    return set_plan_values(plan, {"water_starting_time_s": v["water_starting_time_s"]})


def evidence(plan, traces, sims, values, tests):
    from ...analysis import step as st

    def measure(tr, sim, test, n):
        wm = st.water_hammer(tr.time_s, tr.signals["TU_pelec"], tr.signals["gate"], test.start_s)
        ws = st.water_hammer(sim.time_s, sim.signals["TU_pelec"], sim.signals["gate"],
                             test.start_s)
        return (f"{100 * abs(wm.depth_pu):.1f} % against the model's "
                f"{100 * abs(ws.depth_pu):.1f} % in Test #{n}")

    rows = step_rows(plan, traces, sims, tests, measure)
    return "The water hammer's depth is " + "; ".join(rows[:3]) + "." if rows else None


HYPOTHESIS = Hypothesis(
    "water_starting_time",
    (replace(PLAN_PARAMETERS["water_starting_time_s"], start=_start),),
    apply,
    "the water hammer (the first power move against the gate) is deeper or shallower and "
    "longer or shorter than the model's",
    "a gate-control ramp (Tests #12-#13) or any fast gate movement",
    evidence,
)
