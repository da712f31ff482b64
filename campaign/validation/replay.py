"""Replay a bench test on a model under the test's own conditions.

The recorded injected signal drives the model (not the nominal one), from the measured
initial operating point (the power before the disturbance, or the stroke where the recorded
stroke drives the model) and the plan's gross head, for the same duration and on the same
samples, and the model is recorded as the recorder records (its averaging).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..analysis.filters import trailing_mean
from ..analysis.step import levels
from ..plan.schema import Plan, Test
from ..procedures import procedure
from ..signals import BY_NAME
from ..simulator import SimulationResult, simulate

MEASURED_POWER = "TU_pelec"
"""The recorded power whose level before the disturbance is the replay's initial power."""


def replay_test(plan: Plan, test: Test, trace) -> tuple[Test, tuple | None, bool]:
    """The test as it happened: its measured operating point and its recorded disturbance.

    Returns the test to simulate, the injected signal ``(time from the disturbance [s],
    values [pu])`` or None when the nominal disturbance has to do (a PSS test, whose recorded
    load carries the PSS's modulation; a signal not recorded), and whether the signal is
    the stroke itself: a gate-control ramp's set point is not recorded, so its recorded
    stroke drives the water and the turbine (the servomotor is not part of that test). The
    recorded signal is the procedure's (:attr:`campaign.procedures.Procedure.replay`).

    The operating point is the record's: the measured stroke before the disturbance where
    the stroke drives the model or the test plays a record back (the turbine's state follows
    from it, at no load too, and a model whose turbine or losses differ shows it in its power
    and head), the measured power otherwise.
    """
    t = np.asarray(trace.time_s)
    s = trace.signals
    op = test.operating_point
    how = procedure(test.disturbance).replayed_by(test.disturbance)
    if (how.stroke or test.disturbance.kind == "playback") and "gate" in s:
        stroke_pct = 100.0 * levels(t, s["gate"], test.start_s).initial
        new_op = op.model_copy(update={"power_mw": None, "stroke_pct": stroke_pct})
    else:
        power_mw = op.power_mw
        if MEASURED_POWER in s:
            power_mw = (levels(t, s[MEASURED_POWER], test.start_s).initial
                        * BY_NAME[MEASURED_POWER].per_pu(plan.unit))
        # not validated: a power the unit cannot give is initial_conditions' SimulationError
        new_op = op.model_copy(update={"power_mw": power_mw})
    replayed = test.model_copy(update={"operating_point": new_op})
    if how.signal not in s or test.pss:
        return replayed, None, False
    pre = levels(t, s[how.signal], test.start_s).initial
    return replayed, (t - test.start_s, s[how.signal] - pre), how.stroke


def as_recorded(test: Test, sim: SimulationResult) -> SimulationResult:
    """The simulation as the test's recorder records it: each signal averaged over the
    recording's ``averaging_s`` before every sample (a recorder of 1 s means), or as it is."""
    rec = test.recording
    if rec is None or rec.averaging_s is None:
        return sim
    dt = float(sim.time_s[1] - sim.time_s[0])
    signals = {k: trailing_mean(v, dt, rec.averaging_s) for k, v in sim.signals.items()}
    return dataclasses.replace(sim, signals=signals)


def replay(plan: Plan, test: Test, trace, turbine_model: str | None = None) -> SimulationResult:
    """Simulate a bench test on ``plan`` under its recorded conditions (see module), as its
    recorder records it (:func:`as_recorded`)."""
    replayed, signal, gate = replay_test(plan, test, trace)
    sim = simulate(plan, replayed, signal=signal, turbine_model=turbine_model,
                   duration_s=float(trace.time_s[-1]), gate_prescribed=gate)
    return as_recorded(test, sim)
