"""The generator swinging against the grid (or the bench's island), in per unit of the turbine.

The manufacturer gives the inertia constant and the reactances on the rated MVA; the model's
powers are on the rated turbine power (Equations 8-10), so both are converted here, once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class SwingConstants:
    """The swing equation's constants on the rated turbine power.

    Attributes
    ----------
    two_h_s : float
        2 H, the unit's inertia constant doubled [s], on the rated turbine power.
    synchronizing_pu_per_rad : float
        Ks = 1 / (xq + x_grid), on the rated turbine power [pu per rad].
    damping_pu : float
        The grid's damping [pu power per pu speed].
    w0_rad_s : float
        Rated angular frequency 2 pi f0 [rad/s].
    """

    two_h_s: float
    synchronizing_pu_per_rad: float
    damping_pu: float
    w0_rad_s: float


def swing_constants(unit, grid) -> SwingConstants:
    """The swing equation's constants of the plan's ``unit`` and ``grid`` sections."""
    h_turb = unit.inertia_constant_s * unit.rated_mva / unit.rated_turbine_power_mw
    x_total = unit.xq_pu + grid.reactance_pu
    return SwingConstants(
        two_h_s=2.0 * h_turb,
        synchronizing_pu_per_rad=(1.0 / x_total) * unit.rated_mva / unit.rated_turbine_power_mw,
        damping_pu=grid.damping_pu,
        w0_rad_s=2.0 * math.pi * unit.rated_frequency_hz,
    )
