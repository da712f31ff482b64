"""The governor's frequency measurement is late: the PID output starts after the injection."""

from __future__ import annotations

from .base import Hypothesis, Parameter, step_like, tests_list, with_extension


def _start(plan):
    return 0.05


def apply(plan, v):
    return with_extension(plan, "frequency_measurement_delay_s", v["delay_s"])


def evidence(plan, traces, sims, values, tests):
    from ...analysis import step as st

    late = {}
    for n in tests:
        test, tr = plan.test(n), traces[n]
        if step_like(test) and test.mode == "open_loop" and "pid_out" in tr.signals:
            d_meas = st.dead_time_s(tr.time_s, tr.signals["pid_out"], test.start_s)
            d_sim = st.dead_time_s(sims[n].time_s, sims[n].signals["pid_out"], test.start_s)
            late[n] = (d_meas, d_sim)
    if not late:
        return None
    meas = max(v[0] for v in late.values())
    sim = max(v[1] for v in late.values())
    return (f"The PID output starts moving up to {meas:.2f} s after the frequency step in "
            f"{tests_list(late)}; the plan's model moves it after {sim:.2f} s.")


HYPOTHESIS = Hypothesis(
    "frequency_measurement_delay",
    (Parameter("delay_s", 0.0, 0.5, _start, "dead time of the frequency measurement",
               neutral=0.0),),
    apply,
    "the PID output starts later than the frequency step; gate and power lag with it",
    "any open-loop frequency step (PID output against the injected frequency)",
    evidence,
    delays=("pid_out",),
)
