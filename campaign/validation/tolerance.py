"""Is the model adequate? Each test's signals judged against the plan's tolerances.

An engineer accepts a model that stays within a tolerance of every test, not one that sits at
the noise floor: every real unit differs from every model by a few per cent where the
methodology leaves room (how the efficiency changes with the head, where the derivative
acts...). The tolerances are the plan's ``validation`` section
(:class:`campaign.plan.schema.Validation`, whose docstring says where the defaults come from).

For each test and compared signal, on the changes from the pre-disturbance levels (so that
transducer offsets do not count), low-pass filtered (so that the measurement noise does not
count either), as a share of the measured change (of the peak-to-peak range for a sinus or a
sweep), in the windows of IEC 61400-27-2:

* ``transient_mae``: the mean absolute error in the transient window;
* ``steady_me``: the magnitude of the mean error in the steady-state window (a step's);
* ``max_error``: the largest error after the disturbance, and when;
* ``initial_pu``: the difference of the levels before the disturbance, in pu (for the same
  initial power, a turbine whose characteristic differs from the plan's needs another stroke).

:func:`judge` gives the :class:`SignalJudgement` of every pair; :func:`remainder` what a model
still misses: where, how much, in which tests and signals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..analysis.filters import butterworth_lowpass
from ..analysis.step import levels
from ..procedures import procedure
from ..signals import BY_NAME
from .fit import signals_of


@dataclass(frozen=True)
class SignalJudgement:
    """One test's signal against its tolerance (see the module for each figure).

    ``failed`` names each figure beyond its tolerance, as ``'transient_mae 14 % > 10 %'``.
    """

    transient_mae: float
    steady_me: float
    max_error: float
    max_error_time_s: float
    initial_pu: float
    scale_pu: float
    within: bool
    failed: tuple[str, ...] = field(default_factory=tuple)


def periodic(test) -> bool:
    """A sinus or a sweep: transient throughout, its errors a share of the range."""
    return "step" not in procedure(test.disturbance).families


ON_RANGE = ("head",)
"""Signals judged on their range in every test, transient throughout: the net head's change
after a step is a water hammer of a second or two and a steady change of a few thousandths,
as small as its transducer's noise, so that a share of that change measures the noise and
the spike's sampling, not the model."""


RECORD_FLOOR_PU = 0.05
"""In a record without a designed step (a play-back of operating data, a file), the least
change its errors are a share of, unless the plan's tolerance gives its ``min_change``: 5 %
of the signal's base (6.5 MW of a 130 MW unit), so that a signal that barely moves is judged
in engineering units, not as a share of its noise."""


def judging(plan, test, signal: str) -> dict:
    """How a test's signal is judged (:func:`judge_signal`'s keywords): transient throughout
    and on its range for a sinus, a sweep, a record without a step and the net head; with a
    least change in engineering units for a record without a step."""
    v = plan.validation
    tol = v.tolerance_of(signal)
    floor_pu = 0.0
    if procedure(test.disturbance).code is None:  # a record's or a file's own shape
        floor_pu = (RECORD_FLOOR_PU if tol.min_change is None
                    else tol.min_change / BY_NAME[signal].per_pu(plan.unit))
    return dict(periodic_test=periodic(test) or signal in ON_RANGE, filter_hz=v.filter_hz,
                transient_share=v.transient_share, floor_pu=floor_pu)


def judge_signal(time_s, measured, simulated, start_s, tolerance, *, periodic_test=False,
                 filter_hz=2.0, transient_share=1 / 3, floor_pu=0.0) -> SignalJudgement:
    """The windowed errors of one signal against ``tolerance`` (a
    :class:`~campaign.plan.schema.Tolerance`); see the module. ``floor_pu`` is the least
    change the errors are a share of [pu] (a record without a step: :func:`judging`)."""
    t = np.asarray(time_s, dtype=float)
    ym = np.asarray(measured, dtype=float)
    ys = np.asarray(simulated, dtype=float)
    lm, ls = levels(t, ym, start_s), levels(t, ys, start_s)
    fs = 1.0 / float(np.median(np.diff(t)))
    e = (ys - ls.initial) - (ym - lm.initial)
    if 0 < filter_hz < fs / 2:
        e = butterworth_lowpass(e, fs, filter_hz)
    after = t >= start_s
    span = float(np.ptp(ym[after])) if after.any() else 0.0
    scale = span if periodic_test else abs(lm.change)
    # a step whose final level returns near the initial (a pulse) is judged on its range
    scale = max(scale, 0.25 * span, floor_pu, 1e-9)
    rel = e / scale
    end = t[-1]
    split = end if periodic_test else start_s + transient_share * (end - start_s)
    tr = after & (t < split)
    st = t >= split
    transient_mae = float(np.mean(np.abs(rel[tr]))) if tr.sum() > 1 else math.nan
    steady_me = float(abs(np.mean(rel[st]))) if st.sum() > 1 else math.nan
    k = int(np.argmax(np.where(after, np.abs(rel), -1.0)))
    max_error = float(abs(rel[k]))
    initial = float(ls.initial - lm.initial)
    failed = []
    for name, value, limit, pct in (("transient_mae", transient_mae, tolerance.transient_mae, True),
                                    ("steady_me", steady_me, tolerance.steady_me, True),
                                    ("max_error", max_error, tolerance.max_error, True),
                                    ("initial_pu", abs(initial), tolerance.initial_pu, False)):
        if math.isfinite(value) and value > limit:
            failed.append(f"{name} {100 * value:.3g} % > {100 * limit:.3g} %" if pct
                          else f"{name} {value:.3g} pu > {limit:.3g} pu")
    return SignalJudgement(transient_mae, steady_me, max_error, float(t[k] - start_s), initial,
                           float(scale), not failed, tuple(failed))


def judge(plan, traces: dict, sims: dict, tests=None) -> dict[int, dict[str, SignalJudgement]]:
    """Every test's compared signals (:func:`campaign.validation.fit.signals_of`) of the
    simulations ``sims`` against the recordings ``traces``, by test and signal."""
    v = plan.validation
    out: dict = {}
    for n in tests or sorted(traces):
        test, tr, sim = plan.test(n), traces[n], sims[n]
        out[n] = {sig: judge_signal(tr.time_s, tr.signals[sig], sim.signals[sig], test.start_s,
                                    v.tolerance_of(sig), **judging(plan, test, sig))
                  for sig in signals_of(test, tr)}
    return out


def within(judgements: dict) -> bool:
    """Whether every test's every signal is within its tolerance."""
    return all(j.within for by_sig in judgements.values() for j in by_sig.values())


def remainder(judgements: dict) -> list[dict]:
    """What a model still misses: one entry per test and signal beyond its tolerance, the
    largest first (``test``, ``signal``, ``failed``, ``transient_mae``, ``max_error`` and
    ``max_error_time_s`` after the disturbance)."""
    rows = [{"test": n, "signal": sig, "failed": list(j.failed),
             "transient_mae": j.transient_mae, "max_error": j.max_error,
             "max_error_time_s": j.max_error_time_s, "initial_pu": j.initial_pu}
            for n, by_sig in judgements.items() for sig, j in by_sig.items() if not j.within]
    return sorted(rows, key=lambda r: -r["max_error"])


@dataclass(frozen=True)
class Effect:
    """How much a cause changes what the tolerance judges: the largest change of a judged
    figure (``figure`` of ``signal`` in Test #``test``) as a ``share`` of its limit."""

    share: float
    test: int | None = None
    signal: str = ""
    figure: str = ""


def effect(plan, traces: dict, sims_with: dict, sims_without: dict, tests=None) -> Effect:
    """The engineering scale of a cause: the model with it (``sims_with``) judged against the
    model without it (``sims_without``) by the plan's tolerance, on every test's compared
    signals; the largest figure as a share of its limit.

    A cause whose effect is a small share of the tolerance does not change what an engineer
    accepts or refuses, however significant it is statistically.
    """
    v = plan.validation
    best = Effect(0.0)
    for n in tests or sorted(traces):
        test, tr = plan.test(n), traces[n]
        for sig in signals_of(test, tr):
            tol = v.tolerance_of(sig)
            j = judge_signal(tr.time_s, sims_with[n].signals[sig], sims_without[n].signals[sig],
                             test.start_s, tol, **judging(plan, test, sig))
            for name, value, limit in (("transient_mae", j.transient_mae, tol.transient_mae),
                                       ("steady_me", j.steady_me, tol.steady_me),
                                       ("max_error", j.max_error, tol.max_error),
                                       ("initial_pu", abs(j.initial_pu), tol.initial_pu)):
                if math.isfinite(value) and value / limit > best.share:
                    best = Effect(float(value / limit), n, sig, name)
    return best


BEYOND_NOISE = 2.0
"""A test signal's misfit is real when its RMS is at least this many times its noise's."""
RESOLUTION = 1e-3
"""The smallest noise a recorded signal is credited with, as a share of its range: a signal
the bench computes (the island's frequency) has none of its own, and a misfit of a few
thousandths of its range is within what its model and its recording resolve."""


FIGURE_WORDS = {"transient_mae": "the transient mean absolute error",
                "steady_me": "the steady-state mean error",
                "max_error": "the largest error",
                "initial_pu": "the level before the disturbance"}
"""The judged figures, as a test engineer says them."""


def misfit_left(plan, residuals: dict, noise: dict, judgements: dict) -> list[dict]:
    """What a model misses beyond the noise, test signal by test signal, the largest first.

    ``residuals`` are the diagnosis' normalised residuals by (test, signal), ``noise`` the
    noise's standard deviation in the same normalisation (at least :data:`RESOLUTION`);
    each row has ``test``, ``signal``,
    ``noise_ratio`` (the residual's RMS over the noise's) and, from ``judgements``,
    ``tolerance_share`` (the largest judged figure as a share of its limit) with ``figure``.
    Only the pairs whose misfit is at least :data:`BEYOND_NOISE` times the noise.
    """
    v = plan.validation
    rows = []
    for (n, sig), e in residuals.items():
        if n not in judgements or sig not in judgements[n]:
            continue
        rms = float(np.sqrt(np.mean(np.square(e))))
        ratio = rms / max(noise.get((n, sig), 0.0), RESOLUTION)
        if ratio < BEYOND_NOISE:
            continue
        j, tol = judgements[n][sig], v.tolerance_of(sig)
        shares = [(j.transient_mae / tol.transient_mae, "transient_mae"),
                  (j.steady_me / tol.steady_me, "steady_me"),
                  (j.max_error / tol.max_error, "max_error"),
                  (abs(j.initial_pu) / tol.initial_pu, "initial_pu")]
        share, figure = max(((s, f) for s, f in shares if math.isfinite(s)), default=(0.0, ""))
        rows.append({"test": n, "signal": sig, "noise_ratio": ratio,
                     "tolerance_share": float(share), "figure": figure})
    return sorted(rows, key=lambda r: -r["noise_ratio"])
