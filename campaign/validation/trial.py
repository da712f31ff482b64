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
failed). The first are the fit's:

* its information criterion improves on the current model's by more than ``BIC_MARGIN``
  (``n ln(cost) + k ln(n)``, ``n`` the residual's independent samples);
* it removes at least ``MIN_SHARE`` of the misfit beyond the noise *on the test signals it
  changes* (a remainder elsewhere, that no hypothesis explains, does not count against it);
* held-out tests agree: fitted without one test, it still lowers that test's residual for
  at least half of the tests it changes, and their cost falls in all;
* its parameters agree across the tests that identify them (no more than half of those
  tests' own estimates farther than ``CONSISTENCY`` from the joint value, or three of their
  standard deviations): a stand-in that absorbs a mismatch of the base model fits each test
  with another value (a nonlinear effect, a backlash, is seen too faintly by some tests for
  their linearised estimates);
* it lowers the NRMSE of some test signal by at least ``MATERIAL`` (0.3 % of its range);
* its values are inside their range, not at one of its bounds (where a fit that found no
  optimum stops); a calibration of the base model (:attr:`Hypothesis.calibrates`) only when
  the plan's model is beyond its tolerance.

Then the statistician's, which make the diagnosis a test with a low false-discovery rate on
units whose conventions the nameplate does not state (:mod:`campaign.validation.conventions`):

* **significance**: a parameter is away from its neutral value (where the hypothesis is
  absent) by at least ``Z_SIGNIFICANT`` honest standard uncertainties. The honest
  uncertainty is the sandwich estimate of the structured residual
  (:func:`~campaign.validation.fit.hac_covariance`), widened by the held-out tests'
  spread, with the modelling conventions integrated out as nuisance parameters of one
  standard deviation each (:func:`~campaign.validation.conventions.marginal`) and
  ``PRIOR_SHARE`` of their prior spread added; the value judged is the one corrected for
  the conventions the data support (the uncertainty reported adds the whole spread);
* **not a convention**: it beats the modelling conventions that best explain the current
  model's misfit together (each within its plausible range, charged its prior
  improbability) by the information criterion's margin;
* **plausible**: by the hypothesis' own test on that corrected value
  (:attr:`Hypothesis.plausible`: a rate limit the recorded gate speed never reaches is no
  rate limit, a surge tank's period is within what the records show);
* **material**: the model with it and without it differ by at least ``MATERIAL_TOLERANCE``
  of some judged figure's tolerance (:func:`~campaign.validation.tolerance.effect`);
* **not contradicted**: a cause that delays a signal (:attr:`Hypothesis.delays`) is refused
  where the measured signal leads the model's in most step tests.

After each round the causes found before are judged again beside the new one, and dropped
when they are no longer needed (:func:`campaign.validation.diagnose._backward`).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import SimulationError
from ..plan.schema import Plan
from . import hypotheses as hyp
from . import tolerance as tol
from .fit import correlation_length, fit_parameters, residuals, stack
from .replay import replay

BIC_MARGIN = 10.0
MIN_SHARE = 0.1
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
    significance: float | None = None
    """The largest distance of a parameter from its neutral value, in honest uncertainties."""
    effect_share: float | None = None
    """The cause's largest change of a judged figure, as a share of its tolerance."""
    conventions: dict = field(default_factory=dict)
    """Its parameters as each convention, moved by its standard deviation, moves them
    (convention -> values)."""
    convention_amounts: dict = field(default_factory=dict)
    """The conventions' amounts the data support, in standard deviations (name -> amount)."""
    corrected: dict = field(default_factory=dict)
    """Its parameters with those conventions in the model (linearised)."""
    corrections: dict = field(default_factory=dict)
    """Every fitted parameter's correction for those conventions (label -> change)."""


def information_criterion(cost: float, n_eff: float, k: int) -> float:
    return n_eff * math.log(max(cost, 1e-300) / n_eff) + k * math.log(n_eff)


def start_grid(h, plan, ds=None) -> list[dict]:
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
    if ds is not None and h.seeds is not None:  # the recordings' own starting points
        for seed in h.seeds(plan, ds.traces, ds.tests):
            grid.append({p.name: float(np.clip(seed.get(p.name, grid[0][p.name]), p.lower,
                                               p.upper)) for p in h.parameters})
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
         n_eff, base_within=False, null=None) -> Trial:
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
    for point in start_grid(h, current_fast, ds):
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
    held_gain = 0.0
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
            held_gain += b2 - a2
        if len(ds.tests) > 1 and not (n_cv > 0 and wins >= n_cv / 2 and held_gain > 0):
            reasons.append(f"held-out tests: {wins} of {n_cv} improve"
                           + ("" if held_gain > 0 else ", and their cost rises in all"))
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
            if len(per_test[name]) > 1 and len(off) > len(per_test[name]) / 2:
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
    significance, effect_share, moves, amounts, corrected = None, None, {}, {}, {}
    ours_corrected: dict = {}
    if not reasons and fit.jacobian is not None:
        # the honest uncertainty: the fit's with the modelling conventions integrated out,
        # and the value once the conventions the data support are in the model
        moves, columns = convention_moves(ds, fast_plan, keys, by_name, h, labels, values, fit)
        evals += len(moves)
        fit_unc = {k.split(".", 1)[1]: fit.uncertainty[k] for k in own}
        if columns:
            corrected, marg, amounts = _with_conventions(fit, keys, labels, own, uncertainty,
                                                         joint_unc, columns)
            ours_corrected = {k.split(".", 1)[1]: v for k, v in corrected.items() if k in own}
            for key in labels:
                name, pname = key.split(".", 1)
                target = uncertainty if name == h.name else joint_unc.get(name, {})
                u = target.get(pname)
                if u is not None and np.isfinite(u):
                    target[pname] = float(max(u, marg[key]))
        # and the conventions' prior spread (what each, moved by one standard deviation,
        # moves the value by) in quadrature: a real unit's conventions are the family's only
        # approximately, and the data's evidence about them is only as good
        judged = dict(uncertainty)
        for key in labels:
            spread = math.sqrt(sum((m[key] - values[key]) ** 2 for m in moves.values()))
            name, pname = key.split(".", 1)
            target = uncertainty if name == h.name else joint_unc.get(name, {})
            u = target.get(pname)
            if u is not None and np.isfinite(u):
                if name == h.name:
                    judged[pname] = float(math.hypot(u, PRIOR_SHARE * spread))
                target[pname] = float(math.hypot(u, spread))
        significance, why = _significance(h, plan, ours, ours_corrected or ours, fit_unc,
                                          judged, moves, amounts)
        if why:
            reasons.append(why)
    if h.plausible is not None and not reasons:
        # judged on the estimate of the unit's value (the conventions the data support in)
        why = h.plausible(plan, ds.traces, ours_corrected or ours, ds.tests)
        if why:
            reasons.append(why)
    if not reasons and null and null.get("amounts"):
        # the cause with the conventions the data support beside it, against the conventions
        # that best explain the misfit without it, each charged its prior improbability
        delta, n = _against_conventions(ds, fast_plan, keys, by_name, h, values, corrected,
                                        amounts, null, n_eff, build_fast)
        evals += n
        if delta is not None and delta < BIC_MARGIN:
            from .conventions import CONVENTIONS

            said = {c.name: c for c in CONVENTIONS}
            top = sorted(null["amounts"].items(),
                         key=lambda kv: -abs(kv[1]) / said[kv[0]].std)[:3]
            words = ", ".join(said[n].said(a) for n, a in top)
            reasons.append(
                f"not distinguishable from a modelling convention: the conventions that best "
                f"explain the misfit ({words}) explain it about as well (information "
                f"criterion {-delta:+.1f} with it beside them, needs < {-BIC_MARGIN:g})")
    if not reasons:
        sims_with = _sims(ds, build_fast(values))
        sims_without = _sims(ds, current_fast)
        evals += 2
        if sims_with is None or sims_without is None:
            reasons.append("cannot be simulated at the search step")
        else:
            eff = tol.effect(plan, ds.traces, sims_with, sims_without, ds.tests)
            effect_share = eff.share
            if eff.share < MATERIAL_TOLERANCE:
                reasons.append(
                    f"changes no judged figure by {100 * MATERIAL_TOLERANCE:.0f} % of its "
                    f"tolerance (at most {100 * eff.share:.0f} %, {eff.figure} of {eff.signal} "
                    f"in Test #{eff.test}): it does not matter at the engineering scale")
            elif h.delays:
                why = _contradicted(h, plan, ds, sims_without)
                if why:
                    reasons.append(why)
    return Trial(h.name, rnd, ours, uncertainty, cost, new_bic, new_bic - bic, float(share),
                 wins, n_cv, not reasons, fit.warnings, reasons, joint, joint_unc,
                 {k: {n: v for n, (v, _) in d.items()} for k, d in per_test.items()},
                 correlation, evals, significance, effect_share,
                 {c: {k.split(".", 1)[1]: v for k, v in m.items() if k in own}
                  for c, m in moves.items()}, amounts, ours_corrected,
                 {k: v - values[k] for k, v in corrected.items()})


Z_SIGNIFICANT = 3.0
"""A cause's parameter is away from its neutral value by at least this many of its honest
standard uncertainties (the fit's, the conventions' and the systematic ones together)."""
PRIOR_SHARE = 0.5
"""The share of the conventions' prior spread (what each, moved by one standard deviation,
moves a value by) that the significance counts beside the marginal uncertainty; the
uncertainty reported counts all of it. Linearised moves of conventions the data determine
overstate it; the share is set on the fleet of independent plants
(``benchmarks/diagnosis_power.py``) so that the false-discovery rate stays within 2 % while
the reported 95 % intervals hold the hidden value in at least 90 % of its plants."""
MATERIAL_TOLERANCE = 0.25
"""A cause changes some judged figure (a transient or steady error, the largest error, an
initial level) by at least this share of its tolerance."""


def convention_moves(ds, fast_plan, keys, by_name, h, labels, values, fit):
    """Each convention moved by its standard deviation (:mod:`.conventions`): the fit's
    parameters as a Gauss-Newton step from the fit moves them (convention -> label ->
    value), and the residual's change (convention -> column), the convention's column of
    the nuisance Jacobian."""
    from .conventions import CONVENTIONS, refitted, with_causes

    lower = np.array([p.lower for _, p in keys])
    span = np.array([p.upper for _, p in keys]) - lower
    moves, columns = {}, {}
    for conv in CONVENTIONS:
        try:
            ds_k, model = with_causes(ds, fast_plan, conv, conv.std,
                                      lambda p: _builder(p, keys, by_name, h)(values))
            res = _safe_residuals(ds_k, model)
        except ValueError:  # an amount the plan refuses
            res = None
        if res is None:
            continue
        r_k = stack(res)
        # the linear sensitivity, not clipped at the range's bounds: a value at a bound
        # (a share of 1) moves as much as any other, in whichever direction
        moved = lower + span * (fit.x + refitted(fit.jacobian, fit.residual, r_k))
        moves[conv.name] = dict(zip(labels, map(float, moved), strict=True))
        columns[conv.name] = r_k - fit.residual
    return moves, columns


def _with_conventions(fit, keys, labels, own, uncertainty, joint_unc, columns):
    """The fit with the conventions as nuisance parameters (:func:`.conventions.marginal`):
    every parameter's corrected value and its marginal uncertainty (label -> value, label ->
    std) and the conventions' posterior amounts (name -> standard deviations, those of the
    hypothesis' first parameter's solve).

    The residual's honest variance per unit of ``J^T J`` is the one each parameter's own fit
    uncertainty implies (structured residuals, held-out tests counted); each parameter is
    corrected and integrated with its own, so that a poorly identified shape parameter (a
    resonance's damping) does not inflate another's."""
    from .conventions import marginal

    lower = np.array([p.lower for _, p in keys])
    span = np.array([p.upper for _, p in keys]) - lower
    jac = fit.jacobian
    inv = np.linalg.pinv(jac.T @ jac)
    plain = float(fit.residual @ fit.residual) / max(fit.residual.size - len(labels), 1)
    names = list(columns)
    nuisance = np.column_stack([columns[n] for n in names])
    corrected, marg, post = {}, {}, None
    for i, key in enumerate(labels):
        name, pname = key.split(".", 1)
        u = (uncertainty if key in own else joint_unc.get(name, {})).get(pname)
        scale = ((u / span[i]) ** 2 / inv[i, i] if u is not None and np.isfinite(u)
                 and inv[i, i] > 0 else plain)
        step, cov, amounts = marginal(jac, fit.residual, nuisance, max(scale, 1e-300))
        corrected[key] = float(lower[i] + span[i] * np.clip(fit.x[i] + step[i], 0.0, 1.0))
        marg[key] = float(span[i] * math.sqrt(max(cov[i, i], 0.0)))
        if post is None and key in own:
            post = dict(zip(names, map(float, amounts), strict=True))
    return corrected, marg, post or {}


def _against_conventions(ds, fast_plan, keys, by_name, h, values, corrected, amounts, null,
                         n_eff, build_fast):
    """The information criterion's gain of a cause over the conventions alone: ``(delta,
    evaluations)`` (``delta`` None when it cannot be computed).

    The conventions alone are ``null`` (:func:`campaign.validation.diagnose._conventions_null`:
    their amounts, the current model's cost with them and their penalty, the sum of their
    squared amounts in standard deviations). With the cause, the better of the cause alone
    (its search-step cost, no penalty) and the cause corrected with the conventions the data
    support beside it (``amounts`` in standard deviations, realised)."""
    from .conventions import CONVENTIONS, combined

    stds = {c.name: c.std for c in CONVENTIONS}
    evals = 0
    res = _safe_residuals(ds, build_fast(values))
    evals += 1
    if res is None:
        return None, evals
    ic_alt = n_eff * math.log(max(_cost(res), 1e-300))
    moved = {k: a * stds[k] for k, a in (amounts or {}).items() if abs(a) > 1e-3}
    if moved and corrected:
        try:
            ds_c, model = combined(ds, fast_plan, moved,
                                   lambda p: _builder(p, keys, by_name, h)(corrected))
            res_c = _safe_residuals(ds_c, model)
        except ValueError:
            res_c = None
        evals += 1
        if res_c is not None:
            ic_alt = min(ic_alt, n_eff * math.log(max(_cost(res_c), 1e-300))
                         + sum(a * a for k, a in amounts.items() if k in moved))
    ic_null = n_eff * math.log(max(null["cost"], 1e-300)) + null["penalty"]
    return ic_null - ic_alt - len(h.parameters) * math.log(n_eff), evals


def _significance(h, plan, values: dict, corrected: dict, fit_unc: dict, unc: dict,
                  moves: dict, amounts: dict):
    """(the largest of the parameters' distances from their neutral values in honest
    uncertainties, why the cause is not significant or None).

    The distance is the corrected value's (the conventions the data support in the model)
    in the marginal uncertainty (the conventions integrated out); a cause that is
    significant on its fit alone but not so is not distinguishable from a convention."""
    from .conventions import CONVENTIONS

    rows = []
    for p in h.parameters:
        neutral = p.neutral_value(plan)
        if neutral is None:
            continue
        u, u_fit = unc.get(p.name), fit_unc.get(p.name)
        d = abs(corrected[p.name] - neutral)
        z = d / u if u is not None and np.isfinite(u) and u > 0 else 0.0
        d_fit = abs(values[p.name] - neutral)
        z_fit = d_fit / u_fit if u_fit is not None and np.isfinite(u_fit) and u_fit > 0 else 0.0
        rows.append((z, z_fit, p, neutral, u))
    if not rows:
        return None, None
    z, z_fit, p, neutral, u = max(rows, key=lambda r: r[0])
    if z >= Z_SIGNIFICANT:
        return float(z), None
    shown = f"{u:.2g}" if u is not None and np.isfinite(u) else "unknown"
    if z_fit >= Z_SIGNIFICANT and moves:
        said = {c.name: c for c in CONVENTIONS}
        key = f"{h.name}.{p.name}"
        # the conventions that move it most, with the amounts the data support
        pull = sorted(((abs(m[key] - values[p.name]) * max(abs(amounts.get(c, 0.0)), 1.0), c)
                       for c, m in moves.items() if key in m), reverse=True)[:2]
        words = " and ".join(said[c].said(said[c].std * amounts.get(c, 1.0)) for _, c in pull)
        return float(z), (
            f"not distinguishable from a modelling convention: {p.name} = "
            f"{values[p.name]:.3g} on its fit, {corrected[p.name]:.3g} +/- {shown} with the "
            f"conventions the data allow ({words} move it most): {z:.1f} uncertainties from "
            f"{neutral:.3g} (needs {Z_SIGNIFICANT:g})")
    return float(z), (f"{p.name} = {corrected[p.name]:.3g} +/- {shown} is {z:.1f} "
                      f"uncertainties from {neutral:.3g} (needs {Z_SIGNIFICANT:g}): not "
                      "significant")


def _sims(ds, plan) -> dict | None:
    try:
        return {n: replay(plan, plan.test(n), ds.traces[n]) for n in ds.tests}
    except (SimulationError, ValueError):
        return None


def _contradicted(h, plan, ds, sims_without) -> str | None:
    """Why a cause that delays signals contradicts the records (the measured signal leads
    the model's in most of the step tests that show it), or None."""
    from .compare import lag_s

    leads = {}
    for sig in h.delays:
        for n in ds.tests:
            test, tr = plan.test(n), ds.traces[n]
            if sig not in tr.signals or not hyp.base.step_like(test):
                continue
            t = np.asarray(tr.time_s)
            lag = lag_s(t, tr.signals[sig], sims_without[n].signals[sig], test.start_s,
                        max_lag_s=1.0, window_s=30.0)
            if np.isfinite(lag):
                leads[(n, sig)] = lag
    if not leads:
        return None
    dt = float(np.median(np.diff(np.asarray(ds.traces[ds.tests[0]].time_s))))
    ahead = {k: v for k, v in leads.items() if v < -dt}
    if len(ahead) * 2 <= len(leads):
        return None
    (n, sig), lag = min(ahead.items(), key=lambda kv: kv[1])
    return (f"the measured {sig} leads the model's by {-lag:.2g} s in Test #{n} "
            f"({len(ahead)} of {len(leads)} step tests): no delay explains a lead")


def criteria() -> list[str]:
    """The rules a hypothesis must meet to be named a cause, in words with their figures (the
    report's validation chapter and README state them)."""
    from .conventions import CONVENTIONS

    conventions = ", ".join(c.said(c.std) for c in CONVENTIONS)
    return [
        f"Its information criterion (BIC, on the residual's independent samples) improves by "
        f"more than {BIC_MARGIN:g}, it removes at least {100 * MIN_SHARE:.0f} % of the misfit "
        f"beyond the noise on the signals it changes, and it lowers one signal's NRMSE by "
        f"{100 * MATERIAL:.1g} % of its range.",
        "Leaving each test out in turn, it still improves the test left out for at least half "
        "of them, and their cost falls in all; each test that identifies its parameters gives "
        f"about the same value (within {100 * CONSISTENCY:.0f} % or three of its standard "
        "deviations, for at least half of them); its value is inside its physical range, "
        "not at a bound.",
        f"It is significant: one of its parameters is at least {Z_SIGNIFICANT:g} honest "
        "standard uncertainties from its neutral value (where the cause is absent). The honest "
        "uncertainty is the sandwich estimate of the structured residual (a Bartlett window "
        "of ten correlation lengths), widened by the spread of the tests left out, with the "
        "modelling conventions a nameplate does not state integrated out as nuisance "
        f"parameters of one standard deviation each ({conventions}); the value judged is "
        "the one corrected for the conventions the data support, and the uncertainty judged "
        f"adds, in quadrature, {100 * PRIOR_SHARE:.0f} % of what each convention moved by one "
        "standard deviation moves the value by (a real unit's conventions are only "
        "approximately the family's; the share is set on a fleet of independent plants so "
        "that the false-discovery rate stays within 2 %). The uncertainty reported adds all "
        "of it.",
        "It is not a modelling convention: with the conventions the data support beside it, "
        "it beats the conventions that best explain the misfit without it (each within its "
        "plausible range and charged its prior improbability) by the information "
        f"criterion's margin of {BIC_MARGIN:g}.",
        "It is physically plausible by its own test, on the corrected value (a rate limit the "
        "recorded gate speed reaches and never exceeds, a surge period the records hold).",
        f"It matters at the engineering scale: the model with it and without it differ by at "
        f"least {100 * MATERIAL_TOLERANCE:.0f} % of the tolerance of some judged figure "
        "(transient or steady error, largest error, initial level) of some test signal.",
        "Its evidence does not contradict the data: a cause that delays a signal (a "
        "transducer lag, a dead time) is refused where the measured signal leads the model's "
        "in most step tests.",
        "A calibration of the base model (the turbine's characteristic, the grid) is named "
        "only where the plan's model is beyond its tolerance.",
        "After each round the causes found before are judged again beside the new one, "
        "refitted: one that the others no longer need (by the information criterion or the "
        "engineering scale) is dropped.",
    ]
