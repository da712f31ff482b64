"""Elastic penstock: the pressure wave travels between the inlet and the turbine.

The penstock is lumped into ``segments`` equal segments, each with the water's inertia
(Tp / n) and the pipe's and water's compliance (Te^2 / (Tp n)), Tp the penstock's own water
starting time; the conduits upstream of it (an intake, a short tunnel) stay rigid and add
their inertia to the first segment. The flow of each segment is advanced with explicit Euler,
the heads between segments with the new flows, and the turbine node (half a segment's
storage) with a linearly implicit step.

Which conduits are the penstock: the last of ``unit.conduits`` (the one that ends at the
turbine), the others upstream rigid, in the shares of their L/A (Equation 1); the whole Tw
when the unit gives its Tw without conduits, or only one. ``rigid_share`` says otherwise.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from ..jit import compiled
from .base import IGNORED, Extension, Section

# slots; the step over a segment's inertia and storage, dt / L and dt / C, packed (a division
# at every step kept the divider busy); the first segment's inertia holds the rigid intake's
ON, NSEG, L_SEG, C_SEG, PHI_SEG, DT_L, DT_C, L_FIRST, DT_L_FIRST = range(9)


class ElasticWaterColumn(Section):
    """Elastic penstock: the wave travels from the reservoir (or surge tank) to the turbine."""

    wave_travel_time_s: float = Field(
        ge=0.001, le=10, description="Wave travel time Te = L / a along the penstock [s]."
    )
    segments: int = Field(10, ge=2, le=64, description="Number of lumped segments.")
    rigid_share: float | None = Field(
        None, ge=0, lt=1,
        description="Share of the unit's Tw upstream of the penstock that stays rigid (an "
                    "intake) [pu]; from unit.conduits if absent (all but the last).")


def rigid_share(value, unit) -> float:
    """The share of the unit's Tw upstream of the elastic penstock (rigid) [pu]."""
    if value.rigid_share is not None:
        return value.rigid_share
    conduits = unit.conduits or []
    if len(conduits) < 2:
        return 0.0
    l_over_a = [c.length_m / c.area_m2 for c in conduits]
    return sum(l_over_a[:-1]) / sum(l_over_a)


def pack(value, k):
    if value is None:
        return (0.0,) * 9
    n = value.segments
    tw = k.water_starting_time_s
    tw_rigid = rigid_share(value, k.plan.unit) * tw
    tp = tw - tw_rigid  # the penstock's own
    l_seg = tp / n
    c_seg = value.wave_travel_time_s**2 / (tp * n)
    l_first = l_seg + tw_rigid
    return (1.0, n, l_seg, c_seg, k.penstock_loss_pu / n, k.dt_s / l_seg, k.dt_s / c_seg,
            l_first, k.dt_s / l_first)


def initial_state(packed, k):
    # [flows of the segments, heads at their ends]: the steady flow, friction spread evenly
    n = max(int(packed["NSEG"]), 1)
    q0 = k.flow_pu
    s = np.empty(2 * n)
    s[:n] = q0
    if packed["ELASTIC"] > 0.0:
        h_up = k.inlet_head_pu
        for i in range(n):
            h_up -= packed["PHI_SEG"] * q0 * abs(q0)
            s[n + i] = h_up
    return s


@compiled
def active(q):
    return q[ON] > 0.0


@compiled
def output(q, s, qg):
    """Head and flow at the turbine: the last node's head through the gate."""
    n = int(q[NSEG])
    head = s[2 * n - 1]
    return head, qg * np.sqrt(head if head > 0.0 else 0.0)


@compiled
def advance(q, s, dt, h_in, qg):
    """One step of the segments' flows ``s[:n]`` and heads ``s[n:]``; the inlet flow after it."""
    n = int(q[NSEG])
    dt_l = q[DT_L]  # dt / L_SEG
    dt_c = q[DT_C]  # dt / C_SEG
    c_seg = q[C_SEG]
    phi_seg = q[PHI_SEG]
    # one pass: segment i's flow from the heads at its ends (before the step), then the head
    # between segments i - 1 and i from their new flows; each value is read and written once
    h_up = h_in  # the head upstream of segment i, before the step
    q_up = 0.0  # the new flow of segment i - 1
    for i in range(n):
        h_down = s[n + i]
        q_i = s[i]
        # the first segment's inertia holds the rigid intake's
        q_i += (q[DT_L_FIRST] if i == 0 else dt_l) * (h_up - h_down - phi_seg * q_i * abs(q_i))
        s[i] = q_i
        if i > 0:
            h_up += dt_c * (q_up - q_i)
            s[n + i - 1] = h_up
        h_up = h_down
        q_up = q_i
    # turbine node, half a segment's storage, linearly implicit
    last = h_up
    hl = last if last > 1e-9 else 1e-9
    sq = np.sqrt(hl)
    fh = (q_up - qg * sq) / (0.5 * c_seg)
    dfh = -qg / (2.0 * sq * 0.5 * c_seg)
    s[2 * n - 1] = hl + dt * fh / (1.0 - dt * dfh)
    return s[0]


def check(value, plan):
    if value is None:
        return None
    step_s = plan.simulation.step_s
    seg_s = value.wave_travel_time_s / value.segments
    if seg_s < 5 * step_s:
        return (
            f"extensions.elastic_water_column.segments: {value.segments} segments of "
            f"{seg_s:.4g} s travel time each are too fine for simulation.step_s "
            f"{step_s:g} s; expected a segment's travel time of at least "
            f"5 steps ({5 * step_s:g} s): fewer segments or a smaller step_s"
        )
    return None


EXTENSION = Extension(
    key="elastic_water_column",
    annotation=ElasticWaterColumn | None,
    field=Field(None),
    slots=("ELASTIC", "NSEG", "L_SEG", "C_SEG", "PHI_SEG", "DT_L_SEG", "DT_C_SEG", "L_FIRST",
           "DT_L_FIRST"),
    pack=pack,
    point="conduit",
    functions={"active": active, "output": output, "advance": advance},
    initial_state=initial_state,
    neutral=None,
    on=ElasticWaterColumn(wave_travel_time_s=0.5, segments=10),
    settings=lambda v, plan: [("Penstock wave travel time Te", f"{v.wave_travel_time_s:g}", "s"),
                              ("Penstock segments", f"{v.segments}", "")],
    diagram=lambda v, plan: (f"elastic penstock\nTw = {plan.unit.tw_s:.2f} s, "
                             f"Te = {v.wave_travel_time_s:g} s\n{v.segments} segments"),
    linear=IGNORED,
    check=check,
    describe="the penstock's elasticity: pressure waves of travel time Te",
)


def finest_segments(wave_travel_time_s: float, step_s: float, most: int = 10) -> int:
    """The most segments (2 to ``most``) whose travel time holds 5 steps (:func:`check`)."""
    return int(np.clip(wave_travel_time_s / (5 * step_s), 2, most))


def column_step_s(wave_travel_time_s: float, step_s: float, sample_rate_hz: float,
                  segments: int = 6) -> float:
    """The integration step [s] a column of ``wave_travel_time_s`` needs for ``segments``
    segments (5 steps each, :func:`check`): ``step_s`` if it is fine enough, else the
    coarsest whole fraction of the sample interval that is (at most 1/64 of it).

    With fewer segments the lumped ladder's modes are too coarse: on a short penstock
    (Te 0.1 s at a 5 ms step, 3 segments) the misfit of a sweep through the 1/(4 Te)
    resonance has its minimum far from the true Te, and is not smooth in it.
    """
    if wave_travel_time_s >= 5 * segments * step_s * (1 - 1e-9):
        return step_s
    interval = 1.0 / sample_rate_hz
    for k in range(max(1, round(interval / step_s)), 65):
        if wave_travel_time_s >= 5 * segments * (interval / k) * (1 - 1e-9):
            return interval / k
    return interval / 64
