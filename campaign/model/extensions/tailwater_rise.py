"""Tailwater level rising with the turbine flow: it lowers the net head."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from ..blocks import lag_gain, lag_step
from ..jit import compiled
from .base import IGNORED, Extension, Section

RISE, GAIN, FLOW0 = range(3)  # slots: rise [pu head per pu flow], lag gain, steady flow [pu]


class TailwaterRise(Section):
    """Tailwater level rising with the turbine flow (lowers the net head)."""

    rise_m_per_m3s: float = Field(
        ge=0, le=1, description="Tailwater rise per flow change [m per m3/s]."
    )
    lag_s: float = Field(
        0.0, ge=0, le=3600, description="Time constant of the level's change [s]."
    )


def pack(value, k):
    if value is None:
        return (0.0, 1.0, k.flow_pu)
    u = k.plan.unit
    return (value.rise_m_per_m3s * u.rated_flow_m3s / u.rated_net_head_m,
            lag_gain(k.dt_s, value.lag_s), k.flow_pu)


@compiled
def step(q, s, dt, h):
    """The head at the penstock's inlet, less the tailwater's rise ``s[0]`` [pu]."""
    return s, h - s[0]


@compiled
def advance(q, s, dt, q_in, q_t):
    """The tailwater's rise after the step, (rise,) [pu head]."""
    if q[RISE] > 0.0:
        return (lag_step(s[0], q[RISE] * (q_t - q[FLOW0]), q[GAIN]),)
    return s


def check(value, plan):
    u = plan.unit
    if value is not None and value.rise_m_per_m3s * u.rated_flow_m3s > 0.5 * u.rated_net_head_m:
        return (
            f"extensions.tailwater_rise.rise_m_per_m3s: {value.rise_m_per_m3s:g} m per m3/s "
            f"raises the tailwater by {value.rise_m_per_m3s * u.rated_flow_m3s:.4g} m at rated "
            f"flow; expected at most half the rated net head ({0.5 * u.rated_net_head_m:g} m)"
        )
    return None


@compiled
def active(q):
    """With a rise: without, the head is the inlet's and :func:`advance` does nothing."""
    return q[RISE] > 0.0


EXTENSION = Extension(
    key="tailwater_rise",
    annotation=TailwaterRise | None,
    field=Field(None),
    slots=("TAIL_K", "A_TAIL", "TAIL_Q0"),
    pack=pack,
    point="head",
    functions={"step": step, "advance": advance, "active": active},
    initial_state=lambda packed, k: np.zeros(1),
    scalars=("rise_pu",),
    neutral=TailwaterRise(rise_m_per_m3s=0.0, lag_s=2.0),
    on=TailwaterRise(rise_m_per_m3s=0.05, lag_s=2.0),
    settings=lambda v, plan: [("Tailwater rise", f"{v.rise_m_per_m3s:g}", "m per m3/s"),
                              ("Tailwater level lag", f"{v.lag_s:g}", "s")],
    diagram=lambda v, plan: (f"− tailwater rise (flow q)\n{v.rise_m_per_m3s:g} m per m3/s, "
                             f"lag {v.lag_s:g} s"),
    linear=IGNORED,
    check=check,
    describe="the tailwater level rises with the flow, lowering the net head",
)
