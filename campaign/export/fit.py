"""Fit a standard model to the validated model on the campaign's own tests.

The target is the validated model (the plan's model with the causes the validation named,
:func:`validated_plan`) replayed under each bench test's recorded conditions, open and closed
loop, as ``campaign validate`` replays it. The residual is the one of
:mod:`campaign.validation.fit`: per test and compared signal, the standard model's change
from its pre-disturbance level less the validated model's, after the disturbance, at 10 Hz,
over the validated model's range (every test-signal pair counts the same); and per test the
difference of the gates before the disturbance (over :data:`LEVEL_SCALE_PU`). Plain least
squares (``scipy.optimize.least_squares``, trust region reflective) within the standard
model's bounds, from its one-to-one values (:func:`campaign.export.mapping.start_values`),
at :data:`~campaign.export.simulate.FIT_STEP_S`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..plan.schema import Plan
from ..progress import Progress, no_progress
from ..validation import hypotheses as hyp
from ..validation.fit import LEVEL_SCALE_PU, signals_of
from ..validation.replay import replay
from .mapping import start_values
from .models import StandardModel
from .simulate import FIT_STEP_S, ExportError, bench_case, run_case

DECIMATE_HZ = 10.0
MAX_EVALUATIONS = 180
"""The fit's budget of model evaluations (every test once each, the Jacobian's included):
0.05-0.1 s each on the example's Tests #1-#6 (1490 s of tests at 5 ms) on this project's
2-core machine, 9-18 s in all. HYGOV (8 parameters) converges in about 85; WPIDHY (11) is
stopped at the budget with the best values seen (its cost 4.89 at 160 evaluations, 4.84 at
240)."""


class _Budget(Exception):
    """The evaluations' budget is spent."""


def validated_plan(plan: Plan, validation: dict) -> Plan:
    """The validated model: the plan with the causes ``validation.json`` names switched on."""
    causes = {c["name"]: c["parameters"] for c in validation.get("causes") or []}
    unknown = sorted(set(causes) - set(hyp.BY_NAME))
    if unknown:
        raise ExportError(f"validation.json: causes {unknown} are not hypotheses of this "
                          "campaign version")
    return hyp.apply_all(plan, causes)


@dataclass
class Fit:
    """A fitted standard model: its values (campaign bases), the start, the cost, the time."""

    model: StandardModel
    values: np.ndarray
    start: np.ndarray
    cost_start: float
    cost: float
    evaluations: int
    seconds: float
    tests: list[int]
    signals: dict = field(default_factory=dict)  # test -> compared signals
    message: str = ""


def compared_signals(model: StandardModel, plan: Plan, test_number: int, trace) -> list[str]:
    """The signals the fit and the verdict compare: the validation's, less those the standard
    model does not give."""
    return [s for s in signals_of(plan.test(test_number), trace) if s in model.compared]


def fit_standard(model: StandardModel, plan: Plan, validated: Plan, traces: dict, tests=None,
                 progress: Progress | None = None, step_s: float = FIT_STEP_S,
                 targets: dict | None = None, max_evaluations: int = MAX_EVALUATIONS,
                 start=None) -> Fit:
    """Fit ``model`` so that it reproduces ``validated`` on the bench tests (see module).

    Parameters
    ----------
    model : StandardModel
    plan, validated : Plan
        The run's plan (its one-to-one values start the fit) and the validated model.
    traces : dict
        The bench traces by test number (their conditions drive the replays).
    tests : list of int, optional
        The tests (every frequency or load test of ``traces`` if absent).
    progress : callable, optional
        Told ``"Fitting <model>"`` with the evaluations done out of the budget.
    targets : dict, optional
        The validated model's replays by test, if already computed.
    start : array, optional
        Every parameter's start (the model's order, campaign bases) instead of the one-to-one
        values; the parameters not fitted keep it.
    """
    progress = progress or no_progress
    t0 = time.perf_counter()
    tests = sorted(tests or traces)
    cases, rows, keep = {}, [], []
    for n in tests:
        try:
            cases[n] = bench_case(validated, validated.test(n), traces[n], step_s)
        except ExportError:
            continue  # a gate-control test: not the standard model's
        keep.append(n)
    if not keep:
        raise ExportError("no frequency or load test to fit the standard model to")
    targets = targets or {n: replay(validated, validated.test(n), traces[n]) for n in keep}
    signals = {n: compared_signals(model, validated, n, traces[n]) for n in keep}
    for n in keep:
        t = np.asarray(targets[n].time_s)
        rate = 1.0 / float(np.median(np.diff(t)))
        step = max(1, int(round(rate / DECIMATE_HZ)))
        start_s = validated.test(n).start_s
        idx = np.nonzero(t >= start_s)[0][::step]
        pre = np.nonzero((t < start_s) & (t >= start_s - 5.0))[0]
        pre = pre if pre.size else np.array([0])
        for sig in signals[n]:
            y = np.asarray(targets[n].signals[sig])
            y0 = float(np.mean(y[pre]))
            scale = max(float(np.ptp(y[t >= start_s])), 1e-6)
            rows.append((n, sig, idx, pre, (y[idx] - y0) / scale, scale, y0))
    names = list(model.fitted)
    which = np.array([model.index(q) for q in names])
    base = (start_values(model, plan, keep) if start is None
            else np.asarray(start, dtype=float).copy())
    lower = np.array([model.params[i].lower for i in which])
    upper = np.array([model.params[i].upper for i in which])
    x0 = np.clip(base[which], lower + 1e-9 * (upper - lower), upper - 1e-9 * (upper - lower))
    count = [0]
    best = [np.inf, x0.copy()]

    def full(x):
        v = base.copy()
        v[which] = x
        return v

    def residual(x):
        if count[0] >= max_evaluations:
            raise _Budget
        v = full(x)
        out = []
        count[0] += 1
        progress(f"Fitting {model.name}", min(count[0], max_evaluations), max_evaluations,
                 f"evaluation {count[0]}")
        for n in keep:
            try:
                sim = run_case(model, v, cases[n])
            except ExportError:
                sim = None
            for (m, sig, idx, pre, target, scale, y0) in rows:
                if m != n:
                    continue
                if sim is None or not np.all(np.isfinite(sim[sig][idx])):
                    out.append(np.full(idx.size + (sig == "gate"), 10.0))  # same length
                    continue
                y = sim[sig]
                out.append((y[idx] - float(np.mean(y[pre]))) / scale - target)
                if sig == "gate":
                    out.append(np.array([(float(np.mean(y[pre])) - y0) / LEVEL_SCALE_PU]))
        r = np.concatenate(out) / np.sqrt(len(rows))
        cost = 0.5 * float(r @ r)
        if cost < best[0]:
            best[0], best[1] = cost, np.array(x, dtype=float)
        return r

    progress(f"Fitting {model.name}", 0, max_evaluations, "")
    r0 = residual(x0)
    cost0 = 0.5 * float(r0 @ r0)
    try:
        res = least_squares(residual, x0, bounds=(lower, upper), x_scale="jac",
                            diff_step=1e-3, ftol=1e-5, xtol=1e-5)
        message = str(res.message)
    except _Budget:
        message = f"stopped at the budget of {max_evaluations} evaluations"
    progress(f"Fitting {model.name}", max_evaluations, max_evaluations, "done")
    x = best[1]
    span = upper - lower
    x = np.where(np.abs(x - lower) < 1e-4 * span, lower, x)  # at a bound: the bound itself,
    x = np.where(np.abs(upper - x) < 1e-4 * span, upper, x)  # not 2.6e-05 for a zero
    return Fit(model=model, values=full(x), start=base, cost_start=cost0,
               cost=best[0], evaluations=count[0], seconds=time.perf_counter() - t0,
               tests=keep, signals=signals, message=message)
