"""The conduits' head loss is not the plan's: the net head falls with the flow by another
amount (the plan's ``head_loss_at_rated_flow_m``)."""

from __future__ import annotations

from .base import Hypothesis
from .parameters import PLAN_PARAMETERS, set_head_loss


def apply(plan, v):
    return set_head_loss(plan, float(v["head_loss_at_rated_flow_m"]))


def evidence(plan, traces, sims, values, tests):
    import numpy as np

    rows = []
    for n in tests:
        tr, sim = traces[n], sims[n]
        if "head" not in tr.signals or "flow" not in tr.signals:
            continue
        q = np.asarray(tr.signals["flow"])
        hi = q >= np.quantile(q, 0.9)
        if not hi.any() or float(np.ptp(q)) < 0.2:
            continue
        hm = float(np.mean(tr.signals["head"][hi])) * plan.unit.rated_net_head_m
        hs = float(np.mean(sim.signals["head"][hi])) * plan.unit.rated_net_head_m
        qm = float(np.mean(q[hi])) * plan.unit.rated_flow_m3s
        rows.append(f"{hm:.1f} m against the model's {hs:.1f} m at {qm:.1f} m3/s in Test #{n}")
    return "The net head at the highest flow is " + "; ".join(rows[:3]) + "." if rows else None


def plausible(plan, traces, values, tests):
    """The loss is told from the turbine's characteristic only where the net head and the
    flow are recorded over a range of flows."""
    import numpy as np

    for n in tests:
        s = traces[n].signals
        if "head" in s and "flow" in s and float(np.ptp(s["flow"])) >= 0.2:
            return None
    return ("no test records the net head and the flow over a fifth of the rated flow: the "
            "loss is not told from the turbine's characteristic")


HYPOTHESIS = Hypothesis(
    "head_loss",
    (PLAN_PARAMETERS["head_loss_at_rated_flow_m"],),
    apply,
    "the net head falls with the flow by more or less than the model's (a steady offset of "
    "the head that grows with the flow squared)",
    "a loading or unloading ramp with the net head and the flow recorded",
    evidence,
    plausible=plausible,
)
