"""Pressurized conduits (methodology section 4.2): Equations 1-4, elastic column, surge tank.

Per unit: head on the rated net head Hr, flow on the rated flow Qr.
"""

from __future__ import annotations

import math

import numpy as np

from .jit import compiled

G_M_S2 = 9.81
"""Acceleration of gravity [m/s2]."""


def water_starting_time_s(rated_flow_m3s, rated_head_m, lengths_m, areas_m2, g_m_s2=G_M_S2):
    """Water starting time of pressurized conduits (Equation 1).

    .. math:: T_w = \\frac{Q_r}{g H_r} \\sum_i \\frac{L_i}{S_i}

    Parameters
    ----------
    rated_flow_m3s : float
        Rated flow Qr [m3/s].
    rated_head_m : float
        Rated net head Hr [m].
    lengths_m, areas_m2 : sequence of float
        Length [m] and section [m2] of each segment.

    Returns
    -------
    float
        Tw [s].
    """
    lengths = np.asarray(lengths_m, dtype=float)
    areas = np.asarray(areas_m2, dtype=float)
    if lengths.shape != areas.shape or lengths.size == 0:
        raise ValueError("lengths_m and areas_m2 need the same, non-zero number of segments")
    return float(rated_flow_m3s * np.sum(lengths / areas) / (g_m_s2 * rated_head_m))


def head_loss_coefficient_pu(head_loss_at_rated_flow_m, rated_head_m):
    """Friction-loss coefficient phi (Equations 2-3).

    .. math:: \\varphi = \\frac{J Q_r^2}{H_r}, \\quad \\text{loss} = J Q^2

    so that the loss at rated flow, ``head_loss_at_rated_flow_m = J Qr^2``, is ``phi`` pu of Hr.

    Returns
    -------
    float
        phi [pu head at 1 pu flow].
    """
    return head_loss_at_rated_flow_m / rated_head_m


@compiled
def rigid_column_dq_dt(head_in_pu, head_pu, flow_pu, water_starting_time_s, phi_pu):
    """Acceleration of the water in a rigid column (Equation 4, integrated for q).

    .. math:: T_w \\frac{dq}{dt} = h_{in} - h - \\varphi q |q|

    Returns
    -------
    float
        dq/dt [pu/s].
    """
    return (head_in_pu - head_pu - phi_pu * flow_pu * abs(flow_pu)) / water_starting_time_s


def elastic_first_resonance_hz(wave_travel_time_s, rigid_to_penstock_tw_ratio=0.0):
    """First resonance of a penstock closed at the turbine [Hz].

    Fed by a reservoir, the quarter wave: 1/(4 Te). Fed through a rigid conduit (an intake)
    of water starting time ``r`` times the penstock's own, the intake's inertia lowers it:
    ``f = x / (2 pi Te)`` with ``x`` in (0, pi/2] the root of ``cot x = r x`` (the head at the
    penstock's inlet is the intake's inertial drop; the penstock's surge impedance is
    Tp / Te).
    """
    if rigid_to_penstock_tw_ratio <= 0.0:
        return 1.0 / (4.0 * wave_travel_time_s)
    from scipy.optimize import brentq

    r = rigid_to_penstock_tw_ratio
    x = brentq(lambda x: math.cos(x) - r * x * math.sin(x), 1e-12, math.pi / 2)
    return x / (2.0 * math.pi * wave_travel_time_s)


def surge_tank_period_s(tunnel_length_m, tunnel_area_m2, tank_area_m2, g_m_s2=G_M_S2):
    """Period of the mass oscillation between tunnel and surge chamber, without losses.

    .. math:: T = 2 \\pi \\sqrt{\\frac{L A_s}{g A_t}}

    Returns
    -------
    float
        Period [s].
    """
    return 2.0 * math.pi * math.sqrt(tunnel_length_m * tank_area_m2 / (g_m_s2 * tunnel_area_m2))


def tank_filling_time_s(tank_area_m2, rated_head_m, rated_flow_m3s):
    """Storage constant of a surge chamber: the time rated flow takes to raise it by Hr [s].

    .. math:: C_s = \\frac{A_s H_r}{Q_r}
    """
    return tank_area_m2 * rated_head_m / rated_flow_m3s
