"""A surge tank upstream of the penstock: the mass oscillation."""

from __future__ import annotations

from ...model.extensions.surge_tank import SurgeTank, tunnel_length_m
from .base import Hypothesis, Parameter, with_extension


def _tunnel_start(plan):
    return 10.0


def _tank_start(plan):
    return 300.0


def _share_start(plan):
    return 0.5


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
)
