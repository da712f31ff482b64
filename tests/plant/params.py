"""The plant's own physical parameters, turbine characteristic and steady state.

Everything here is in SI or nameplate units (MW, MVA, m, m2, m3/s, s, mm) and uses nothing of
``campaign``: the plant's numbers are its own. :mod:`tests.plant.plans` turns the nameplate
part of them into a plan the way an engineer would before the tests (and never reads the
hidden effects).

The turbine (a choice of this plant, not the methodology's Equation 7)
---------------------------------------------------------------------
Flow: ``Q = Qr * flow_gain * qd(G_w) * sqrt(H / Hr) * (1 + a12 dw)`` with the discharge curve
``qd(G) = C (1 - exp(-(G - G0) / W))`` (G0 = 0.157: the no-flow stroke; a small leakage below).
Power: hill-chart-like, ``P = rho g Q H eta(x, y) * power_gain * (H/Hr)^head_power_exponent``
where ``x = Q / (Qr sqrt(H/Hr))`` is the unit discharge and ``y = (1 + dw) / sqrt(H/Hr)`` the
unit speed, both per unit of their rated values, and
``eta(x, y) = E (1 - XN / x) (1 - K (x - XO)^2) (1 - KN (y - 1)^2)``.
At rated head and speed this is close to (not equal to) Equations 8-9 of the methodology;
at another head the efficiency follows the unit discharge (the similarity law), not the flow
as the plan's model ``p = h P(q)`` assumes. ``head_law='flow'`` evaluates it at the flow
instead (``x = Q / Qr``, ``y = 1 + dw``), which is what the plan's model does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from scipy.optimize import brentq

RHO = 1000.0  # water density [kg/m3]
G = 9.81  # gravity [m/s2]

# discharge curve qd(G) and efficiency eta(x, y) of this plant
QD_C, QD_G0, QD_W = 1.77, 0.157, 1.0
ETA_E, ETA_XN, ETA_XO, ETA_K, ETA_KN = 1.142, 0.095, 0.70, 0.85, 0.5
LEAK = 0.002  # flow through the closed gate [pu of Qr per unit stroke below G0]


@dataclass
class Conduit:
    name: str
    length_m: float
    area_m2: float


def _default_conduits():
    return [Conduit("intake", 30.0, 60.0), Conduit("penstock", 180.0, 38.5)]


@dataclass
class PssBand:
    washout_s: float = 10.0
    gain_pu: float = 6.0
    lead_lags: list = field(default_factory=lambda: [(1.0, 0.5)])  # (lead_s, lag_s)


@dataclass
class PlantParams:
    """The unit, its governor, its servomotor, the bench, and the hidden effects.

    The first blocks are what the nameplate and the panel say; the last block holds the
    effects, each at its neutral value by default.
    """

    # --- generator and turbine nameplate
    rated_mva: float = 100.0
    rated_turbine_mw: float = 95.0
    rated_head_m: float = 60.0
    rated_flow_m3s: float = 170.0
    rated_efficiency: float = 0.95
    rated_frequency_hz: float = 60.0
    gross_head_m: float = 61.0
    head_loss_m: float = 2.0  # at rated flow, reservoir to turbine
    conduits: list = field(default_factory=_default_conduits)  # the last one is the penstock
    inertia_s: float = 3.0  # H on rated MVA
    xq_pu: float = 0.65  # on rated MVA
    ra_pu: float = 0.003
    emf_pu: float | None = None  # voltage behind Xq (None: unity power factor at the bus)
    damper_pu: float = 9.5  # damping of the rotor swing [pu power on MVA / pu speed]
    grid_x_pu: float = 0.25  # step-up transformer + grid, on rated MVA
    stroke_closed_mm: float = 12.0
    stroke_open_mm: float = 512.0
    a12: float = 0.0
    # --- governor (as set on the panel)
    kp: float = 2.0
    ki_per_s: float = 0.4
    kd_s: float = 0.3
    derivative_filter_s: float = 0.2
    droop: float = 0.05
    feedback: str = "gate"  # 'gate' or 'power'
    power_feedback_base_mw: float = 95.0
    power_transducer_s: float = 0.1
    frequency_transducer_s: float = 0.02
    dead_band_pu: float = 0.0
    output_min: float = 0.0
    output_max: float = 1.0
    derivative_on: str = "error"  # 'error' (incl. the droop feedback) or 'frequency'
    # --- servomotor (vendor's datasheet)
    valve_gain_per_s: float = 8.0
    valve_time_constant_s: float = 0.05
    opening_rate_pu_s: float = 0.10
    closing_rate_pu_s: float = 0.125
    gate_min: float = 0.0
    gate_max: float = 1.0
    # --- the bench
    pelec_filter_s: float = 0.02
    pmec_estimator_s: float = 0.15
    bench_ra_pu: float | None = None  # the bench's estimate of Ra (the true one if None)
    island_load_damping_pu: float = 1.0  # on the rated turbine power
    island_dpm_dw_pu: float = 0.0
    island_freq_min_pu: float = -0.05
    island_freq_max_pu: float = 0.05
    pss_bands: list = field(default_factory=lambda: [PssBand()])
    pss_limit_pu: float = 0.1
    exciter_gain: float = 200.0
    voltage_transducer_s: float = 0.02
    load_np: float = 1.5
    # --- hidden effects (neutral values)
    servo_dead_time_s: float = 0.0
    opening_rate_factor: float = 1.0  # true opening rate / datasheet rate
    closing_rate_factor: float = 1.0
    backlash_mm: float = 0.0  # total width between the servomotor and the wicket gates
    backlash_start: str = "opened"  # 'opened' (last move opened), 'closed', 'middle'
    frequency_dead_band_pu: float = 0.0  # a dead band the panel does not show
    water_inertia_factor: float = 1.0  # true sum(L/A) / the drawings' sum(L/A)
    penstock_wave_speed_m_s: float | None = None  # elastic penstock if given (Te = L / a)
    tunnel_length_m: float = 0.0  # surge tank: headrace tunnel upstream of a chamber
    tunnel_area_m2: float = 50.0
    chamber_area_m2: float = 200.0
    tunnel_loss_share: float = 0.5  # share of head_loss_m in the tunnel
    tailwater_rise_m_per_m3s: float = 0.0
    tailwater_lag_s: float = 0.0
    power_transducer_lag_s: float = 0.0  # extra lag of the measured electric power
    flow_gain: float = 1.0
    power_gain: float = 1.0
    head_power_exponent: float = 0.0  # extra (H/Hr)^k on the power
    head_law: str = "similarity"  # 'similarity' or 'flow' (see the module docstring)
    frequency_delay_s: float = 0.0  # dead time of the governor's frequency measurement
    tu_pelec_is_pmec: bool = False  # the bench's TU_pelec is the turbine power (no swing)
    # outside the project's library
    stiction_mm: float = 0.0  # the gate breaks away at this position error, stops at 1/10
    output_filter_s: float = 0.0  # a first-order filter on the governor's output
    # --- conventions: how this unit, its governor and the bench really are, where the
    # nameplate and the panel say nothing (tests.plant.conventions draws them; the defaults
    # are the plant's first choices)
    frequency_transducer_order: int = 1  # 1, or 2: two lags of half the time constant each
    stroke_transducer_s: float = 0.0  # lag of the stroke the droop feeds back
    pid_cycle_s: float = 0.0  # 0: a continuous PID; else a digital one, its output held
    derivative_input: str = "filtered"  # the derivative's frequency: 'filtered' or 'raw'
    anti_windup: str = "conditional"  # 'conditional', 'clamp' or 'back_calculation'
    valve_law: str = "hard"  # the valve's speed saturation: 'hard', 'smooth' or 'knee'
    valve_order: int = 1  # 1: a first-order valve; 2: second order of damping valve_damping
    valve_damping: float = 0.8
    eta_k: float = ETA_K  # the efficiency hill's curvature in the unit discharge
    eta_xo: float = ETA_XO  # its best unit discharge
    eta_kn: float = ETA_KN  # its curvature in the unit speed (the speed dependence)
    generator_model: str = "classical"  # 'classical' (E constant) or 'flux_decay'
    flux_decay_s: float = 5.0  # T'd0 of the 'flux_decay' model
    flux_decay_gain_pu: float = 1.0  # Xd - X'd of the 'flux_decay' model [pu on MVA]
    integrator: str = "rk4"  # 'rk4', 'rk3' or 'rk2' (Heun), at the step dt_s
    dt_s: float = 0.002

    # ------------------------------------------------------------------ derived
    @property
    def stroke_span_mm(self) -> float:
        return self.stroke_open_mm - self.stroke_closed_mm

    def sum_l_over_a(self, conduits=None) -> float:
        return sum(c.length_m / c.area_m2 for c in (conduits or self.conduits))

    @property
    def tw_s(self) -> float:
        """Water starting time from reservoir (or chamber) to turbine, Equation 1 [s]."""
        return (self.rated_flow_m3s * self.water_inertia_factor * self.sum_l_over_a()
                / (G * self.rated_head_m))

    @property
    def tw_penstock_s(self) -> float:
        return (self.rated_flow_m3s * self.water_inertia_factor
                * self.sum_l_over_a(self.conduits[-1:]) / (G * self.rated_head_m))

    @property
    def te_s(self) -> float | None:
        a = self.penstock_wave_speed_m_s
        return None if a is None else self.conduits[-1].length_m / a

    @property
    def surge_tank(self) -> bool:
        return self.tunnel_length_m > 0.0

    @property
    def tw_tunnel_s(self) -> float:
        return (self.rated_flow_m3s * self.tunnel_length_m / self.tunnel_area_m2
                / (G * self.rated_head_m))

    @property
    def chamber_filling_s(self) -> float:
        """F = A_chamber Hr / Qr: seconds to raise the chamber by Hr at rated flow."""
        return self.chamber_area_m2 * self.rated_head_m / self.rated_flow_m3s

    @property
    def phi_total(self) -> float:
        return self.head_loss_m / self.rated_head_m

    @property
    def two_h_mws(self) -> float:
        """2 H S [MW s]: the rotor's stored energy doubled."""
        return 2.0 * self.inertia_s * self.rated_mva


# ---------------------------------------------------------------------- turbine


def discharge(p: PlantParams, g: float) -> float:
    """qd(G): flow at rated head and speed [pu of Qr] through the water-side stroke G."""
    if g <= QD_G0:
        return max(LEAK * (1.0 + (g - QD_G0)), 1e-4) * p.flow_gain
    return (QD_C * (1.0 - math.exp(-(g - QD_G0) / QD_W)) + LEAK) * p.flow_gain


def efficiency(x: float, y: float, k: float = ETA_K, xo: float = ETA_XO,
               kn: float = ETA_KN) -> float:
    """eta(x, y): x the unit discharge, y the unit speed, per unit of their rated values;
    ``k``, ``xo`` and ``kn`` the hill's shape (the plant's :attr:`PlantParams.eta_k`...)."""
    x = max(x, 1e-3)
    return ETA_E * (1.0 - ETA_XN / x) * (1.0 - k * (x - xo) ** 2) * (
        1.0 - kn * (y - 1.0) ** 2)


def turbine_power_mw(p: PlantParams, q: float, h: float, dw: float = 0.0) -> float:
    """Mechanical power [MW] at the flow q [pu Qr], net head h [pu Hr], speed deviation dw."""
    if h <= 1e-6:
        return 0.0
    if p.head_law == "similarity":
        sh = math.sqrt(h)
        x, y = q / sh, (1.0 + dw) / sh
    else:
        x, y = q, 1.0 + dw
    power = (RHO * G * q * p.rated_flow_m3s * h * p.rated_head_m
             * efficiency(x, y, p.eta_k, p.eta_xo, p.eta_kn) / 1e6)
    if p.head_power_exponent:
        power *= h ** p.head_power_exponent
    return power * p.power_gain


def rated_head_curves(p: PlantParams, g: float) -> tuple[float, float]:
    """Flow [m3/s] and power [MW] at the stroke g, with the NET head at its rated value."""
    q = discharge(p, g)
    return q * p.rated_flow_m3s, turbine_power_mw(p, q, 1.0)


# ---------------------------------------------------------------------- steady state


@dataclass
class Steady:
    gate_water: float  # stroke the water sees [pu]
    gate: float  # servomotor stroke [pu]
    flow: float  # [pu Qr]
    head: float  # net head [pu Hr]
    power_mw: float  # mechanical = air-gap power
    gross: float  # gross head [pu Hr]


def backlash_offset(p: PlantParams) -> float:
    """Servo stroke minus water-side stroke at the start [pu] (the backlash's start)."""
    half = 0.5 * p.backlash_mm / p.stroke_span_mm
    return {"opened": half, "closed": -half, "middle": 0.0}[p.backlash_start]


def flow_at(p: PlantParams, g_water: float, gross: float) -> tuple[float, float]:
    """Steady flow and net head [pu] at a water-side stroke and gross head [pu]."""
    qd = discharge(p, g_water)
    q = qd * math.sqrt(gross / (1.0 + p.phi_total * qd * qd))
    return q, gross - p.phi_total * q * q


def steady_state(p: PlantParams, power_mw: float, gross_head_m: float | None = None) -> Steady:
    """The stroke that gives ``power_mw`` at the gross head, by a root search on the stroke."""
    gross = (gross_head_m or p.gross_head_m) / p.rated_head_m

    def miss(g):
        q, h = flow_at(p, g, gross)
        return turbine_power_mw(p, q, h) - power_mw

    lo, hi = QD_G0 + 0.02, 1.2
    if miss(lo) > 0 or miss(hi) < 0:
        raise ValueError(f"{power_mw} MW is out of reach at {gross * p.rated_head_m:g} m")
    gw = brentq(miss, lo, hi, xtol=1e-12)
    q, h = flow_at(p, gw, gross)
    return Steady(gw, gw + backlash_offset(p), q, h, turbine_power_mw(p, q, h), gross)
