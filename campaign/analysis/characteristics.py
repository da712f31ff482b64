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
