"""The modelling conventions a unit's data cannot tell apart from a cause.

Every real unit differs from the plan's model in choices that its nameplate does not state:
how its distributing valve saturates, the time constants of its transducers and of the
recorder's input filters, how each recorded channel is aligned with the injected signal, how
its efficiency follows the head, how the zero of a transducer drifts over a record, the
damping of its electromechanical mode. Such a difference leaves a structured misfit that a
hypothesis of the library can absorb: a 40 ms filter on the recorded PID output reads as a
frequency measurement delay of 30-40 ms, a 50 ms lag of the recorded power as an elastic
penstock whose resonance adds phase at a few hertz.

:data:`CONVENTIONS` lists them, each with an ``amount`` in its own unit: its standard
deviation across units (``std``) and the plausible range it is searched over
(``amounts``). The diagnosis uses them twice for every cause that clears its other criteria:

* as *competing explanations*: each convention alone, at the best of its plausible amounts,
  on the plan's model (with the causes found before); a convention that removes most of the
  misfit the cause removes, on the signals the cause changes, makes the cause "not
  distinguishable from a modelling convention";
* as *uncertainty*: the cause refitted with each convention moved by its standard deviation
  (:func:`refitted`, a Gauss-Newton step from the fit); the quadrature sum of the moves is the
  cause's convention uncertainty, part of its honest uncertainty.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..plan.schema import Plan
from ..procedures import procedure
from ..trace import Trace

SMOOTH_VALVE_POINTS = 41
"""Points of the smooth valve's table (:func:`smooth_valve`)."""


@dataclass(frozen=True)
class Convention:
    """One modelling convention (see the module) and how an ``amount`` of it is applied.

    ``plan(plan, amount)`` gives the plan's model with it; ``recorder_lag`` names the signal
    a recorder's filter of ``amount`` seconds lags before it is compared;
    ``input_late`` moves the recorded injected signal ``amount`` samples later against the
    other channels (the responses recorded that much later than the injection); ``drift``
    compares each signal's changes with a linear drift of its zero removed, up to ``amount``
    pu of the signal over the record.
    ``description`` is said with the amount (``{amount}`` in it).
    """

    name: str
    description: str
    std: float
    amounts: tuple[float, ...]
    plan: Callable | None = None
    recorder_lag: str = ""
    input_late: bool = False
    drift: bool = False
    after_causes: bool = False
    """Applied to the model with the causes in it, not before them: a convention that
    shapes what a cause sets (the valve's saturation at the cause's rate limit)."""

    @property
    def switch(self) -> bool:
        """A convention that is on or off (its only amount is 1), not a continuous amount."""
        return self.amounts == (1.0,) and self.std == 1.0

    def said(self, amount: float) -> str:
        return self.description.format(amount=amount, ms=1000 * amount, pct=100 * amount)


def _with(section: str, key: str, how: str):
    """``plan(plan, amount)`` changing ``section.key`` by ``amount``: added (``'add'``), or
    as a share (``'scale'``: times ``1 + amount``)."""

    def apply(plan: Plan, amount: float) -> Plan:
        from .hypotheses.base import with_values

        old = getattr(getattr(plan, section), key)
        new = old + amount if how == "add" else old * (1.0 + amount)
        return with_values(plan, section, **{key: new})

    return apply


def _water_starting_time(plan: Plan, amount: float) -> Plan:
    from .hypotheses import set_plan_values

    return set_plan_values(plan, {"water_starting_time_s": (1.0 + amount) * plan.unit.tw_s})


def smooth_valve(plan: Plan, amount: float = 1.0) -> Plan:
    """The servomotor's speed saturating smoothly (``r tanh(v / r)``, each direction with its
    rate) instead of following the valve linearly up to the rate limit."""
    from .hypotheses.base import with_values

    s = plan.servo
    r_open, r_close = s.opening_rate_pu_per_s, s.closing_rate_pu_per_s
    u = np.linspace(-1.0, 1.0, SMOOTH_VALVE_POINTS)
    opening = np.where(u < 0, 4.0 * r_close * u, 4.0 * r_open * u)
    speed = np.where(u < 0, r_close * np.tanh(opening / r_close), r_open * np.tanh(opening / r_open))
    curve = {"opening_pu": [float(x) for x in opening], "speed_pu_per_s": [float(x) for x in speed]}
    return with_values(plan, "servo", valve_characteristic=curve)


CONVENTIONS: tuple[Convention, ...] = (
    Convention("alignment", "the responses recorded {amount:g} sample(s) later than the "
               "injection", 1.0, (1.0, 2.0), input_late=True),
    Convention("frequency_transducer", "the frequency transducer {ms:.0f} ms slower", 0.015,
               (0.015, 0.03, 0.05), _with("governor", "frequency_transducer_s", "add")),
    Convention("power_filter", "the recorded power through a {ms:.0f} ms filter", 0.02,
               (0.02, 0.04, 0.06), recorder_lag="TU_pelec"),
    Convention("pid_output_filter", "the recorded PID output through a {ms:.0f} ms filter",
               0.02, (0.02, 0.04, 0.06), recorder_lag="pid_out"),
    Convention("stroke_filter", "the recorded stroke through a {ms:.0f} ms filter", 0.02,
               (0.02, 0.04, 0.06), recorder_lag="gate"),
    Convention("head_filter", "the recorded head through a {ms:.0f} ms filter", 0.02,
               (0.02, 0.04, 0.06), recorder_lag="head"),
    Convention("valve_dynamics", "the distributing valve's time constant {pct:+.0f} %", 0.25,
               (-0.3, 0.3, 0.6), _with("servo", "valve_time_constant_s", "scale")),
    Convention("valve_saturation", "the valve's speed saturating smoothly", 1.0, (1.0,),
               smooth_valve, after_causes=True),
    Convention("head_law", "the power's head exponent {amount:+.2f} (the similarity law)", 0.15,
               (-0.3, 0.3), _with("unit", "power_head_exponent", "add")),
    Convention("grid", "the grid's reactance {pct:+.0f} %", 0.1, (-0.15, 0.2),
               _with("grid", "reactance_pu", "scale")),
    Convention("grid_damping", "the electromechanical mode's damping {pct:+.0f} %", 0.25,
               (-0.4, 0.6), _with("grid", "damping_pu", "scale")),
    Convention("inertia", "the rotor's inertia {pct:+.0f} %", 0.03, (-0.05, 0.05),
               _with("unit", "inertia_constant_s", "scale")),
    Convention("reactance", "the generator's Xq {pct:+.0f} %", 0.05, (-0.08, 0.08),
               _with("unit", "xq_pu", "scale")),
    Convention("water_starting_time", "the water starting time {pct:+.0f} % of the drawings'",
               0.04, (-0.06, 0.06), _water_starting_time),
    Convention("head_loss", "the head loss {pct:+.0f} %", 0.1, (-0.15, 0.15),
               _with("unit", "head_loss_at_rated_flow_m", "scale")),
    Convention("drift", "each transducer's zero drifting by up to {amount:.2g} pu over a "
               "record", 0.0005, (0.0005, 0.001), drift=True),
)
"""The conventions every cause is weighed against (see the module)."""


def variant(ds, plan: Plan, convention: Convention, amount: float):
    """The dataset and the plan with ``amount`` of ``convention``; raises ``ValueError`` for
    an amount the plan refuses."""
    if convention.plan is not None:
        return ds, convention.plan(plan, amount)
    if convention.recorder_lag:
        lags = dict(ds.recorder_lag_s)
        lags[convention.recorder_lag] = lags.get(convention.recorder_lag, 0.0) + amount
        return dataclasses.replace(ds, recorder_lag_s=lags), plan
    if convention.input_late:
        return dataclasses.replace(ds, traces=input_late(ds.plan, ds.traces,
                                                         int(round(amount)))), plan
    return dataclasses.replace(ds, drift_pu=amount), plan


def with_causes(ds, base: Plan, convention: Convention, amount: float, causes):
    """The dataset and the model with ``amount`` of ``convention`` and the causes
    ``causes(plan) -> plan``, in the convention's order (:attr:`Convention.after_causes`)."""
    if convention.after_causes:
        ds_k, plan = variant(ds, causes(base), convention, amount)
        return ds_k, plan
    ds_k, plan = variant(ds, base, convention, amount)
    return ds_k, causes(plan)


def input_late(plan: Plan, traces: dict, samples: int) -> dict:
    """The traces with each test's recorded injected signal ``samples`` later (its first
    value held before), the other channels as recorded."""
    if samples <= 0:
        return traces
    out = {}
    for n, tr in traces.items():
        test = plan.test(n)
        name = procedure(test.disturbance).replayed_by(test.disturbance).signal
        signals = dict(tr.signals)
        if name in signals:
            y = np.asarray(signals[name], dtype=float)
            signals[name] = np.concatenate([np.full(samples, y[0]), y[:-samples]])
        out[n] = Trace(tr.time_s, signals)
    return out


def recorder_lag(y: np.ndarray, tau_s: float, dt_s: float) -> np.ndarray:
    """``y`` through a first-order lag of ``tau_s`` (exact for a signal linear between its
    samples ``dt_s`` apart), from its first value's steady state."""
    if tau_s <= 0:
        return y
    from scipy.signal import lfilter

    a = math.exp(-dt_s / tau_s)
    r = tau_s / dt_s
    b0 = 1.0 - r * (1.0 - a)
    b1 = r * (1.0 - a) - a
    return lfilter([b0, b1], [1.0, -a], y - y[0]) + y[0]


def refitted(jacobian: np.ndarray, residual: np.ndarray, alternative: np.ndarray) -> np.ndarray:
    """The Gauss-Newton step of the fitted parameters (in the fit's scaled coordinates) when
    the residual at the fit moves from ``residual`` to ``alternative`` (the same parameters
    under another convention): ``-pinv(J) (r_k - r)``."""
    step, *_ = np.linalg.lstsq(jacobian, -(alternative - residual), rcond=None)
    return step


def marginal(jacobian: np.ndarray, residual: np.ndarray, columns: np.ndarray,
             scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The fit's parameters with the conventions as nuisance parameters, linearised.

    Each convention ``k`` is a nuisance amount ``u_k`` in its standard deviations, with a
    prior N(0, 1); its column of ``columns`` is the residual's change for ``u_k = 1``. With
    ``J = [jacobian, columns]`` and the residual's variance ``scale`` per unit of ``J^T J``
    (the honest one, structured residuals counted), the posterior precision is
    ``A = J^T J / scale + diag(0, ..., 0, 1, ..., 1)``.

    Returns ``(step, covariance, amounts)``: the Gauss-Newton step of the parameters (in
    the fit's scaled coordinates) once the conventions the data support are in the model,
    their marginal covariance (the conventions integrated out: the parameters' honest
    covariance), and the conventions' posterior amounts [standard deviations].
    """
    k = jacobian.shape[1]
    m = columns.shape[1]
    j = np.hstack([jacobian, columns])
    a = j.T @ j / scale
    a[k:, k:] += np.eye(m)
    cov = np.linalg.pinv(a)
    g = j.T @ residual / scale
    step = -cov @ g
    return step[:k], cov[:k, :k], step[k:]


def bounds(convention: Convention) -> tuple[float, float]:
    """The plausible range of a convention's amount (its searched amounts, and none), in its
    own unit."""
    lo, hi = min(0.0, *convention.amounts), max(0.0, *convention.amounts)
    return lo, hi


def combined(ds, base: Plan, amounts: dict, causes):
    """The dataset and the model with several conventions at once (name -> amount, in each
    one's unit) and the causes ``causes(plan) -> plan``: the plan's conventions applied in
    turn, before or after the causes as each says, the recorder's lags added, the
    injection's lateness rounded to whole samples, the largest drift."""
    by_name = {c.name: c for c in CONVENTIONS}
    before = [(by_name[n], a) for n, a in amounts.items()
              if by_name[n].plan is not None and not by_name[n].after_causes and a]
    after = [(by_name[n], a) for n, a in amounts.items()
             if by_name[n].plan is not None and by_name[n].after_causes and a >= 0.5]
    plan = base
    for c, a in before:
        plan = c.plan(plan, a)
    plan = causes(plan)
    for c, _ in after:  # a discrete convention: on or off
        plan = c.plan(plan, 1.0)
    lags = dict(ds.recorder_lag_s)
    late, drift = 0, ds.drift_pu
    for n, a in amounts.items():
        c = by_name[n]
        if c.recorder_lag and a > 0:
            lags[c.recorder_lag] = lags.get(c.recorder_lag, 0.0) + a
        elif c.input_late:
            late = max(late, int(round(a)))
        elif c.drift:
            drift = max(drift, abs(a))
    traces = input_late(ds.plan, ds.traces, late) if late else ds.traces
    return dataclasses.replace(ds, traces=traces, recorder_lag_s=lags, drift_pu=drift), plan


def best_combination(columns: dict, residual: np.ndarray, scale: float) -> dict:
    """The conventions the data support together, each within its plausible range
    (:func:`bounds`), linearised: the most probable amounts (each a priori normal with its
    standard deviation) given the residual, whose variance per sample is ``scale``.

    Bounded least squares of ``[C / s; I] u = [-r / s; 0]`` over the amounts ``u`` in
    standard deviations, ``C`` the columns (each the residual's change for one standard
    deviation of its convention): several conventions at the ends of their ranges at once
    are as improbable as they are. Returns name -> amount in the convention's unit (only
    those the data move)."""
    from scipy.optimize import lsq_linear

    by_name = {c.name: c for c in CONVENTIONS}
    names = list(columns)
    if not names:
        return {}
    s = math.sqrt(max(scale, 1e-300))
    a = np.vstack([np.column_stack([columns[n] for n in names]) / s, np.eye(len(names))])
    b = np.concatenate([-residual / s, np.zeros(len(names))])
    lo = np.array([bounds(by_name[n])[0] / by_name[n].std for n in names])
    hi = np.array([bounds(by_name[n])[1] / by_name[n].std for n in names])
    sol = lsq_linear(a, b, bounds=(lo, hi))
    return {n: float(u * by_name[n].std) for n, u in zip(names, sol.x, strict=True)
            if abs(u) > 1e-3}
