"""Surge tank between a headrace tunnel and the penstock: the mass oscillation."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from ...errors import SimulationError
from ..hydraulics import G_M_S2, tank_filling_time_s
from ..jit import compiled
from .base import IGNORED, Extension, Section

# slots; the step over the tunnel's Tw and the tank's filling time, dt / Tw and dt / F, packed
# (a division at every step kept the divider busy)
ON, TW_TUN, PHI_TUN, CS, HG, DT_TW, DT_CS = range(7)


class SurgeTank(Section):
    """Surge tank between a headrace tunnel and the penstock.

    With a surge chamber, the unit's ``water_starting_time_s`` is the penstock's (from the
    chamber to the turbine) and the chamber's level is the penstock's available head h_in.
    The tunnel's head loss is a part of the unit's ``head_loss_at_rated_flow_m`` (the measured
    gross-to-net loss), so the steady state is that of the plan without a tank.
    """

    # the physics is in the tunnel's water starting time and the tank's filling time, checked
    # with the unit's rated flow and head (Plan); the dimensions only need to be positive
    # (validation's surge-tank hypothesis writes a 1 m2 tunnel of the length its Tw needs)
    tunnel_length_m: float = Field(gt=0, le=1e10, description="Headrace tunnel length [m].")
    tunnel_area_m2: float = Field(gt=0, le=1e6, description="Headrace tunnel section [m2].")
    tank_area_m2: float = Field(gt=0, le=1e9, description="Surge chamber section [m2].")
    tunnel_head_loss_m: float = Field(
        0.0, ge=0, le=2000,
        description="Part of the head loss at rated flow that occurs in the tunnel [m].",
    )


def tunnel_water_starting_time_s(value, unit) -> float:
    """The headrace tunnel's water starting time (Equation 1 at the unit's rated values) [s]."""
    return unit.rated_flow_m3s * value.tunnel_length_m / (
        G_M_S2 * unit.rated_net_head_m * value.tunnel_area_m2)


def tunnel_length_m(tunnel_water_starting_time_s, unit, tunnel_area_m2=1.0) -> float:
    """The tunnel length of a water starting time, for a tunnel section (the inverse)."""
    return (tunnel_water_starting_time_s * G_M_S2 * unit.rated_net_head_m * tunnel_area_m2
            / unit.rated_flow_m3s)


def pack(value, k):
    if value is None:
        return (0.0, 0.0, 0.0, 0.0, k.gross_head_pu, 0.0, 0.0)
    u = k.plan.unit
    phi_tun = value.tunnel_head_loss_m / u.rated_net_head_m
    if phi_tun > k.penstock_loss_pu:
        raise SimulationError(
            "extensions.surge_tank.tunnel_head_loss_m: more than the unit's "
            f"head_loss_at_rated_flow_m ({u.head_loss_at_rated_flow_m:g} m)"
        )
    k.penstock_loss_pu -= phi_tun
    q0 = k.flow_pu
    k.inlet_head_pu = k.gross_head_pu - phi_tun * q0 * abs(q0)
    tw_tun = tunnel_water_starting_time_s(value, u)
    filling = tank_filling_time_s(value.tank_area_m2, u.rated_net_head_m, u.rated_flow_m3s)
    return (1.0, tw_tun, phi_tun, filling, k.gross_head_pu, k.dt_s / tw_tun, k.dt_s / filling)


def initial_state(packed, k):
    # [tunnel flow, tank level], steady: the tunnel carries the flow, the level is below the
    # reservoir by the tunnel's loss
    q0 = k.flow_pu
    return np.array([q0, packed["HG_TUN"] - packed["PHI_TUN"] * q0 * abs(q0)])


@compiled
def step(q, s, dt, h):
    """The tank's level ``s[1]`` is the penstock's inlet head; ``s`` is (tunnel flow, level)."""
    if q[ON] > 0.0:
        return s, s[1]
    return s, h


@compiled
def advance(q, s, dt, q_in, q_t):
    """The tunnel's flow and the tank's level after the step, (flow, level) [pu]."""
    if q[ON] > 0.0:
        q_tun = s[0]
        h_tank = s[1]
        q_tun += q[DT_TW] * (q[HG] - h_tank - q[PHI_TUN] * q_tun * abs(q_tun))
        h_tank += q[DT_CS] * (q_tun - q_in)
        return (q_tun, h_tank)
    return s


def check(value, plan):
    if value is None:
        return None
    u = plan.unit
    if value.tunnel_head_loss_m > u.head_loss_at_rated_flow_m:
        return (
            f"extensions.surge_tank.tunnel_head_loss_m: {value.tunnel_head_loss_m:g} m is "
            f"more than the unit's head_loss_at_rated_flow_m "
            f"({u.head_loss_at_rated_flow_m:g} m); expected a part of it"
        )
    tw_tunnel = tunnel_water_starting_time_s(value, u)
    if not 0.01 <= tw_tunnel <= 600:
        return (
            f"extensions.surge_tank.tunnel_length_m: the tunnel's {value.tunnel_length_m:g} "
            f"m of {value.tunnel_area_m2:g} m2 give a water starting time of "
            f"{tw_tunnel:.4g} s (Equation 1 at the unit's rated flow and head); expected "
            "0.01 to 600 s"
        )
    filling_s = tank_filling_time_s(value.tank_area_m2, u.rated_net_head_m, u.rated_flow_m3s)
    if not 1 <= filling_s <= 100_000:
        return (
            f"extensions.surge_tank.tank_area_m2: {value.tank_area_m2:g} m2 gives a "
            f"filling time A Hr / Qr of {filling_s:.4g} s at the unit's rated flow and "
            "head; expected 1 to 100000 s"
        )
    return None


def _settings(v, plan):
    u = plan.unit
    filling = tank_filling_time_s(v.tank_area_m2, u.rated_net_head_m, u.rated_flow_m3s)
    return [("Headrace tunnel water starting time", f"{tunnel_water_starting_time_s(v, u):.3g}",
             "s"),
            ("Surge chamber filling time", f"{filling:.4g}", "s"),
            ("Tunnel head loss at rated flow", f"{v.tunnel_head_loss_m:g}", "m")]


def _diagram(v, plan):
    u = plan.unit
    filling = tank_filling_time_s(v.tank_area_m2, u.rated_net_head_m, u.rated_flow_m3s)
    return (f"surge chamber (flow q)\ntunnel Tw = {tunnel_water_starting_time_s(v, u):.3g} s, "
            f"F = {filling:.4g} s")


@compiled
def active(q):
    """With a tank: without, :func:`step` is the identity and :func:`advance` does nothing."""
    return q[ON] > 0.0


EXTENSION = Extension(
    key="surge_tank",
    annotation=SurgeTank | None,
    field=Field(None),
    slots=("SURGE", "TW_TUN", "PHI_TUN", "CS", "HG_TUN", "DT_TW_TUN", "DT_CS"),
    pack=pack,
    point="head",
    functions={"step": step, "advance": advance, "active": active},
    initial_state=initial_state,
    scalars=("tunnel_flow_pu", "tank_level_pu"),
    neutral=None,
    on=SurgeTank(tunnel_length_m=2000, tunnel_area_m2=50, tank_area_m2=300),
    settings=_settings,
    diagram=_diagram,
    linear=IGNORED,
    check=check,
    describe="a headrace tunnel and a surge chamber upstream of the penstock (mass oscillation)",
)
