"""Replay a bench test on a model under the test's own conditions.

The recorded injected signal drives the model (not the nominal one), from the measured
initial operating point (the power before the disturbance) and the plan's gross head (the
recorded head's, if the bench recorded it), for the same duration and on the same samples.
"""

from __future__ import annotations

import numpy as np

from ..analysis.step import levels
from ..plan.schema import Plan, Test
from ..simulator import SimulationResult, simulate

REPLAYED = {"open_loop": "freq_dev", "closed_loop": "Sim_pelec"}


def replay_test(plan: Plan, test: Test, trace) -> tuple[Test, tuple | None, bool]:
    """The test as it happened: its measured initial power and its recorded disturbance.

    Returns the test to simulate, the injected signal ``(time from the disturbance [s],
    values [pu])`` or None when the nominal disturbance has to do (a PSS test, whose recorded
    load carries the PSS's modulation; a signal not recorded), and whether the signal is
    the stroke itself: a gate-control ramp's set point is not recorded, so its recorded
    stroke drives the water and the turbine (the servomotor is not part of that test).
    """
    t = np.asarray(trace.time_s)
    s = trace.signals
    op = test.operating_point
    power_mw = op.power_mw
    if "TU_pelec" in s:
        power_mw = levels(t, s["TU_pelec"], test.start_s).initial * plan.unit.rated_turbine_power_mw
    # not validated: a measured power the unit cannot give is initial_conditions' SimulationError
    new_op = op.model_copy(update={"power_mw": power_mw})
    replayed = test.model_copy(update={"operating_point": new_op})
    kind = test.disturbance.kind
    signal = None
    if test.mode == "open_loop" and kind == "gate_ramp" and "gate" in s:
        pre = levels(t, s["gate"], test.start_s).initial
        return replayed, (t - test.start_s, s["gate"] - pre), True
    if test.mode == "open_loop" and kind != "gate_ramp" and "freq_dev" in s:
        pre = levels(t, s["freq_dev"], test.start_s).initial
        signal = (t - test.start_s, s["freq_dev"] - pre)
    elif test.mode == "closed_loop" and not test.pss and "Sim_pelec" in s:
        pre = levels(t, s["Sim_pelec"], test.start_s).initial
        signal = (t - test.start_s, s["Sim_pelec"] - pre)
    return replayed, signal, False


def replay(plan: Plan, test: Test, trace, turbine_model: str | None = None) -> SimulationResult:
    """Simulate a bench test on ``plan`` under its recorded conditions (see module)."""
    replayed, signal, gate = replay_test(plan, test, trace)
    return simulate(plan, replayed, signal=signal, turbine_model=turbine_model,
                    duration_s=float(trace.time_s[-1]), gate_prescribed=gate)
