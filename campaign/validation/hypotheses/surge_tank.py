"""A surge tank upstream of the penstock: the mass oscillation."""

from __future__ import annotations

import math

import numpy as np

from ...model.extensions.surge_tank import (
    SurgeTank,
    tunnel_length_m,
    tunnel_water_starting_time_s,
)
from ...model.hydraulics import tank_filling_time_s
from .base import Hypothesis, Parameter, with_extension


def _tunnel_start(plan):
    tank = plan.extensions.surge_tank
    return 10.0 if tank is None else tunnel_water_starting_time_s(tank, plan.unit)


def _tank_start(plan):
    tank = plan.extensions.surge_tank
    if tank is None:
        return 300.0
    return tank_filling_time_s(tank.tank_area_m2, plan.unit.rated_net_head_m,
                               plan.unit.rated_flow_m3s)


def _share_start(plan):
    tank, loss = plan.extensions.surge_tank, plan.unit.head_loss_at_rated_flow_m
    return 0.5 if tank is None or loss <= 0 else tank.tunnel_head_loss_m / loss


def seeds(plan, traces, tests):
    """The recorded net head's slow oscillation: its period, with the start's tunnel or
    its tank, each at the other that gives that period."""
    from ..operating import free_oscillation_after_stroke

    start = {"tunnel_water_starting_time_s": _tunnel_start(plan),
             "tank_filling_time_s": _tank_start(plan)}
    out = []
    for n in tests:
        tr = traces[n]
        if "head" not in tr.signals or "gate" not in tr.signals:
            continue
        try:
            osc, _ = free_oscillation_after_stroke(
                np.asarray(tr.time_s), np.asarray(tr.signals["head"]),
                np.asarray(tr.signals["gate"]), modes=(3,))
        except ValueError:  # no oscillation stands out, or too short a stretch
            continue
        w2 = (osc.modes[0].period_s / (2 * math.pi)) ** 2
        out.append({**start, "tank_filling_time_s": w2 / start["tunnel_water_starting_time_s"]})
        out.append({**start, "tunnel_water_starting_time_s": w2 / start["tank_filling_time_s"]})
    return out


def apply(plan, v):
    u = plan.unit
    area = 1.0  # the tunnel's length and section only enter through L / A
    length = tunnel_length_m(v["tunnel_water_starting_time_s"], u, area)
    tank = v["tank_filling_time_s"] * u.rated_flow_m3s / u.rated_net_head_m
    loss = float(v.get("tunnel_loss_share", 0.0)) * u.head_loss_at_rated_flow_m
    return with_extension(plan, "surge_tank", SurgeTank(
        tunnel_length_m=float(length), tunnel_area_m2=area, tank_area_m2=float(tank),
        tunnel_head_loss_m=loss))


def period_s(v) -> float:
    """The mass oscillation's period 2 pi sqrt(Tw F) [s]."""
    import math

    return 2 * math.pi * math.sqrt(v["tunnel_water_starting_time_s"] * v["tank_filling_time_s"])


def plausible(plan, traces, values, tests):
    """A mass oscillation is told from a slow drift only in a record that holds a whole
    period after its disturbance."""
    longest = max(float(traces[n].time_s[-1]) - plan.test(n).start_s for n in tests)
    if period_s(values) > longest:
        return (f"a period of {period_s(values):.0f} s, longer than the longest record after "
                f"its disturbance ({longest:.0f} s): no record shows it as an oscillation")
    return None


HYPOTHESIS = Hypothesis(
    "surge_tank",
    (Parameter("tunnel_water_starting_time_s", 1.0, 60.0, _tunnel_start,
               "headrace tunnel water starting time", neutral=0.0),
     Parameter("tank_filling_time_s", 20.0, 3000.0, _tank_start,
               "surge chamber storage constant A_s Hr / Qr"),
     # the tunnel's friction damps the mass oscillation: a tank without it oscillates on
     # for ever, and another cause (a tailwater's slow drop) would be fitted to the decay
     Parameter("tunnel_loss_share", 0.0, 1.0, _share_start,
               "share of the unit's head loss at rated flow in the tunnel", edge_ok=True,
               consistent=False, grid_points=2)),
    apply,
    "a slow oscillation of power after a step (tens of seconds to minutes)",
    "long load or frequency steps (several minutes)",
    plausible=plausible,
    seeds=seeds,
)
