"""The PID's derivative acts on the frequency only, not on the error.

Governors differ in what their derivative differentiates: the whole error, the droop's
feedback term included (the plan's default, ``governor.derivative_on: error``), or the
frequency deviation alone (``frequency``), so that the derivative does not kick when the gate
(or the power, or the PID output) moves the droop's feedback. The two structures are the ends
of one continuous family, ``e_d = -(freq_dev + delta_f0) - (1 - s) R (feedback - reference)``
(the two-degree-of-freedom PID's derivative weight ``1 - s`` on the droop term), which the
plan states as ``derivative_on: s``: the fit parameter is that share ``s`` in [0, 1], 0 on
the error and 1 on the frequency, so that the least squares can move between them. ``apply``
writes the share into the plan (the words ``error`` and ``frequency`` at the ends).

Only a moving droop feedback shows it, through the derivative gain: a frequency step with gate
feedback (the PID output, after its jump, is pulled back by ``R Kd dG/dt`` while the gate
moves, or not); with ``kd_s = 0`` or ``R = 0`` the structures are the same.
"""

from __future__ import annotations

import numpy as np

from .base import Hypothesis, Parameter, step_like, with_values

WINDOW_S = (0.2, 1.5)
"""After the step, the PID output is averaged over this window [s]: after its jump, while the
gate moves (where the derivative of the droop feedback acts)."""


def _start(plan):
    return 0.5


def _plan_share(plan):
    return plan.governor.derivative_frequency_share


def apply(plan, v):
    # the plan reads the ends 0 and 1 as the words 'error' and 'frequency'
    return with_values(plan, "governor", derivative_on=float(v["derivative_on_frequency_share"]))


def _early_change(trace, start_s):
    t, u = trace.time_s, trace.signals["pid_out"]
    pre = (t < start_s) & (t >= start_s - 5.0)
    win = (t >= start_s + WINDOW_S[0]) & (t <= start_s + WINDOW_S[1])
    if not pre.any() or not win.any():
        return None
    return float(np.mean(u[win]) - np.mean(u[pre]))


def evidence(plan, traces, sims, values, tests):
    rows = []
    for n in tests:
        test, tr = plan.test(n), traces[n]
        if not (step_like(test) and test.mode == "open_loop" and "pid_out" in tr.signals):
            continue
        m, s = _early_change(tr, test.start_s), _early_change(sims[n], test.start_s)
        if m is None or s is None:
            continue
        rows.append(f"{m:+.4f} pu against the model's {s:+.4f} pu in Test #{n}")
    if not rows:
        return None
    return (f"{WINDOW_S[0]:g}-{WINDOW_S[1]:g} s after the step, while the droop's feedback "
            "moves, the PID output's change averages " + "; ".join(rows[:3]) + ": the "
            "derivative does not act on the droop feedback as the model's does.")


HYPOTHESIS = Hypothesis(
    "pid_structure",
    (Parameter("derivative_on_frequency_share", 0.0, 1.0, _start,
               "share of the droop term the PID's derivative leaves out (0 on the error, 1 on "
               "the frequency only)",
               "a frequency step with gate feedback (the derivative's kick on the droop "
               "feedback while the gate moves)", edge_ok=True,
               neutral=_plan_share),),
    apply,
    "after a frequency step the PID output, past its jump, is pulled back more or less than "
    "the model's while the gate moves (the derivative's kick on the droop feedback); the gate "
    "and the power follow",
    "a frequency step with gate feedback (the derivative's kick on the droop feedback)",
    evidence,
)
