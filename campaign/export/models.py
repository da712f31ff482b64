"""The standard governor-turbine models the export writes, declared once.

Each :class:`StandardModel` lists its parameters in the order of the PSS/E record's CONs,
with their unit, their per-unit base, their bounds (the fit stays within them) and what is
known of their definition. :mod:`campaign.export.kernel` integrates them; the writers of
:mod:`campaign.export.formats` name them in each program's words.

HYGOV (PSS/E ``HYGOV``, PSLF ``hygov``, CIM ``GovHydro1``)
    Following the PSS/E model library's block diagram as ANDES implements it
    (``andes/models/governor/hygov.py``) and as PowerWorld and the CIM describe it::

        e   = Pref - dw - R c                      (R: permanent droop, on the desired gate c)
        e_f = e / (1 + s Tf)                       (filter)
        c   = (1 + s Tr) / (r Tr s) e_f            PI with temporary droop r, reset time Tr;
                                                   |dc/dt| <= VELM, GMIN <= c <= GMAX,
                                                   non-windup (the integral holds the limited c)
        g   = c / (1 + s Tg)                       (gate servomotor)
        h   = (q / g)^2,  dq/dt = (1 - h) / Tw     (rigid water column, no friction, head 1)
        Pm  = At h (q - qNL) - Dturb dw g

    Initialised as ANDES does: ``q0 = g0 = c0 = Pm0 / At + qNL``, ``h0 = 1``, ``Pref = R c0``.
    Confirmed: the CONs' order (ANDES's ``psse-dyr.yaml``), the structure (ANDES, PSD); the
    velocity limit acts on the desired gate c, not on the gate g (PSS/E's diagram as ANDES
    and PowerWorld draw it). Not confirmed against the PSS/E manual itself: the exact kind of
    the non-windup limit at GMAX/GMIN (taken as "the integral holds the limited output");
    PSLF's keyword names of ``hygov`` (``r, rr, tr, tf, tg, velm, gmax, gmin, tw, at, dturb,
    qnl`` with ``mwcap``); the HYGOV's dead band (``HYGOVDB`` in ANDES) is not written.

WPIDHY (PSS/E ``WPIDHY``, CIM ``GovHydroWPID``)
    Woodward PID hydro governor, following the PSS/E diagram as NREL's
    PowerSimulationsDynamics.jl implements it (``tg_models.jl``, ``WPIDHY``)::

        x1   = REG (Pe - Pref) / (1 + s Treg)      (droop on the electric power)
        e    = -dw - x1
        v    = (Kp + Ki/s + Kd s) / (1 + s Ta)^2 / (1 + s Tb) e    (a gate speed)
        g    = integral of v, VELMN <= v <= VELMX, GATMN <= g <= GATMX (a gate's stops)
        P(g) = straight lines through (G0, 0), (G1, P1), (G2, P2), (1, P3)
        Pm   = clip((1 - s Tw) / (1 + s Tw/2) P(g), PMIN, PMAX) - D dw

    The PID's output is the gate's *speed*: the plan's position-form PID (kp, ki, kd) maps
    to WPIDHY's Kd ~ kp, Kp ~ ki and Ki ~ 0 (the plan's kd has no counterpart). Confirmed:
    the 21 CONs' order (TREG, REG, KP, KI, KD, TA, TB, VELMX, VELMN, GATMX, GATMN, TW, PMAX,
    PMIN, D, G0, G1, P1, G2, P2, P3; PowerSystems.jl's ``WPIDHY`` and the CIM's
    ``GovHydroWPID`` field list); the transfer function of the PID and its lags (PSD). Not
    confirmed: the droop's sign (PSD's code adds ``REG (Pe - Pref)`` to the speed error with
    a plus; taken here as a droop, negative feedback, as REG's name and the CIM's
    "permanent droop" say); the gate limit's kind (PSD: a windup limit on the output; here the
    gate's stops clamp the integral: a non-windup limit); whether Treg lags the electric
    power (PSD) or the speed (the CIM calls Treg "speed detector time constant").
"""

from __future__ import annotations

from dataclasses import dataclass

from .kernel import HYGOV_CODE, WPIDHY_CODE

TURBINE = "turbine"
"""A power on the rated turbine power (the methodology's base; PSS/E needs the machine's MVA)."""
PER_TURBINE = "per turbine"
"""A value per unit of power on the rated turbine power (a droop on the power)."""


@dataclass(frozen=True)
class Param:
    """One parameter of a standard model.

    ``base`` is what its per unit is of: ``"s"`` for a time, ``"gate"`` (the servomotor's
    0 %/100 % calibration), ``"frequency"`` (per unit speed), ``"flow"`` (per unit of the
    flow at full gate and head 1), :data:`TURBINE` (a power on the rated turbine power: PSS/E
    writes it on the machine's MVA), :data:`PER_TURBINE` (speed per unit power), ``"-"``.
    """

    name: str  # the PSS/E CON's name
    description: str
    unit: str
    base: str
    lower: float
    upper: float
    cim: str  # the CIM attribute
    pslf: str | None = None  # PSLF keyword (None: not in the PSLF record)


@dataclass(frozen=True)
class StandardModel:
    """A standard governor-turbine model: its names in the programs, its parameters in the
    PSS/E CONs' order, which of them the fit adjusts, and the kernel's code."""

    name: str
    code: int
    psse: str
    pslf: str | None
    cim: str
    description: str
    params: tuple[Param, ...]
    fitted: tuple[str, ...]
    compared: tuple[str, ...]  # the bench signals the model gives and the fit compares

    def index(self, name: str) -> int:
        return [p.name for p in self.params].index(name)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.params)


HYGOV = StandardModel(
    name="HYGOV",
    code=HYGOV_CODE,
    psse="HYGOV",
    pslf="hygov",
    cim="GovHydro1",
    description="Hydro turbine-governor: PI with temporary droop, gate servomotor, rigid "
                "nonlinear water column (IEEE Working Group 1992)",
    params=(
        Param("R", "Permanent droop (speed per unit desired gate)", "pu/pu", "gate", 0.001, 0.5,
              "rperm", "r"),
        Param("r", "Temporary droop", "pu/pu", "gate", 0.01, 5.0, "rtemp", "rr"),
        Param("Tr", "Governor (dashpot) time constant", "s", "s", 0.05, 50.0, "tr", "tr"),
        Param("Tf", "Filter time constant", "s", "s", 0.005, 1.0, "tf", "tf"),
        Param("Tg", "Gate servomotor time constant", "s", "s", 0.01, 5.0, "tg", "tg"),
        Param("VELM", "Gate velocity limit (on the desired gate)", "pu/s", "gate", 0.005, 2.0,
              "velm", "velm"),
        Param("GMAX", "Maximum gate opening", "pu", "gate", 0.0, 1.5, "gmax", "gmax"),
        Param("GMIN", "Minimum gate opening", "pu", "gate", -0.1, 1.0, "gmin", "gmin"),
        Param("TW", "Water inertia time constant", "s", "s", 0.1, 10.0, "tw", "tw"),
        Param("At", "Turbine gain", "pu/pu", TURBINE, 0.5, 3.0, "at", "at"),
        Param("Dturb", "Turbine damping", "pu/pu", TURBINE, 0.0, 5.0, "dturb", "dturb"),
        Param("qNL", "No-load flow", "pu", "flow", 0.0, 0.5, "qnl", "qnl"),
    ),
    fitted=("R", "r", "Tr", "Tf", "Tg", "TW", "At", "qNL"),
    compared=("pid_out", "gate", "TU_pelec", "freq_dev"),
)

WPIDHY = StandardModel(
    name="WPIDHY",
    code=WPIDHY_CODE,
    psse="WPIDHY",
    pslf=None,
    cim="GovHydroWPID",
    description="Woodward PID hydro governor: droop on the electric power, PID giving the "
                "gate speed, three-segment gate-power curve, linear water column",
    params=(
        Param("TREG", "Droop's (electric power) lag", "s", "s", 0.0, 5.0, "treg"),
        Param("REG", "Permanent droop on the electric power", "pu/pu", PER_TURBINE, 0.001, 0.5,
              "reg"),
        Param("KP", "Proportional gain (of the gate speed)", "pu/s", "gate", 0.0, 20.0, "kp"),
        Param("KI", "Integral gain (of the gate speed)", "pu/s^2", "gate", 0.0, 10.0, "ki"),
        Param("KD", "Derivative gain (of the gate speed)", "pu", "gate", 0.0, 50.0, "kd"),
        Param("TA", "PID's lag time constant (twice)", "s", "s", 0.005, 2.0, "ta"),
        Param("TB", "Gate servo time constant", "s", "s", 0.005, 5.0, "tb"),
        Param("VELMX", "Maximum gate opening speed", "pu/s", "gate", 0.001, 2.0, "velmax"),
        Param("VELMN", "Maximum gate closing speed (negative)", "pu/s", "gate", -2.0, -0.001,
              "velmin"),
        Param("GATMX", "Maximum gate opening", "pu", "gate", 0.0, 1.5, "gatmax"),
        Param("GATMN", "Minimum gate opening", "pu", "gate", -0.1, 1.0, "gatmin"),
        Param("TW", "Water inertia time constant", "s", "s", 0.1, 10.0, "tw"),
        Param("PMAX", "Maximum mechanical power", "pu", TURBINE, 0.0, 2.0, "pmax"),
        Param("PMIN", "Minimum mechanical power", "pu", TURBINE, -1.0, 1.0, "pmin"),
        Param("D", "Turbine damping", "pu/pu", TURBINE, 0.0, 5.0, "d"),
        Param("G0", "Gate at no load (0: the CIM has no G0)", "pu", "gate", 0.0, 0.5, ""),
        Param("G1", "Gate, point 1", "pu", "gate", 0.05, 0.95, "gv1"),
        Param("P1", "Power at G1", "pu", TURBINE, 0.0, 1.5, "pgv1"),
        Param("G2", "Gate, point 2", "pu", "gate", 0.1, 0.99, "gv2"),
        Param("P2", "Power at G2", "pu", TURBINE, 0.0, 1.5, "pgv2"),
        Param("P3", "Power at full gate (1 pu)", "pu", TURBINE, 0.0, 2.0, "pgv3"),
    ),
    fitted=("TREG", "REG", "KP", "KI", "KD", "TA", "TB", "TW", "P1", "P2", "P3"),
    compared=("gate", "TU_pelec", "freq_dev"),
)

MODELS = {m.name: m for m in (HYGOV, WPIDHY)}
"""The standard models by name (``campaign export --model``, case-insensitive)."""
