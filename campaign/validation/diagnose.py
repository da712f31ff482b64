"""Diagnosis: which structural hypotheses explain what the plan's model gets wrong.

Forward selection: each hypothesis of the library not yet in the model is fitted (with the
ones already selected held at their values); it is kept only if

1. its information criterion improves on the current model's by more than ``BIC_MARGIN``
   (``n ln(cost) + k ln(n)``, with ``n`` the residual's independent samples), and
2. cross-validation across tests agrees: fitted without one test, it still lowers that
   test's residual, for the majority of tests, and
3. it removes at least ``MIN_EXCESS_SHARE`` of the residual that the measurement noise does
   not explain (a wrong cause fitted to an unknown effect removes little of it).

The best such hypothesis enters the model and the search goes on, so that two effects at
once are found. When none clears the bar, the verdict is ``adequate`` if the residual is what
the noise explains, ``unexplained`` otherwise; ``extended`` when causes were found.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from ..plan.schema import Plan
from ..progress import Progress, no_progress
from ..trace import Trace
from . import hypotheses as hyp
from .fit import (
    Dataset,
    correlation_length,
    fit_parameters,
    noise_floor,
    nrmse_table,
    residuals,
    stack,
)

BIC_MARGIN = 10.0
MIN_EXCESS_SHARE = 0.5
CV_TIE = 1e-3
"""A held-out test whose cost changes by less than this fraction is not counted."""
NOISE_RATIO_ADEQUATE = 1.15
"""The residual is what the noise explains when its cost is within this factor of the noise
floor (the floor's own estimate, from a few seconds before each disturbance, is good to a
few per cent; thousands of samples make a larger excess significant)."""


@dataclass
class Trial:
    """One hypothesis tried in one round of the selection."""

    name: str
    round: int
    values: dict
    uncertainty: dict
    cost: float
    bic: float
    delta_bic: float
    excess_share: float
    cv_wins: int
    cv_tests: int
    kept: bool
    warnings: list = field(default_factory=list)


@dataclass
class Diagnosis:
    """The outcome of a diagnosis."""

    verdict: str
    causes: dict  # name -> fitted values
    uncertainty: dict  # name -> parameter -> std
    trials: list
    baseline_nrmse: dict
    extended_nrmse: dict
    baseline_cost: float
    extended_cost: float
    noise_cost: float
    plan: Plan
    warnings: list = field(default_factory=list)


def _bic(cost: float, n_eff: float, k: int) -> float:
    return n_eff * math.log(max(cost, 1e-300) / n_eff) + k * math.log(n_eff)


def diagnose(
    plan: Plan,
    traces: dict,
    tests=None,
    library=hyp.LIBRARY,
    progress: Progress | None = None,
    max_causes: int = 3,
    workers: int | None = None,
) -> Diagnosis:
    """Find the causes of the differences between the plan's model and the bench tests.

    Parameters
    ----------
    plan : Plan
        The plan's model (the baseline).
    traces : dict
        Test number -> bench trace (``time_s`` and per-unit ``signals``).
    tests : list of int, optional
        Tests to use; all the traces' if absent.
    library : sequence of Hypothesis
        The hypotheses to try.
    progress : callable(stage, done, total, item), optional
        Told the baseline, each round's hypotheses as they are fitted, the joint refit and
        the uncertainty (see :mod:`campaign.progress`).
    max_causes : int
        At most this many causes are selected.
    workers : int, optional
        Processes fitting hypotheses side by side (the machine's cores if absent; 1 to fit
        in this process).
    """
    progress = progress or no_progress
    progress("Diagnosis: the plan's model", 0, None)
    ds = Dataset.build(plan, traces, tests)
    floor = noise_floor(ds)
    base_res = residuals(ds, plan)
    base_vec = stack(base_res)
    base_cost = float(base_vec @ base_vec)
    n_eff = max(base_vec.size / correlation_length(base_vec), 10.0)
    current = plan
    selected: dict = {}
    uncertainty: dict = {}
    trials: list[Trial] = []
    cost = base_cost
    bic = _bic(cost, n_eff, 0)
    k_total = 0
    remaining = list(library)
    by_name = {h.name: h for h in library}
    workers = workers or min(os.cpu_count() or 1, 4)
    pool = _pool(workers) if workers > 1 else None
    try:
        for rnd in range(1, max_causes + 1):
            if not remaining or cost <= NOISE_RATIO_ADEQUATE * floor:
                break  # nothing left that the noise does not explain
            jobs = [(ds, current, h, rnd, cost, bic, k_total, n_eff, floor) for h in remaining]
            round_trials = []
            stage = f"Diagnosis round {rnd}: hypotheses"
            progress(stage, 0, len(jobs))
            results = pool.imap_unordered(_try_job, jobs) if pool else map(_try_job, jobs)
            for t in results:
                round_trials.append(t)
                progress(stage, len(round_trials), len(jobs), t.name)
            round_trials.sort(key=lambda t: [h.name for h in remaining].index(t.name))
            trials += round_trials
            keep = [t for t in round_trials if t.kept]
            if not keep:
                break
            best = min(keep, key=lambda t: t.bic)
            h = by_name[best.name]
            selected[best.name] = best.values
            uncertainty[best.name] = best.uncertainty
            k_total += len(h.parameters)
            cost, bic = best.cost, best.bic
            if len(selected) > 1:
                # the causes found so far, refitted together: the first one's values were
                # fitted without the second and took some of its effect
                progress(f"Diagnosis round {rnd}: causes refitted together", 0, None,
                         ", ".join(selected))
                selected, joint_unc, cost = _refit(ds, plan, selected, by_name)
                for name, unc in joint_unc.items():
                    uncertainty[name] = {k: max(v, uncertainty[name].get(k, 0.0))
                                         if np.isfinite(v) else v for k, v in unc.items()}
                bic = _bic(cost, n_eff, k_total)
            current = hyp.apply_all(plan, selected, library)
            remaining = [r for r in remaining if r.name != best.name]
    finally:
        if pool is not None:
            pool.close()
            pool.join()
    if selected:
        progress("Diagnosis: uncertainty", 0, None, ", ".join(selected))
        # what the replay's own conditions leave uncertain: the alignment (half a sample)
        # and the initial power (the transducer's accuracy): refit under each
        for name, sys in _systematic(ds, plan, selected, traces, by_name).items():
            for k, v in sys.items():
                u = uncertainty[name].get(k)
                if u is not None and np.isfinite(u):
                    uncertainty[name][k] = float(np.hypot(u, v))
    ext_res = residuals(ds, current)
    warnings = [w for t in trials if t.kept and t.name in selected for w in t.warnings]
    if selected:
        verdict = "extended"
        if cost > NOISE_RATIO_ADEQUATE * floor:
            warnings.append("a residual remains that no hypothesis of the library explains")
    elif base_cost <= NOISE_RATIO_ADEQUATE * floor:
        verdict = "adequate"
    else:
        verdict = "unexplained"
    return Diagnosis(verdict, selected, uncertainty, trials, nrmse_table(base_res),
                     nrmse_table(ext_res), base_cost, float(stack(ext_res) @ stack(ext_res)),
                     floor, current, warnings)


def _refit(ds, plan, selected: dict, by_name: dict) -> tuple[dict, dict, float]:
    """Fit the parameters of every selected cause together, from their values."""
    keys = [(name, p) for name in selected for p in by_name[name].parameters]
    labels = [f"{name}.{p.name}" for name, p in keys]

    def build(values):
        fitted = {name: {p.name: values[f"{name}.{p.name}"] for n2, p in keys if n2 == name}
                  for name in selected}
        return hyp.apply_all(plan, fitted, by_name.values())

    fit = fit_parameters(ds, build, labels, [p.lower for _, p in keys], [p.upper for _, p in keys],
                         [selected[name][p.name] for name, p in keys], max_iterations=10)
    values = {name: {p.name: fit.values[f"{name}.{p.name}"] for n2, p in keys if n2 == name}
              for name in selected}
    unc = {name: {p.name: fit.uncertainty[f"{name}.{p.name}"] for n2, p in keys if n2 == name}
           for name in selected}
    return values, unc, fit.cost


POWER_ACCURACY_PU = 0.002
"""Accuracy of the measured initial power, which sets the replay's operating point [pu]."""


def _systematic(ds, plan, selected: dict, traces: dict, by_name: dict) -> dict:
    """Parameter changes when the alignment moves by half a sample and the initial power
    by the transducer's accuracy (added in quadrature to the fit's uncertainty)."""
    first = traces[ds.tests[0]]
    half = 0.5 * float(np.median(np.diff(first.time_s)))
    shifted = {n: Trace(tr.time_s, {k: np.interp(tr.time_s - half, tr.time_s, v)
                                    for k, v in tr.signals.items()})
               for n, tr in traces.items() if n in ds.tests}
    offset = {n: Trace(tr.time_s, {k: (v + POWER_ACCURACY_PU if k == "TU_pelec" else v)
                                   for k, v in tr.signals.items()})
              for n, tr in traces.items() if n in ds.tests}
    out = {name: {k: 0.0 for k in values} for name, values in selected.items()}
    for variant in (shifted, offset):
        try:
            values, _, _ = _refit(Dataset.build(plan, variant, ds.tests), plan, selected, by_name)
        except Exception:  # a variant that cannot be simulated adds nothing
            continue
        for name, vals in values.items():
            for k, v in vals.items():
                out[name][k] = float(np.hypot(out[name][k], v - selected[name][k]))
    return out


def _pool(workers: int):
    import multiprocessing as mp

    # fork: the workers inherit the compiled simulator instead of loading it again
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    return ctx.Pool(workers)


def _try_job(args) -> Trial:
    ds, current, h, rnd, cost, bic, k_total, n_eff, floor = args
    return _try(ds, current, h, rnd, cost, bic, k_total, n_eff, floor)


def _try(ds, current, h, rnd, cost, bic, k_total, n_eff, floor) -> Trial:
    names = [p.name for p in h.parameters]
    lower = np.array([p.lower for p in h.parameters])
    upper = np.array([p.upper for p in h.parameters])
    start = h.start(current)

    def build(values, h=h):
        return h.apply(current, values)

    fit = fit_parameters(ds, build, names, list(lower), list(upper), [start[n] for n in names],
                         identified_by={n: h.identified_by for n in names})
    k = k_total + len(names)
    new_bic = _bic(fit.cost, n_eff, k)
    share = (cost - fit.cost) / max(cost - floor, 1e-300)
    wins, n_cv = 0, 0
    uncertainty = dict(fit.uncertainty)
    if len(ds.tests) > 1 and new_bic < bic - BIC_MARGIN and fit.jacobian is not None:
        # leave one test out: the Gauss-Newton step from the fit without that test's rows,
        # then the held-out test simulated with the parameters it gives. A test the
        # hypothesis does not change (a closing rate in a test that only opens) says nothing
        # either way and is not counted.
        rows = ds.rows()
        folds = []
        for held in ds.tests:
            train = np.ones(fit.residual.size, dtype=bool)
            train[rows[held]] = False
            step, *_ = np.linalg.lstsq(fit.jacobian[train], -fit.residual[train], rcond=None)
            x = np.clip(fit.x + step, 0.0, 1.0)
            folds.append(lower + (upper - lower) * x)
            values = dict(zip(names, folds[-1], strict=True))
            before = stack(residuals(ds, current, [held]))
            try:
                after = stack(residuals(ds, build(values), [held]))
            except Exception:  # an unstable set-up found by the step counts as a loss
                after = before + 1.0
            b2, a2 = float(before @ before), float(after @ after)
            if abs(a2 - b2) <= CV_TIE * b2:
                continue
            n_cv += 1
            wins += int(a2 < b2)
        # the spread of the leave-one-out estimates (jackknife) measures what differs from
        # test to test, which the Jacobian's noise-only uncertainty does not see
        folds = np.array(folds)
        n = folds.shape[0]
        jack = np.sqrt((n - 1) / n * np.sum((folds - folds.mean(axis=0)) ** 2, axis=0))
        for i, name in enumerate(names):
            u = uncertainty.get(name)
            if u is not None and np.isfinite(u):
                uncertainty[name] = float(max(u, jack[i]))
    cv_ok = len(ds.tests) < 2 or (n_cv > 0 and wins > n_cv / 2)
    kept = bool(new_bic < bic - BIC_MARGIN and cv_ok and share >= MIN_EXCESS_SHARE)
    return Trial(h.name, rnd, fit.values, uncertainty, fit.cost, new_bic, new_bic - bic,
                 float(share), wins, n_cv, kept, fit.warnings)
