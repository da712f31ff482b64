"""One hypothesis tried in one round of the diagnosis: its search, its fit, its criteria.

In a round of the selection (:func:`campaign.validation.diagnose.diagnose`) each hypothesis is
fitted *together with* the parameters of the causes already selected
(:func:`try_hypothesis`):

1. a global search first: a grid over the hypothesis' physical range
   (:func:`start_grid`), at the coarser search step
   (:attr:`~campaign.plan.schema.Validation.search_step_s`); a hypothesis none of whose
   points removes ``SCREEN`` of the misfit beyond the noise stops there, the best point starts
2. bounded least squares over every parameter, at the search step;
3. every figure that decides is then computed at the plan's own step.

A hypothesis becomes a cause only when all of these hold (its trial's ``reasons`` say which
failed):

* its information criterion improves on the current model's by more than ``BIC_MARGIN``
  (``n ln(cost) + k ln(n)``, ``n`` the residual's independent samples);
* it removes at least ``MIN_SHARE`` of the misfit beyond the noise *on the test signals it
  changes* (a remainder elsewhere, that no hypothesis explains, does not count against it);
* held-out tests agree: fitted without one test, it still lowers that test's residual, for
  the majority of the tests it changes;
* its parameters agree across the tests that identify them (no more than a third of those
  tests' own estimates farther than ``CONSISTENCY`` from the joint value, or three of their
  standard deviations): a stand-in that absorbs a mismatch of the base model fits each test
  with another value (one test in a few may see a nonlinear effect, a backlash, too faintly
  for its linearised estimate);
* it lowers the NRMSE of some test signal by at least ``MATERIAL`` (0.3 % of its range):
  near the noise floor the criterion above finds any small improvement significant;
* its values are physically plausible: inside their range, not at one of its bounds (where a
  fit that found no optimum stops), and by the hypothesis' own test
  (:attr:`Hypothesis.plausible`: a rate limit the recorded gate speed never reaches is no
  rate limit, a surge tank's period is within what the records show);
* a calibration of the base model (:attr:`Hypothesis.calibrates`: the turbine's
  characteristic) only when the plan's model is beyond its tolerance: where the methodology
  leaves the modelling open, every model differs from the unit by a few per cent.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import SimulationError
from ..plan.schema import Plan
from . import hypotheses as hyp
from .fit import correlation_length, fit_parameters, residuals, stack

BIC_MARGIN = 10.0
MIN_SHARE = 0.3
"""A cause removes at least this share of the misfit beyond the noise on the signals it
changes."""
CONSISTENCY = 0.3
"""Each identifying test's own estimate of a parameter is within this share of the joint
value (or three of its standard deviations)."""
MATERIAL = 0.003
"""A cause lowers the NRMSE of the changes of at least one test signal by this much (0.3 % of
its range): a finding within the noise is no finding."""
CV_TIE = 1e-3
"""A held-out test whose cost changes by less than this fraction is not counted."""
CHANGED = 0.02
"""A test signal a hypothesis changes: its cost moves by more than this share of it."""
GRID_POINTS = {1: 6, 2: 4, 3: 3}
"""Points per parameter of the global search's grid, by the hypothesis' parameter count."""
SCREEN = 0.05
"""A hypothesis whose best point of the grid removes less than this share of the misfit
beyond the noise is not fitted further."""


@dataclass
class Trial:
    """One hypothesis tried in one round of the selection.

    ``values`` are its fitted parameters; ``joint`` every selected cause's refitted with it
    (name -> values); ``reasons`` why it was not kept (empty when kept); ``per_test`` each
    identifying test's own estimate of its parameters; ``correlation`` its parameters'
    correlations with the selected causes' (``'a.x ~ b.y'`` -> coefficient).
    """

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
    reasons: list = field(default_factory=list)
    joint: dict = field(default_factory=dict)
    joint_uncertainty: dict = field(default_factory=dict)
    per_test: dict = field(default_factory=dict)
    correlation: dict = field(default_factory=dict)
    evaluations: int = 0


def information_criterion(cost: float, n_eff: float, k: int) -> float:
    return n_eff * math.log(max(cost, 1e-300) / n_eff) + k * math.log(n_eff)


def start_grid(h, plan) -> list[dict]:
    """The global search's starting points of hypothesis ``h``: its own start, then a grid
    over each parameter's physical range (geometric when the range spans a decade or more
    above zero, or the two decades below its top when it starts at zero),
    :data:`GRID_POINTS` per parameter (or the parameter's own ``grid_points``), end points
    excluded."""
    k = len(h.parameters)
    axes = []
    for p in h.parameters:
        n = p.grid_points or GRID_POINTS.get(k, 2)
        u = (np.arange(n) + 0.5) / n
        if p.lower > 0 and p.upper / p.lower >= 10:
            axes.append(p.lower * (p.upper / p.lower) ** u)
        elif p.lower == 0 and p.upper > 0:  # a size from nothing: two decades below the top
            axes.append(p.upper * 0.01 ** (1 - u))
        else:
            axes.append(p.lower + (p.upper - p.lower) * u)
    names = [p.name for p in h.parameters]
    grid = [h.start(plan)]
    grid += [dict(zip(names, map(float, point), strict=True)) for point in itertools.product(*axes)]
    return grid


EDGE = 0.01
"""A fitted value this close to a bound of its range (a share of the range, of its logarithm
where the grid is geometric) is at the bound."""


def _at_bound(p, value: float) -> bool:
    """Whether a fitted value sits at a bound of its parameter's range (a bound at zero, the
    size of nothing, is the hypothesis' absence, which the other tests judge)."""
    if p.lower > 0 and p.upper / p.lower >= 10:
        u = math.log(max(value, p.lower) / p.lower) / math.log(p.upper / p.lower)
        return u < EDGE or u > 1 - EDGE
    u = (value - p.lower) / (p.upper - p.lower)
    return (u < EDGE and p.lower != 0) or u > 1 - EDGE


def _keys(selected: dict, by_name: dict, h) -> list[tuple[str, object]]:
    """(hypothesis name, Parameter) of every selected cause, then of ``h``."""
    keys = [(name, p) for name in selected for p in by_name[name].parameters]
    return keys + [(h.name, p) for p in h.parameters]


def _builder(base: Plan, keys: list, by_name: dict, h):
    lib = list(by_name.values()) + ([h] if h.name not in by_name else [])

    def build(values: dict) -> Plan:
        fitted: dict = {}
        for name, p in keys:
            fitted.setdefault(name, {})[p.name] = values[f"{name}.{p.name}"]
        return hyp.apply_all(base, fitted, lib)

    return build


def _cost(res: dict) -> float:
    v = stack(res)
    return float(v @ v)


def _pair_costs(res: dict) -> dict:
    return {key: float(v @ v) / v.size for key, v in res.items()}


def _safe_residuals(ds, plan_or_none, tests=None):
    try:
        return residuals(ds, plan_or_none, tests)
    except (SimulationError, ValueError):
        return None


SHARED: dict = {}
"""The diagnosis' dataset, plans and library, for the jobs of :func:`try_job`."""


def try_job(args) -> Trial:
    selected, h, *rest = args
    sh = SHARED
    return try_hypothesis(sh["ds"], sh["plan"], sh["fast_plan"], selected, h, sh["by_name"], *rest)


def try_hypothesis(ds, plan, fast_plan, selected, h, by_name, rnd, current_res, fast_res, bic, k_total,
         n_eff, base_within=False) -> Trial:
    """Fit hypothesis ``h`` with the selected causes' parameters (see the module)."""
    keys = _keys(selected, by_name, h)
    labels = [f"{name}.{p.name}" for name, p in keys]
    own = [f"{h.name}.{p.name}" for p in h.parameters]
    lower = np.array([p.lower for _, p in keys])
    upper = np.array([p.upper for _, p in keys])
    fixed = {f"{name}.{k}": v for name, vals in selected.items() for k, v in vals.items()}
    build_fast = _builder(fast_plan, keys, by_name, h)
    build_fine = _builder(plan, keys, by_name, h)
    current_fast = hyp.apply_all(fast_plan, selected, by_name.values())
    evals = 0

    # 1. global search over the hypothesis' own range, the causes held at their values
    best_start, best_cost = None, math.inf
    for point in start_grid(h, current_fast):
        values = {**fixed, **{f"{h.name}.{k}": v for k, v in point.items()}}
        try:
            res = _safe_residuals(ds, build_fast(values))
        except ValueError:  # a value the plan refuses (an unstable setting)
            res = None
        evals += 1
        if res is not None and _cost(res) < best_cost:
            best_start, best_cost = values, _cost(res)
    if best_start is None:
        return Trial(h.name, rnd, h.start(plan), {}, math.inf, math.inf, math.inf, 0.0, 0, 0,
                     False, reasons=["no point of its range can be simulated"], evaluations=evals)

    # a hypothesis no point of whose range lowers the misfit by a share worth fitting is
    # not fitted further (its best point is what the ranking shows)
    current_cost = _cost(fast_res)
    # the misfit beyond the noise, pair by pair (a pair's floor is no misfit elsewhere)
    excess = sum(max(c - (ds.noise[key] / ds.scale[key]) ** 2, 0.0)
                 for key, c in _pair_costs(fast_res).items())
    if excess <= 0 or current_cost - best_cost < SCREEN * excess:
        # no point better than the current model removes nothing (not a negative share)
        share = max(current_cost - best_cost, 0.0) / excess if excess > 0 else 0.0
        ours = {k.split(".", 1)[1]: v for k, v in best_start.items() if k in own}
        why = (f"no point of its range removes {100 * SCREEN:.0f} % of the misfit beyond the "
               f"noise (the best {100 * share:.0f} %)" if excess > 0
               else "the misfit is the noise's: nothing to remove")
        return Trial(h.name, rnd, ours, {}, math.inf, math.inf, math.inf, float(share), 0, 0,
                     False, reasons=[why], joint={name: dict(v) for name, v in selected.items()},
                     evaluations=evals)

    # 2. local least squares over every parameter at the search step
    fit = fit_parameters(ds, build_fast, labels, list(lower), list(upper),
                         [best_start[k] for k in labels],
                         identified_by={k: h.identified_by for k in own})
    evals += fit.evaluations
    values = {k: fit.values[k] for k in labels}
    ours = {k.split(".", 1)[1]: values[k] for k in own}
    joint = {name: {p.name: values[f"{name}.{p.name}"] for n2, p in keys if n2 == name}
             for name in selected}

    # 3. the deciding figures at the plan's step
    reasons: list[str] = []
    try:
        fine_res = residuals(ds, build_fine(values))
    except (SimulationError, ValueError) as exc:
        return Trial(h.name, rnd, ours, {}, math.inf, math.inf, math.inf, 0.0, 0, 0, False,
                     fit.warnings, [f"cannot be simulated at the plan's step ({exc})"],
                     joint, evaluations=evals + 1)
    evals += 1
    cost = _cost(fine_res)
    k = k_total + len(h.parameters)
    new_bic = information_criterion(cost, n_eff, k)
    if not new_bic < bic - BIC_MARGIN:
        reasons.append(f"information criterion {new_bic - bic:+.1f} (needs < {-BIC_MARGIN:g})")

    # share of the misfit beyond the noise removed, on the test signals it changes
    before, after = _pair_costs(current_res), _pair_costs(fine_res)
    floor_pair = {key: (ds.noise[key] / ds.scale[key]) ** 2 for key in before}
    changed = [key for key in before if abs(after[key] - before[key]) > CHANGED * before[key]]
    excess = sum(max(before[key] - floor_pair[key], 0.0) for key in changed)
    share = (sum(before[key] - after[key] for key in changed) / excess) if excess > 0 else 0.0
    if share < MIN_SHARE:
        reasons.append(f"removes {100 * share:.0f} % of the misfit beyond the noise on the "
                       f"signals it changes (needs {100 * MIN_SHARE:.0f} %)")
    gained = max((math.sqrt(before[key]) - math.sqrt(max(after[key], 0.0)) for key in changed),
                 default=0.0)
    if gained < MATERIAL:
        reasons.append(f"lowers no signal's NRMSE by {100 * MATERIAL:.1g} % of its range "
                       f"(at most {100 * gained:.2g} %): within what the noise leaves")

    uncertainty = {k.split(".", 1)[1]: fit.uncertainty[k] for k in own}
    joint_unc = {name: {p.name: fit.uncertainty[f"{name}.{p.name}"] for n2, p in keys if n2 == name}
                 for name in selected}
    wins, n_cv, per_test, correlation = 0, 0, {}, {}
    if fit.jacobian is not None and not reasons:
        rows = ds.rows()
        x, r, jac = fit.x, fit.residual, fit.jacobian
        span = upper - lower
        own_idx = [labels.index(k) for k in own]
        # held-out tests: the Gauss-Newton step from the fit without that test's rows
        folds = []
        for held in ds.tests:
            train = np.ones(r.size, dtype=bool)
            train[rows[held]] = False
            step, *_ = np.linalg.lstsq(jac[train], -r[train], rcond=None)
            fold = lower + span * np.clip(x + step, 0.0, 1.0)
            folds.append(fold)
            b = {key: v for key, v in fast_res.items() if key[0] == held}
            a = _safe_residuals(ds, build_fast(dict(zip(labels, fold, strict=True))), [held])
            evals += 1
            if b is None:
                continue
            b2 = _cost(b)
            a2 = _cost(a) if a is not None else b2 + 1.0
            if abs(a2 - b2) <= CV_TIE * b2:
                continue
            n_cv += 1
            wins += int(a2 < b2)
        if len(ds.tests) > 1 and not (n_cv > 0 and wins > n_cv / 2):
            reasons.append(f"held-out tests: {wins} of {n_cv} improve")
        folds = np.array(folds)
        if folds.shape[0] > 1:
            jack = np.sqrt((folds.shape[0] - 1) / folds.shape[0]
                           * np.sum((folds - folds.mean(axis=0)) ** 2, axis=0))
            for i, key in enumerate(labels):
                name, pname = key.split(".", 1)
                target = uncertainty if name == h.name else joint_unc.get(name, {})
                u = target.get(pname)
                if u is not None and np.isfinite(u):
                    target[pname] = float(max(u, jack[i]))
        # each identifying test's own estimate of the hypothesis' parameters
        checked = {f"{h.name}.{p.name}" for p in h.parameters if p.consistent}
        for i in own_idx:
            if labels[i] not in checked:
                continue
            norms = {n: float(np.linalg.norm(jac[rows[n], i])) for n in ds.tests}
            top = max(norms.values()) if norms else 0.0
            name = labels[i].split(".", 1)[1]
            per_test[name] = {}
            for n, norm in norms.items():
                if top <= 0 or norm < 0.2 * top:
                    continue
                jr, rr = jac[rows[n]], r[rows[n]]
                # this test alone moves this parameter; the others held at the joint fit
                step = -(jr[:, i] @ rr) / (jr[:, i] @ jr[:, i])
                xi = float(np.clip(x[i] + step, 0.0, 1.0))
                sigma = math.sqrt(max(float(rr @ rr) / max(rr.size - 1, 1), 1e-300)
                                  * correlation_length(rr)) / float(np.linalg.norm(jr[:, i]))
                per_test[name][n] = (lower[i] + span[i] * xi, span[i] * sigma)
            joint_value = values[labels[i]]
            scale = max(abs(joint_value), 1e-3 * span[i])
            off = [n for n, (v, s) in per_test[name].items()
                   if abs(v - joint_value) > max(CONSISTENCY * scale, 3 * s)]
            if len(per_test[name]) > 1 and len(off) > len(per_test[name]) / 3:
                listing = ", ".join(f"#{n}: {per_test[name][n][0]:.3g}" for n in sorted(per_test[name]))
                reasons.append(f"{name} differs from test to test ({listing}; joint "
                               f"{joint_value:.3g})")
        # correlations with the selected causes' parameters
        try:
            cov = np.linalg.pinv(jac.T @ jac)
            d = np.sqrt(np.abs(np.diag(cov)))
            for i in own_idx:
                for j, key in enumerate(labels):
                    if key in own or d[i] == 0 or d[j] == 0:
                        continue
                    correlation[f"{labels[i]} ~ {key}"] = float(cov[i, j] / (d[i] * d[j]))
        except np.linalg.LinAlgError:
            pass
    if not reasons:
        edge = [p.name for p in h.parameters if not p.edge_ok and _at_bound(p, ours[p.name])]
        if edge:
            reasons.append(f"{', '.join(edge)} at the edge of its physical range: the fit "
                           "found no value inside it")
    if h.calibrates and base_within and not reasons:
        reasons.append(f"a calibration of {h.calibrates}: the plan's model is within its "
                       "tolerance, where the modelling choices leave room")
    if h.plausible is not None and not reasons:
        why = h.plausible(plan, ds.traces, ours, ds.tests)
        if why:
            reasons.append(why)
    return Trial(h.name, rnd, ours, uncertainty, cost, new_bic, new_bic - bic, float(share),
                 wins, n_cv, not reasons, fit.warnings, reasons, joint, joint_unc,
                 {k: {n: v for n, (v, _) in d.items()} for k, d in per_test.items()},
                 correlation, evals)
