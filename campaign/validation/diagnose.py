"""Diagnosis: which structural hypotheses explain what the plan's model gets wrong.

Forward selection over the library, whatever the plan model's verdict (a model within its
tolerance can still carry a cause that the data show clearly). In every round each hypothesis
not yet selected is tried *together with* the parameters of the causes already selected
(:func:`campaign.validation.trial.try_hypothesis`: a global search over its range, a local
fit, and the criteria a cause must meet).

The best hypothesis that meets them enters the model, with the causes before it refitted, and
the search goes on. The verdict: ``extended`` when causes were found (what the extended model
still misses beyond its tolerance is the ``remainder``, reported beside them); otherwise
``adequate`` when the plan's model is within the plan's tolerance on every test and signal
(:mod:`campaign.validation.tolerance`), ``unexplained`` when it is not.
"""

from __future__ import annotations

import itertools
import math
import os
from dataclasses import dataclass, field

import numpy as np

from ..errors import SimulationError
from ..plan.schema import Plan
from ..progress import Progress, no_progress
from ..trace import Trace
from . import hypotheses as hyp
from . import tolerance as tol
from .fit import (
    Dataset,
    at_step,
    effective_samples,
    fit_parameters,
    noise_floor,
    nrmse_table,
    residuals,
    stack,
)
from .replay import replay
from .trial import SHARED, Trial, information_criterion, start_grid, try_job


@dataclass
class Diagnosis:
    """The outcome of a diagnosis.

    ``baseline_judgement`` and ``extended_judgement`` are the plan model's and the extended
    model's :class:`~campaign.validation.tolerance.SignalJudgement` by test and signal;
    ``remainder`` what the extended model still misses beyond the tolerance.
    """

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
    baseline_judgement: dict = field(default_factory=dict)
    extended_judgement: dict = field(default_factory=dict)
    remainder: list = field(default_factory=list)
    misfit: list = field(default_factory=list)
    """What the final model misses beyond the noise (:func:`~.tolerance.misfit_left`)."""
    estimates: dict = field(default_factory=dict)
    """The causes' values once the conventions the data support are accounted for (name ->
    values): the estimates of the unit's own parameters, which ``uncertainty`` is of;
    ``causes`` are the values the extended model uses, fitted within the plan's
    conventions."""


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
        The plan's model (the baseline), with its ``validation`` tolerances.
    traces : dict
        Test number -> bench trace (``time_s`` and per-unit ``signals``).
    tests : list of int, optional
        Tests to use; all the traces' if absent.
    library : sequence of Hypothesis
        The hypotheses to try.
    progress : callable(stage, done, total, item), optional
        Told the baseline, each round's hypotheses as they are fitted and the uncertainty
        (see :mod:`campaign.progress`).
    max_causes : int
        At most this many causes are selected.
    workers : int, optional
        Processes fitting hypotheses side by side (the machine's cores if absent; 1 to fit
        in this process).
    """
    progress = progress or no_progress
    progress("Diagnosis: the plan's model", 0, None)
    ds = Dataset.build(plan, traces, tests)
    fast_plan = at_step(plan, plan.validation.search_step_s)
    floor = noise_floor(ds)
    base_res = residuals(ds, plan)
    base_vec = stack(base_res)
    base_cost = float(base_vec @ base_vec)
    n_eff = max(effective_samples(base_res), 10.0)
    by_name = {h.name: h for h in library}
    selected: dict = {}
    uncertainty: dict = {}
    corrections: dict = {}
    trials: list[Trial] = []
    cost, bic, k_total = base_cost, information_criterion(base_cost, n_eff, 0), 0
    current_res = base_res
    numbers = ds.tests
    base_sims = {n: replay(plan, plan.test(n), traces[n]) for n in numbers}
    base_judged = tol.judge(plan, traces, base_sims, numbers)
    # a calibration of the base model is a cause only when the plan's model is beyond its
    # tolerance (Hypothesis.calibrates)
    base_within = tol.within(base_judged)
    remaining = list(library)
    workers = workers or min(os.cpu_count() or 1, 4)
    # what every job shares, set before the workers fork (they inherit it, nothing is pickled)
    SHARED.update(ds=ds, plan=plan, fast_plan=fast_plan, by_name=by_name)
    pool = _pool(workers) if workers > 1 and len(remaining) > 1 else None
    try:
        for rnd in range(1, max_causes + 1):
            if not remaining:
                break
            current_fast = hyp.apply_all(fast_plan, selected, library)
            fast_res = residuals(ds, current_fast)
            # the longest fits first (the most grid points), so that the workers end together
            order = sorted(remaining, key=lambda h: -len(start_grid(h, plan)))
            # the conventions that best explain what the current model misses: every cause
            # must still matter with them in the model
            null = _conventions_null(ds, current_fast, fast_res, n_eff, fast_plan, selected,
                                     by_name)
            jobs = [(selected, h, rnd, current_res, fast_res, bic, k_total, n_eff, base_within,
                     null) for h in order]
            stage = f"Diagnosis round {rnd}: hypotheses"
            progress(stage, 0, len(jobs))
            round_trials = []
            results = pool.imap_unordered(try_job, jobs) if pool else map(try_job, jobs)
            for t in results:
                round_trials.append(t)
                progress(stage, len(round_trials), len(jobs), t.name)
            names = [h.name for h in remaining]
            round_trials.sort(key=lambda t: names.index(t.name))
            trials += round_trials
            keep = [t for t in round_trials if t.kept]
            if not keep:
                break
            best = min(keep, key=lambda t: t.bic)
            selected = {**best.joint, best.name: best.values}
            uncertainty = {**best.joint_uncertainty, best.name: best.uncertainty}
            corrections = dict(best.corrections)
            k_total += len(by_name[best.name].parameters)
            # the causes' values polished at the plan's own step (the search's step biases
            # them a little, and a bias left would read as a further cause)
            progress(f"Diagnosis round {rnd}: causes refitted at the plan's step", 0, None,
                     ", ".join(selected))
            selected, cost = _refit(ds, plan, selected, by_name, max_iterations=3)
            # a cause found before may have stood in for the one found now: each is judged
            # again beside the others, and dropped when it is no longer needed
            dropped = _backward(ds, fast_plan, selected, by_name, n_eff, rnd, best.name)
            if dropped:
                trials += dropped
                for t in dropped:
                    selected.pop(t.name)
                    uncertainty.pop(t.name, None)
                    k_total -= len(by_name[t.name].parameters)
                selected, cost = _refit(ds, plan, selected, by_name, max_iterations=3)
            bic = information_criterion(cost, n_eff, k_total)
            current_res = residuals(ds, hyp.apply_all(plan, selected, library))
            # every other hypothesis is tried again beside the causes found: a second effect
            # can be masked by the first one's misfit (its grid's every point made it worse)
            remaining = [r for r in remaining if r.name != best.name]
    finally:
        if pool is not None:
            pool.close()
            pool.join()
        SHARED.clear()
    current = hyp.apply_all(plan, selected, library)
    if selected:
        progress("Diagnosis: uncertainty", 0, None, ", ".join(selected))
        for name, sys_unc in _systematic(ds, fast_plan, selected, traces, by_name).items():
            for k, v in sys_unc.items():
                u = uncertainty.get(name, {}).get(k)
                if u is not None and np.isfinite(u):
                    uncertainty[name][k] = float(np.hypot(u, v))
    progress("Diagnosis: tolerances", 0, None)
    if selected:
        ext_sims = {n: replay(current, current.test(n), traces[n]) for n in numbers}
        ext_judged = tol.judge(plan, traces, ext_sims, numbers)
    else:
        ext_judged = base_judged
    ext_res = residuals(ds, current) if selected else base_res
    warnings = [w for t in trials if t.kept and t.name in selected for w in t.warnings]
    rest = tol.remainder(ext_judged)
    if selected:
        verdict = "extended"
        if rest:
            warnings.append(f"a remainder the library does not explain: {len(rest)} test "
                            "signal(s) beyond the tolerance with the causes found")
    elif tol.within(base_judged):
        verdict = "adequate"
    else:
        verdict = "unexplained"
    ext_vec = stack(ext_res)
    estimates = {name: {k: _bounded(by_name[name], k, v + corrections.get(f"{name}.{k}", 0.0))
                        for k, v in values.items()} for name, values in selected.items()}
    noise = {key: ds.noise[key] / ds.scale[key] for key in ext_res}
    left = tol.misfit_left(plan, ext_res, noise, ext_judged)
    return Diagnosis(verdict, selected, uncertainty, trials, nrmse_table(base_res),
                     nrmse_table(ext_res), base_cost, float(ext_vec @ ext_vec), floor, current,
                     warnings, base_judged, ext_judged, rest, left, estimates)


def _conventions_null(ds, current_fast, fast_res, n_eff: float, fast_plan=None,
                      selected: dict | None = None, by_name: dict | None = None) -> dict:
    """The modelling conventions the data support together on the current model, each within
    its plausible range (:func:`.conventions.best_combination`, from one simulation of each
    at its standard deviation, the residual's variance per independent sample its cost over
    ``n_eff``), and the current model with them: ``amounts`` (name -> amount), its stacked
    ``cost`` (at the search step) and the conventions' ``penalty`` (the sum of their squared
    amounts in standard deviations, their prior improbability). No convention when together
    they do not lower the information criterion (the linearisation failed); a convention
    that is on or off (:attr:`~.conventions.Convention.switch`) tried both ways. The causes
    found so far (``selected``, on ``fast_plan``) are refitted with the conventions: a cause
    may have stood in for one of them (a lower rate limit for a valve that saturates
    smoothly), and is worth less beside it."""
    from .conventions import CONVENTIONS, best_combination, combined, variant

    r0 = stack(fast_res)
    cost0 = float(r0 @ r0)
    none = {"amounts": {}, "cost": cost0, "penalty": 0.0}
    columns = {}
    for conv in CONVENTIONS:
        try:
            ds_k, plan_k = variant(ds, current_fast, conv, conv.std)
            columns[conv.name] = stack(residuals(ds_k, plan_k)) - r0
        except (SimulationError, ValueError):
            continue
    amounts = best_combination(columns, r0, cost0 / n_eff)
    stds = {c.name: c.std for c in CONVENTIONS}
    # a convention that is on or off (the valve's smooth saturation) is tried both ways
    switches = [c.name for c in CONVENTIONS if c.switch and c.name in columns]
    best = none
    ic_best = n_eff * math.log(max(cost0, 1e-300))
    for on in itertools.product((False, True), repeat=len(switches)):
        trial = {n: a for n, a in amounts.items() if n not in switches}
        trial.update({n: 1.0 for n, flag in zip(switches, on, strict=True) if flag})
        if not trial:
            continue
        try:
            if selected:
                cost = _refitted_cost(ds, fast_plan, trial, selected, by_name)
            else:
                ds_n, plan_n = combined(ds, current_fast, trial, lambda p: p)
                r = stack(residuals(ds_n, plan_n))
                cost = float(r @ r)
        except (SimulationError, ValueError):
            continue
        penalty = float(sum((a / stds[n]) ** 2 for n, a in trial.items()))
        ic = n_eff * math.log(max(cost, 1e-300)) + penalty
        if ic < ic_best:
            best, ic_best = {"amounts": trial, "cost": cost, "penalty": penalty}, ic
    return best


def _refitted_cost(ds, fast_plan, amounts: dict, selected: dict, by_name: dict) -> float:
    """The stacked cost of the causes ``selected`` refitted (a few iterations) with the
    conventions ``amounts`` in the model."""
    from .conventions import combined

    keys = [(name, p) for name in selected for p in by_name[name].parameters]
    labels = [f"{name}.{p.name}" for name, p in keys]
    library = by_name.values()
    ds_n, _ = combined(ds, fast_plan, amounts, lambda p: p)

    def build(values):
        fitted: dict = {}
        for name, p in keys:
            fitted.setdefault(name, {})[p.name] = values[f"{name}.{p.name}"]
        return combined(ds, fast_plan, amounts, lambda p: hyp.apply_all(p, fitted, library))[1]

    fit = fit_parameters(ds_n, build, labels, [p.lower for _, p in keys],
                         [p.upper for _, p in keys],
                         [selected[name][p.name] for name, p in keys], max_iterations=3)
    return fit.cost


def _bounded(h, name: str, value: float) -> float:
    """``value`` within the physical range of ``h``'s parameter ``name``."""
    p = {p.name: p for p in h.parameters}[name]
    return float(min(max(value, p.lower), p.upper))


POWER_ACCURACY_PU = 0.002
"""Accuracy of the measured initial power, which sets the replay's operating point [pu]."""


def _refit(ds, base: Plan, selected: dict, by_name: dict,
           max_iterations: int = 6) -> tuple[dict, float]:
    """The selected causes' parameters fitted together from their values (at ``base``'s
    step), and the cost there."""
    keys = [(name, p) for name in selected for p in by_name[name].parameters]
    labels = [f"{name}.{p.name}" for name, p in keys]

    def build(values):
        fitted: dict = {}
        for name, p in keys:
            fitted.setdefault(name, {})[p.name] = values[f"{name}.{p.name}"]
        return hyp.apply_all(base, fitted, by_name.values())

    fit = fit_parameters(ds, build, labels, [p.lower for _, p in keys], [p.upper for _, p in keys],
                         [selected[name][p.name] for name, p in keys],
                         max_iterations=max_iterations)
    return ({name: {p.name: fit.values[f"{name}.{p.name}"] for n2, p in keys if n2 == name}
             for name in selected}, fit.cost)


def _backward(ds, fast_plan, selected: dict, by_name: dict, n_eff: float, rnd: int,
              newest: str) -> list[Trial]:
    """The causes found before ``newest`` that the others no longer need, dropped one at a
    time (the least needed first), as trials that say why: without it the information
    criterion does not rise by the margin, or the model with it and without it differ by
    less than :data:`~.trial.MATERIAL_TOLERANCE` of some judged figure's tolerance."""
    from .trial import BIC_MARGIN, MATERIAL_TOLERANCE, _sims

    library = by_name.values()
    out: list[Trial] = []
    current = dict(selected)
    while len(current) > 1:
        with_plan = hyp.apply_all(fast_plan, current, library)
        sims_with = _sims(ds, with_plan)
        if sims_with is None:
            break
        res_with = residuals(ds, with_plan, sims=sims_with)
        cost_with = float(stack(res_with) @ stack(res_with))
        k_with = sum(len(by_name[n].parameters) for n in current)
        worst = None
        for name in current:
            if name == newest:
                continue
            others = {n: v for n, v in current.items() if n != name}
            without = hyp.apply_all(fast_plan, others, library)
            sims_without = _sims(ds, without)
            if sims_without is None:
                continue
            res = residuals(ds, without, sims=sims_without)
            cost = float(stack(res) @ stack(res))
            delta = (information_criterion(cost_with, n_eff, k_with)
                     - information_criterion(cost, n_eff, k_with - len(by_name[name].parameters)))
            share = tol.effect(ds.plan, ds.traces, sims_with, sims_without, ds.tests).share
            reasons = []
            if not delta < -BIC_MARGIN:
                reasons.append(f"information criterion {delta:+.1f} with it beside "
                               f"{', '.join(others)} (needs < {-BIC_MARGIN:g})")
            if share < MATERIAL_TOLERANCE:
                reasons.append(f"beside {', '.join(others)} it changes no judged figure by "
                               f"{100 * MATERIAL_TOLERANCE:.0f} % of its tolerance (at most "
                               f"{100 * share:.0f} %)")
            if reasons and (worst is None or delta > worst[1]):
                worst = (name, delta, reasons)
        if worst is None:
            break
        name, delta, reasons = worst
        out.append(Trial(name, rnd, dict(current[name]), {}, cost_with, math.inf, delta, 0.0,
                         0, 0, False, reasons=[f"dropped once {newest} was found: " + r
                                               for r in reasons]))
        current.pop(name)
    return out


def _systematic(ds, fast_plan, selected: dict, traces: dict, by_name: dict) -> dict:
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
            values, _ = _refit(Dataset.build(ds.plan, variant, ds.tests), fast_plan, selected,
                               by_name, max_iterations=4)
        except Exception:  # a variant that cannot be simulated adds nothing
            continue
        for name, vals in values.items():
            for k, v in vals.items():
                out[name][k] = float(np.hypot(out[name][k], v - selected[name][k]))
    return out


def _init_worker(shared: dict | None) -> None:
    """A worker: its BLAS (numpy's linear algebra) on one thread, and the jobs' shared data
    when it was not inherited by fork. The processes are the parallelism: BLAS threads of two
    processes spinning against each other on two cores make every fit about twice as slow."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)
    if shared is not None:
        SHARED.update(shared)


def _pool(workers: int):
    import multiprocessing as mp

    # fork: the workers inherit the compiled simulator and SHARED instead of loading and
    # unpickling them; elsewhere (spawn) SHARED is sent once to each worker
    fork = "fork" in mp.get_all_start_methods()
    ctx = mp.get_context("fork") if fork else mp.get_context()
    return ctx.Pool(workers, initializer=_init_worker, initargs=(None if fork else dict(SHARED),))
