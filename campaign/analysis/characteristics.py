"""Steady-state characteristics (methodology Table 1, Equations 8-10, Figures 2-4).

Third-order polynomial fits of flow against stroke, power against flow and power against
stroke, with their residuals, beside the classical theory.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PolynomialFit:
    """``y = polyval(coefficients, x)``, highest power first (Equations 8-10's form)."""

    coefficients: np.ndarray
    residuals: np.ndarray
    rms_residual: float

    def __call__(self, x):
        return np.polyval(self.coefficients, np.asarray(x, dtype=float))


def fit_polynomial(x, y, order: int = 3) -> PolynomialFit:
    """Least-squares polynomial fit of ``y`` against ``x``.

    Raises
    ------
    ValueError
        If there are fewer points than ``order + 1``.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < order + 1:
        raise ValueError(f"a polynomial of order {order} needs at least {order + 1} points (got {x.size})")
    c = np.polyfit(x, y, order)
    r = y - np.polyval(c, x)
    return PolynomialFit(c, r, float(np.sqrt(np.mean(r**2))))


@dataclass(frozen=True)
class CharacteristicFits:
    """The three fits of Equations 8-10 (per unit)."""

    flow_vs_stroke: PolynomialFit
    power_vs_flow: PolynomialFit
    power_vs_stroke: PolynomialFit


def fit_characteristics(stroke_pu, flow_pu, power_pu, order: int = 3) -> CharacteristicFits:
    """Fit Q(G), P(Q) and P(G) on steady-state points (per unit, at rated head)."""
    return CharacteristicFits(
        fit_polynomial(stroke_pu, flow_pu, order),
        fit_polynomial(flow_pu, power_pu, order),
        fit_polynomial(stroke_pu, power_pu, order),
    )


def classical_flow_pu(stroke_pu):
    """Classical ideal gate: the flow at rated head is proportional to the opening, q = G."""
    return np.asarray(stroke_pu, dtype=float)


def classical_power_of_flow_pu(flow_pu, no_load_flow_pu):
    """Classical turbine: p = At (q - q_nl) with At = 1/(1 - q_nl), at rated head."""
    q = np.asarray(flow_pu, dtype=float)
    return (q - no_load_flow_pu) / (1.0 - no_load_flow_pu)


def classical_power_of_stroke_pu(stroke_pu, no_load_flow_pu):
    """Classical turbine against stroke: p = At (G - q_nl) at rated head."""
    return classical_power_of_flow_pu(classical_flow_pu(stroke_pu), no_load_flow_pu)


def characteristics_summary(plan) -> dict:
    """Equations 8-10 refitted on the plan's steady-state points, beside the plan's curves
    and the classical theory (per unit, rated head).

    The points are the rows of a Table-1-style table when the plan gives one, otherwise the
    plan's curves at the steady-state monitoring strokes (``steady_state.strokes_pct``).
    """
    from ..model.turbine import characteristics_from_plan

    u = plan.unit
    ch = characteristics_from_plan(u)
    table = u.characteristics.table
    if table is not None:
        g = (u.stroke_pu(table.stroke_mm) if table.stroke_mm is not None
             else np.asarray(table.stroke_pct) / 100.0)
        q = np.asarray(table.flow_m3s) / u.rated_flow_m3s
        p = np.asarray(table.power_mw) / u.rated_turbine_power_mw
        source = "table"
    else:
        g = np.asarray(plan.steady_state.strokes_pct, dtype=float) / 100.0
        q = ch.flow_of_stroke(g)
        p = ch.power_at_rated_head_pu(g)
        source = "steady_state.strokes_pct on the plan's polynomials"
    out = {"source": source, "stroke_pu": g.tolist(), "flow_pu": np.asarray(q).tolist(),
           "power_pu": np.asarray(p).tolist()}
    if g.size < 4:
        out["fits"] = None
        out["note"] = "fewer than 4 points: no third-order fit"
        return out
    fits = fit_characteristics(g, q, p)
    qnl = ch.no_load_flow_pu()
    out["fits"] = {
        name: {"coefficients": f.coefficients.tolist(), "rms_residual": f.rms_residual,
               "residuals": f.residuals.tolist()}
        for name, f in (("flow_vs_stroke", fits.flow_vs_stroke),
                        ("power_vs_flow", fits.power_vs_flow),
                        ("power_vs_stroke", fits.power_vs_stroke))
    }
    out["plan"] = {"flow_pu": ch.flow_of_stroke(g).tolist(),
                   "power_pu": np.asarray(ch.power_at_rated_head_pu(g)).tolist()}
    out["classical"] = {"no_load_flow_pu": qnl, "flow_pu": classical_flow_pu(g).tolist(),
                        "power_pu": classical_power_of_stroke_pu(g, qnl).tolist()}
    return out
