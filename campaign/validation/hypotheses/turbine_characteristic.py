"""The turbine's flow and power at a stroke are not the plan's characteristics.

Two parameters are fitted: ``power_gain`` scales the power at every stroke of the rated-head
characteristics, and ``head_exponent`` is how
the power at a flow changes with the head, ``p = h**alpha P_Q(q)`` (``unit.power_head_exponent``;
the plan's model has 1, Equation 7): the efficiency at a flow then changes with the head as
``h**(alpha - 1)``. The gains are seen at any head. The exponent shows in two ways: between
tests at two gross heads (the example's Tests #5-#6 at 66 m, the others at 61 m), where the
same stroke change gives another power change (``h0**(alpha - 1)``), and in the water
hammer at any head, whose power dip is ``alpha h0**(alpha - 1) P_Q(q0) dh`` (in the
hidden-effect case at 61 m only, Tests #1-#4 fit it to +/- 0.025).

A ``flow_gain`` (the flow at every stroke, the power at a flow following it) is not fitted:
it cancels in the steady state (the power at a stroke stays ``power_gain`` times the plan's),
so it would show only in the water hammer, where it stands in for a water starting time or
for how the unit's efficiency follows the head (the independent plant's control case fits
1.06 to 1.16 for it, with nothing wrong). ``apply`` still takes it.
"""

from __future__ import annotations

from .base import Hypothesis, Parameter, step_rows, with_values


def _one(plan):
    return 1.0


def _exponent(plan):
    return plan.unit.power_head_exponent


def apply(plan, v):
    """Scale the flow at every stroke by ``flow_gain`` and the power by ``power_gain``; the
    power at a flow goes with the head to the power ``head_exponent``."""
    kq, kp = v.get("flow_gain", 1.0), v["power_gain"]
    ch = plan.unit.characteristics
    if ch.polynomial is not None:
        p = ch.polynomial
        n = len(p.power_vs_flow) - 1
        # P'(q) = kp P(q / kq): coefficient of q^i divided by kq^i
        pq = [c * kp / kq ** (n - i) for i, c in enumerate(p.power_vs_flow)]
        new = p.model_copy(update={
            "flow_vs_stroke": [c * kq for c in p.flow_vs_stroke],
            "power_vs_flow": pq,
            "power_vs_stroke": None if p.power_vs_stroke is None
            else [c * kp for c in p.power_vs_stroke],
        })
        chars = ch.model_copy(update={"polynomial": new})
    else:
        t = ch.table
        chars = ch.model_copy(update={"table": t.model_copy(update={
            "flow_m3s": [q * kq for q in t.flow_m3s], "power_mw": [pw * kp for pw in t.power_mw]})})
    changes = {"characteristics": chars}
    if "head_exponent" in v:
        changes["power_head_exponent"] = float(v["head_exponent"])
    return with_values(plan, "unit", **changes)


def power_change_evidence(plan, traces, sims, values, tests):
    from ...analysis import step as st

    def measure(tr, sim, test, n):
        lm = st.levels(tr.time_s, tr.signals["TU_pelec"], test.start_s)
        ls = st.levels(sim.time_s, sim.signals["TU_pelec"], test.start_s)
        return f"{lm.change:+.4f} pu against the model's {ls.change:+.4f} pu in Test #{n}"

    rows = step_rows(plan, traces, sims, tests, measure)
    return "The power's steady change is " + "; ".join(rows[:3]) + "." if rows else None


LARGEST_GAIN_ERROR = 0.10
"""A turbine table from a model test, or from the steady-state monitoring, is not off by more
than this share at every stroke."""


def plausible(plan, traces, values, tests):
    off = {k: v for k, v in values.items() if k.endswith("_gain") and abs(v - 1.0) > LARGEST_GAIN_ERROR}
    if off:
        listing = ", ".join(f"{k} {v:.3g}" for k, v in off.items())
        return (f"{listing}: a table off by more than {100 * LARGEST_GAIN_ERROR:.0f} % at "
                "every stroke is not a table error")
    return None


HYPOTHESIS = Hypothesis(
    "turbine_characteristic",
    (Parameter("power_gain", 0.8, 1.2, _one, "power at a stroke over the plan's",
               neutral=1.0),
     Parameter("head_exponent", 0.5, 2.5, _exponent,
               "exponent of the head in the power at a flow (1: Equation 7)",
               "tests at two gross heads (the example's Tests #5-#6 at 66 m, the others at "
               "61 m), and the water hammer's depth against its gate movement")),
    apply,
    "gate and power settle at other levels than the model's for the same change; the "
    "difference changes with the gross head",
    "the steady-state monitoring at several strokes (section 6.2), and tests at two gross "
    "heads for the head exponent",
    power_change_evidence,
    plausible,
    calibrates="the turbine's characteristic (Table 1, Equations 8-10)",
)
