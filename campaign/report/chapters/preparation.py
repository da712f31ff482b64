"""The preparation chapter (methodology, section 3): the rated values and conduits, the
preparation checklist against the plan, the steady-state points to monitor, and each test's
initial steady state against the characteristics.

The preparation data themselves are :mod:`campaign.report.preparation`'s (the daily planning
shows the checklist too).
"""

from __future__ import annotations

from ...model.hydraulics import head_loss_coefficient_pu
from ...model.steady_state import state_at_stroke
from ...model.turbine import characteristics_from_plan
from .. import preparation as prep
from ..formatting import fmt_fixed


def preparation_chapter(run) -> dict:
    """The chapter's tables (``prep`` in the templates)."""
    plan = run.plan
    checklist = prep.checklist(plan)
    return {
        "rated": prep.rated_values(plan),
        "conduits": prep.conduits(plan),
        "checklist": checklist,
        "flagged": [i for i in checklist if i.flagged],
        "steady_points": (points := prep.steady_state_points(plan)),
        "steady_footnotes": prep.footnotes(points),
        "initial_states": initial_states(run),
    }


def initial_states(run) -> list[dict]:
    """Each test's initial steady state against the characteristics at its gross head."""
    plan = run.plan
    u = plan.unit
    ch = characteristics_from_plan(u)
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    rows = []
    for n in run.test_numbers:
        test = plan.test(n)
        figs = run.analysis(n).figures
        g, p = figs.initial("gate"), figs.initial("TU_pelec")
        if g is None or p is None:
            continue
        gross = test.operating_point.gross_head_m or u.gross_head_m
        st = state_at_stroke(ch, g, gross / u.rated_net_head_m, phi,
                             head_exponent=u.power_head_exponent)
        p_mw = p * u.rated_turbine_power_mw
        model_mw = st.power_pu * u.rated_turbine_power_mw
        rows.append({
            "number": n, "stroke_pct": fmt_fixed(100 * g), "gross_head_m": fmt_fixed(gross),
            "power_mw": fmt_fixed(p_mw, 2), "model_mw": fmt_fixed(model_mw, 2),
            "difference_pct": fmt_fixed(100 * (p_mw - model_mw) / u.rated_turbine_power_mw, 2),
        })
    return rows
