"""The hydraulic turbine model chapter: the block diagram (Figure 1), the conduits'
equations, the Francis turbine's, and the steady-state characteristics (Table 1, the
polynomials of Equations 8-10 and Figures 2-4 with the run's initial steady states).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ...model.hydraulics import head_loss_coefficient_pu
from ...model.turbine import characteristics_from_plan
from .. import preparation as prep
from ..style import COLORS
from .figure_list import FigureList
from .governor import diagram_blocks


def turbine_chapter(plan) -> dict:
    """The chapter's tables and numbers (``turbine`` in the templates)."""
    return {
        "table": (table := prep.characteristics_table(plan)),
        "footnotes": prep.footnotes(table),
        "equations": equations(plan),
        "phi": head_loss_coefficient_pu(plan.unit.head_loss_at_rated_flow_m,
                                        plan.unit.rated_net_head_m),
        "no_load_flow_pu": characteristics_from_plan(plan.unit).no_load_flow_pu(),
    }


def _table_fits(plan):
    """Table 1's points (G, q, P) [pu] and the third-order polynomials fitted on them."""
    from ...analysis import characteristics as ca

    rows = prep.characteristics_table(plan)
    g = np.array([r["stroke_pct"] for r in rows]) / 100
    q = np.array([r["flow_pu"] for r in rows])
    pw = np.array([r["power_pu"] for r in rows])
    return (g, q, pw), ca.fit_characteristics(g, q, pw)


def equations(plan) -> dict:
    """Equations 8-10: the coefficients of the plan's polynomials, or of those fitted on its
    table, highest power first (``power_vs_stroke`` None when the plan gives P(G) as
    P(Q(G))); the template writes them out (``macros.polynomial``)."""
    p = plan.unit.characteristics.polynomial
    if p is not None:
        coefficients = (p.flow_vs_stroke, p.power_vs_flow, p.power_vs_stroke or None)
    else:
        _, fits = _table_fits(plan)
        coefficients = (fits.flow_vs_stroke.coefficients, fits.power_vs_flow.coefficients,
                        fits.power_vs_stroke.coefficients)
    names = ("flow_vs_stroke", "power_vs_flow", "power_vs_stroke")
    out = {"kind": "polynomial" if p is not None else "table"}
    for name, coefs in zip(names, coefficients, strict=True):
        out[name] = [float(c) for c in coefs] if coefs is not None else None
    return out


def turbine_figures(figures: FigureList, run) -> dict:
    """Add Figures 1-4 to ``figures``: the block diagram and the three characteristics."""
    from ...analysis import characteristics as ca

    plan = run.plan
    u = plan.unit
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    ch = characteristics_from_plan(u)
    kind = "polynomial" if u.characteristics.polynomial is not None else "table"
    figs = {}
    figs["turbine"] = figures.turbine_diagram(
        "fig-turbine-diagram", "Block diagram of the hydraulic turbine non-linear model",
        u.tw_s, phi, u.a12, u.ab22, kind, u.power_head_exponent,
        head_blocks=diagram_blocks(plan, "head"), conduit_blocks=diagram_blocks(plan, "conduit"))
    # Figures 2-4: points, the polynomial, classical theory
    g = np.linspace(0.0, 1.0, 101)
    qnl = ch.no_load_flow_pu()
    table_pts = []
    if kind == "table":
        (tg, tq, tp), fits = _table_fits(plan)
        poly_q, poly_pq, poly_pg = (fits.flow_vs_stroke, fits.power_vs_flow,
                                    fits.power_vs_stroke)
        table_pts = [("Table 1", tg, tq, tp)]
        poly_label = "third-order polynomial fit"
    else:
        p = u.characteristics.polynomial
        poly_q = functools.partial(np.polyval, p.flow_vs_stroke)
        poly_pq = functools.partial(np.polyval, p.power_vs_flow)
        poly_pg = (functools.partial(np.polyval, p.power_vs_stroke) if p.power_vs_stroke
                   else (lambda x: np.polyval(p.power_vs_flow, np.polyval(p.flow_vs_stroke, x))))
        poly_label = "polynomial"
    run_pts = run_points(run)
    pts_q = [(lab, x, y) for lab, x, y, _ in table_pts]
    pts_pq = [(lab, y, z) for lab, x, y, z in table_pts]
    pts_pg = [(lab, x, z) for lab, x, y, z in table_pts]
    if run_pts is not None:
        label = "run: initial steady states, referred to rated head"
        gg, qq, pq, pg = run_pts
        pts_q.append((label, gg, qq))
        pts_pq.append((label, qq, pq))
        pts_pg.append((label, gg, pg))
    q_axis = np.linspace(0.0, 1.0, 101)
    # engineering units (stroke %, flow m3/s, power MW), the per-unit base in the label
    qr, pr = u.rated_flow_m3s, u.rated_turbine_power_mw
    stroke = {"x_per_pu": 100.0}
    flow = {"y_per_pu": qr, "y_pu_label": f"(1 pu = {qr:g} m³/s)"}
    power = {"y_per_pu": pr, "y_pu_label": f"(1 pu = {pr:g} MW)"}
    figs["flow"] = figures.characteristic(
        "fig-flow-stroke", "Water flow versus servomotor stroke", g,
        [(f"{poly_label} (Equation 8)", poly_q(g), COLORS["test"], "-"),
         ("classical theory: q = G", ca.classical_flow_pu(g), COLORS["classical"], "--")],
        pts_q, "Servomotor stroke G [%]", "Water flow Q [m³/s]", **stroke, **flow)
    figs["power_flow"] = figures.characteristic(
        "fig-power-flow", "Power versus water flow", q_axis,
        [(f"{poly_label} (Equation 9)", poly_pq(q_axis), COLORS["test"], "-"),
         (f"classical theory: At (q − q_nl), q_nl = {qnl:.3f}",
          ca.classical_power_of_flow_pu(q_axis, qnl), COLORS["classical"], "--")],
        pts_pq, "Water flow Q [m³/s]", "Power P [MW]", x_per_pu=qr, **power)
    figs["power_stroke"] = figures.characteristic(
        "fig-power-stroke", "Power versus servomotor stroke", g,
        [(f"{poly_label} (Equation 10)", poly_pg(g), COLORS["test"], "-"),
         ("classical theory: At (G − q_nl)", ca.classical_power_of_stroke_pu(g, qnl),
          COLORS["classical"], "--")],
        pts_pg, "Servomotor stroke G [%]", "Power P [MW]", **stroke, **power)
    return figs


def run_points(run):
    """The run's initial steady states referred to rated head: (G, q, P(q), P(G)) [pu]."""
    pts = set()
    for n in run.test_numbers:
        figs = run.analysis(n).figures
        ic = run.entry(n).get("initial_conditions") or {}  # the manifest's
        g, p = figs.initial("gate"), figs.initial("TU_pelec")
        h = figs.initial("head") or ic.get("head_pu")
        q = figs.initial("flow") or ic.get("flow_pu")
        if None in (g, p, h, q) or h <= 0:
            continue
        pts.add((round(g, 4), round(q / math.sqrt(h), 4), round(p / h, 4),
                 round(p / h ** 1.5, 4)))
    if not pts:
        return None
    a = np.array(sorted(pts))
    return a[:, 0], a[:, 1], a[:, 2], a[:, 3]
