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

import math

import numpy as np
from pydantic import Field

from ..jit import compiled
from .base import IGNORED, Extension, Section

# slots; the step over a segment's inertia and storage, dt / L and dt / C, packed (a division
# at every step kept the divider busy); the first segment's inertia holds the rigid
# intake's; a column whose segments are shorter than 5 steps is advanced in SUB sub-steps of
# DT_SUB each (the rest of the loop keeps its step), the dt / L-type slots over one sub-step
ON, NSEG, L_SEG, C_SEG, PHI_SEG, DT_L, DT_C, L_FIRST, DT_L_FIRST, SUB, DT_SUB = range(11)
SUBSTEP_SEGMENT = 5
"""Sub-steps a segment's travel time holds at least (the explicit step's margin)."""
MOST_SUBSTEPS = 100
"""Sub-steps a plan's column may need at most (:func:`check`)."""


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
        return (0.0,) * 11
    n = value.segments
    tw = k.water_starting_time_s
    tw_rigid = rigid_share(value, k.plan.unit) * tw
    tp = tw - tw_rigid  # the penstock's own
    l_seg = tp / n
    c_seg = value.wave_travel_time_s**2 / (tp * n)
    l_first = l_seg + tw_rigid
    m = substeps(value.wave_travel_time_s, n, k.dt_s)
    dt = k.dt_s / m
    return (1.0, n, l_seg, c_seg, k.penstock_loss_pu / n, dt / l_seg, dt / c_seg,
            l_first, dt / l_first, m, dt)


def substeps(wave_travel_time_s: float, segments: int, step_s: float) -> int:
    """The sub-steps of one step that give each segment's travel time ``SUBSTEP_SEGMENT`` of
    them (1 when the step is fine enough)."""
    need = SUBSTEP_SEGMENT * segments * step_s / wave_travel_time_s
    return max(1, math.ceil(need - 1e-9))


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


@compiled(inline=True)
def output(q, s, qg):
    """Head and flow at the turbine: the last node's head through the gate."""
    n = int(q[NSEG])
    head = s[2 * n - 1]
    return head, qg * np.sqrt(head if head > 0.0 else 0.0)


@compiled(inline=True)
def _pass(q, s, dt, h_in, qg):
    """One (sub-)step ``dt`` of the column: every segment's flow from the heads at its ends
    (before the step), then every head between two segments from their new flows; the
    turbine node last. Two plain loops, which the compiler unrolls and vectorises."""
    n = int(q[NSEG])
    dt_l = q[DT_L]  # dt / L_SEG
    dt_c = q[DT_C]  # dt / C_SEG
    c_seg = q[C_SEG]
    phi_seg = q[PHI_SEG]
    flows = s[:n]
    heads = s[n:]
    # the first segment's inertia holds the rigid intake's
    flows[0] += q[DT_L_FIRST] * (h_in - heads[0] - phi_seg * flows[0] * abs(flows[0]))
    for i in range(1, n):
        flows[i] += dt_l * (heads[i - 1] - heads[i] - phi_seg * flows[i] * abs(flows[i]))
    for i in range(n - 1):
        heads[i] += dt_c * (flows[i] - flows[i + 1])
    # turbine node, half a segment's storage, linearly implicit
    last = heads[n - 1]
    hl = last if last > 1e-9 else 1e-9
    sq = np.sqrt(hl)
    fh = (flows[n - 1] - qg * sq) / (0.5 * c_seg)
    dfh = -qg / (2.0 * sq * 0.5 * c_seg)
    heads[n - 1] = hl + dt * fh / (1.0 - dt * dfh)


@compiled(inline=True)
def advance(q, s, dt, h_in, qg):
    """One step of the segments' flows ``s[:n]`` and heads ``s[n:]``; the inlet flow after it
    (a step fine enough for the segments: :func:`sub_stepped`)."""
    _pass(q, s, dt, h_in, qg)
    return s[0]


@compiled
def sub_stepped(q):
    """Whether the column needs sub-steps (the kernel then calls :func:`advance_sub_steps`)."""
    return q[SUB] > 1.0


@compiled
def advance_sub_steps(q, s, dt, h_in, qg):
    """:func:`advance` in ``SUB`` sub-steps of ``DT_SUB``."""
    for _ in range(int(q[SUB])):
        _pass(q, s, q[DT_SUB], h_in, qg)
    return s[0]


def check(value, plan):
    if value is None:
        return None
    step_s = plan.simulation.step_s
    m = substeps(value.wave_travel_time_s, value.segments, step_s)
    if m > MOST_SUBSTEPS:
        return (
            f"extensions.elastic_water_column.segments: {value.segments} segments of "
            f"{value.wave_travel_time_s / value.segments:.4g} s travel time each need {m} "
            f"sub-steps of simulation.step_s {step_s:g} s; expected at most {MOST_SUBSTEPS}: "
            "fewer segments or a smaller step_s"
        )
    return None


EXTENSION = Extension(
    key="elastic_water_column",
    annotation=ElasticWaterColumn | None,
    field=Field(None),
    slots=("ELASTIC", "NSEG", "L_SEG", "C_SEG", "PHI_SEG", "DT_L_SEG", "DT_C_SEG", "L_FIRST",
           "DT_L_FIRST", "SEG_SUBSTEPS", "DT_SEG_SUBSTEP"),
    pack=pack,
    point="conduit",
    functions={"active": active, "output": output, "advance": advance,
               "sub_stepped": sub_stepped, "advance_sub_steps": advance_sub_steps},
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


def finest_segments(wave_travel_time_s: float, step_s: float, most: int = 10,
                    least: int = 6) -> int:
    """The segments for a column: as many (up to ``most``) as hold 5 steps each, and at
    least ``least`` (sub-stepped then, :func:`substeps`): with fewer, a short penstock's
    ladder is too coarse (Te 0.1 s at a 5 ms step in 3 segments: the misfit of a sweep
    through the 1/(4 Te) resonance has its minimum far from the true Te, and is not smooth
    in it)."""
    return int(np.clip(wave_travel_time_s / (SUBSTEP_SEGMENT * step_s), least, most))
