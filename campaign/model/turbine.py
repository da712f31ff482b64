"""The Francis turbine (methodology section 4.3): Equations 5-10 and the classical models.

Per unit: flow on Qr, head on Hr, power on the rated turbine power, stroke on the
servomotor's 0 %/100 % calibration, speed on the rated speed.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from scipy.interpolate import PchipInterpolator, PPoly

from .jit import compiled

# ---------------------------------------------------------------- Equations 5-7


@compiled
def francis_flow_pu(gate_flow_pu, head_pu, speed_dev_pu, a12):
    """Turbine flow from the gate's flow at rated head, the head and the speed (Equation 5).

    .. math:: q = q_g (1 + a_{12} \\Delta\\omega) \\sqrt{h}

    Parameters
    ----------
    gate_flow_pu : float
        q_g, flow at rated head for the present stroke [pu].
    head_pu : float
        Net head h [pu].
    speed_dev_pu : float
        Speed deviation [pu].
    a12 : float
        Flow variation with speed [pu/pu].
    """
    return gate_flow_pu * (1.0 + a12 * speed_dev_pu) * np.sqrt(head_pu)


@compiled
def francis_head_pu(flow_pu, gate_flow_pu, speed_dev_pu, a12):
    """Net head that passes a flow through the gate (Equation 6).

    .. math:: h = \\left(\\frac{q}{q_g (1 + a_{12} \\Delta\\omega)}\\right)^2
    """
    r = flow_pu / (gate_flow_pu * (1.0 + a12 * speed_dev_pu))
    return r * r


@compiled
def francis_power_pu(head_pu, rated_head_power_pu, speed_dev_pu, ab22):
    """Mechanical power (Equation 7, with q x eta replaced by the rated-head power of q).

    .. math:: p = h \\, P_Q(q) \\, (1 + ab_{22} \\Delta\\omega)

    Parameters
    ----------
    head_pu : float
        Net head [pu].
    rated_head_power_pu : float
        P_Q(q): the power the same flow gives at rated head (Equation 9) [pu].
    """
    return head_pu * rated_head_power_pu * (1.0 + ab22 * speed_dev_pu)


@compiled
def head_power_factor(head_pu, exponent):
    """How the power at a flow scales with the net head: ``h ** exponent`` (Equation 7's ``h``
    when the exponent is 1, the plan's ``unit.power_head_exponent``).

    The power at a flow is ``h**alpha P_Q(q)`` instead of ``h P_Q(q)``: the efficiency at a
    flow changes with the head as ``h**(alpha - 1)``. A head at or below 0 (a transient of
    the elastic column) is passed through.
    """
    if exponent == 1.0 or head_pu <= 0.0:
        return head_pu
    return head_pu ** exponent


@compiled
def ieee_power_pu(head_pu, flow_pu, no_load_flow_pu, turbine_gain_at, gate_pu, speed_dev_pu, damping):
    """Classical IEEE nonlinear turbine power (IEEE Working Group, 1992).

    .. math:: p = A_t h (q - q_{nl}) - D \\, G \\, \\Delta\\omega, \\quad q = G \\sqrt{h}
    """
    return turbine_gain_at * head_pu * (flow_pu - no_load_flow_pu) - damping * gate_pu * speed_dev_pu


def ideal_turbine_tf(water_starting_time_s):
    """Classical linear ideal turbine, power over gate: (1 - Tw s)/(1 + 0.5 Tw s).

    Returns
    -------
    (num, den)
        Polynomials in s, highest power first (``scipy.signal`` convention).
    """
    tw = water_starting_time_s
    return np.array([-tw, 1.0]), np.array([0.5 * tw, 1.0])


# ---------------------------------------------------------------- characteristics


@compiled(inline=True)
def ppoly_eval(breaks, coefs, x):
    """Evaluate a piecewise cubic (scipy ``PPoly`` layout) at a scalar, extrapolating the ends.

    Parameters
    ----------
    breaks : ndarray, shape (m + 1,)
        Increasing breakpoints.
    coefs : ndarray, shape (k, m)
        Coefficients of each piece in ``x - breaks[i]``, highest power first.
    """
    m = breaks.shape[0] - 1
    lo = 0
    hi = m - 1
    if x >= breaks[m - 1]:
        i = m - 1
    else:
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if breaks[mid] <= x:
                lo = mid
            else:
                hi = mid - 1
        i = lo
    dx = x - breaks[i]
    y = coefs[0, i]
    for j in range(1, coefs.shape[0]):
        y = y * dx + coefs[j, i]
    return y


@dataclass(frozen=True)
class Curve:
    """A steady-state curve y(x) as a piecewise polynomial (``PPoly`` arrays).

    A polynomial is one piece; a table is a monotone cubic (PCHIP) through its rows, continued
    linearly beyond the first and last rows.
    """

    breaks: np.ndarray
    coefs: np.ndarray

    @classmethod
    def polynomial(cls, coefficients) -> Curve:
        """From polynomial coefficients, highest power first (Equations 8-10)."""
        c = np.asarray(coefficients, dtype=float).reshape(-1, 1)
        return cls(np.array([0.0, 1.0]), c)

    @classmethod
    def monotone_table(cls, x, y) -> Curve:
        """PCHIP through table rows, extended linearly beyond the ends."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        p = PchipInterpolator(x, y)
        d = p.derivative()
        span = x[-1] - x[0]
        breaks = np.concatenate([[x[0] - 10 * span], p.x, [x[-1] + 10 * span]])
        left = np.array([0.0, 0.0, d(x[0]), y[0]])
        left[3] = y[0] - d(x[0]) * 10 * span  # value at breaks[0]
        right = np.array([0.0, 0.0, d(x[-1]), y[-1]])
        coefs = np.column_stack([left, p.c, right])
        return cls(breaks, coefs)

    @cached_property
    def _ppoly(self) -> PPoly:
        return PPoly(self.coefs, self.breaks, extrapolate=True)

    def __call__(self, x):
        return self._ppoly(np.asarray(x, dtype=float))

    def derivative(self, x):
        """dy/dx at x."""
        return self._ppoly.derivative()(np.asarray(x, dtype=float))


@dataclass(frozen=True)
class Characteristics:
    """Steady-state characteristics at rated head, per unit.

    Attributes
    ----------
    flow_of_stroke : Curve
        q_g(G): flow [pu] against stroke [pu] (Equation 8).
    power_of_flow : Curve
        P_Q(q): power [pu] against flow [pu] (Equation 9).
    power_of_stroke : Curve
        P(G): power [pu] against stroke [pu] (Equation 10, or P_Q(q_g(G)) if not given).
    """

    flow_of_stroke: Curve
    power_of_flow: Curve
    power_of_stroke: Curve | None

    def power_at_rated_head_pu(self, stroke_pu):
        """P(G): power at rated head for a stroke [pu] (Equation 10 if given)."""
        if self.power_of_stroke is not None:
            return self.power_of_stroke(stroke_pu)
        return self.power_of_flow(self.flow_of_stroke(stroke_pu))

    def no_load_flow_pu(self) -> float:
        """Flow at which P_Q(q) = 0 [pu]: the no-load flow of the classical models."""
        from scipy.optimize import brentq

        q = np.linspace(0.0, 1.0, 201)
        p = self.power_of_flow(q)
        i = int(np.argmax(p > 0))
        if p[0] > 0:
            return 0.0
        return float(brentq(self.power_of_flow, q[i - 1], q[i]))

    def no_load_stroke_pu(self) -> float:
        """Stroke at which the power at rated head is zero [pu]."""
        from scipy.optimize import brentq

        g = np.linspace(0.0, 1.0, 201)
        p = self.power_of_flow(self.flow_of_stroke(g))
        if p[0] > 0:
            return 0.0
        i = int(np.argmax(p > 0))
        return float(brentq(lambda x: self.power_of_flow(self.flow_of_stroke(x)), g[i - 1], g[i]))


def characteristics_from_plan(unit) -> Characteristics:
    """Build the per-unit characteristics from a plan's ``unit`` section.

    The same rows give the same characteristics, built once (the diagnosis simulates
    thousands of plans that differ elsewhere): the curves are never changed after they are
    built.
    """
    ch = unit.characteristics
    if ch.polynomial is not None:
        p = ch.polynomial
        return _polynomial_characteristics(
            tuple(p.flow_vs_stroke), tuple(p.power_vs_flow),
            None if p.power_vs_stroke is None else tuple(p.power_vs_stroke))
    t = ch.table
    g = unit.stroke_pu(t.stroke_mm) if t.stroke_mm is not None else np.asarray(t.stroke_pct) / 100.0
    q = np.asarray(t.flow_m3s) / unit.rated_flow_m3s
    p = np.asarray(t.power_mw) / unit.rated_turbine_power_mw
    return _table_characteristics(tuple(map(float, g)), tuple(map(float, q)),
                                  tuple(map(float, p)))


@lru_cache(maxsize=64)
def _polynomial_characteristics(flow, power, power_of_stroke) -> Characteristics:
    return Characteristics(Curve.polynomial(flow), Curve.polynomial(power),
                           Curve.polynomial(power_of_stroke) if power_of_stroke is not None
                           else None)


@lru_cache(maxsize=64)
def _table_characteristics(g, q, p) -> Characteristics:
    return Characteristics(
        Curve.monotone_table(g, q), Curve.monotone_table(q, p), Curve.monotone_table(g, p)
    )
