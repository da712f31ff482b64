"""A servomotor dead time: the gate starts moving later than the PID output."""

from __future__ import annotations

import math

import numpy as np

from .base import Hypothesis, Parameter, step_like, tests_list, with_extension


def _start(plan):
    return 0.1


def apply(plan, v):
    return with_extension(plan, "servo_dead_time_s", v["dead_time_s"])


def evidence(plan, traces, sims, values, tests):
    from ...analysis import step as st

    delays = {}
    for n in tests:
        test, tr = plan.test(n), traces[n]
        if step_like(test) and "gate" in tr.signals and "pid_out" in tr.signals:
            d_meas = (st.dead_time_s(tr.time_s, tr.signals["gate"], test.start_s)
                      - st.dead_time_s(tr.time_s, tr.signals["pid_out"], test.start_s))
            d_sim = (st.dead_time_s(sims[n].time_s, sims[n].signals["gate"], test.start_s)
                     - st.dead_time_s(sims[n].time_s, sims[n].signals["pid_out"], test.start_s))
            if math.isfinite(d_meas) and math.isfinite(d_sim):
                delays[n] = (d_meas, d_sim)
    if not delays:
        return None
    mean_meas = np.mean([v[0] for v in delays.values()])
    mean_sim = np.mean([v[1] for v in delays.values()])
    return (f"The gate starts moving {mean_meas:.2f} s after the PID output in "
            f"{tests_list(delays)}; the plan's model moves it after {mean_sim:.2f} s.")


HYPOTHESIS = Hypothesis(
    "servo_dead_time",
    (Parameter("dead_time_s", 0.0, 1.0, _start, "dead time of the servomotor", neutral=0.0),),
    apply,
    "the gate starts moving later than the PID output; every transient of gate and power lags",
    "any frequency step or load step (gate against PID output)",
    evidence,
    delays=("gate",),
)
