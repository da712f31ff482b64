"""Simulate one test of a plan: the plan's data in per unit, the disturbance, the loop.

The one entry point is :func:`simulate`; it returns a :class:`SimulationResult` with
``time_s`` and the bench's signals by name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import SimulationError
from ..model.blocks import lag_gain
from ..model.extensions import POINTS, REGISTRY, Packing
from ..model.generator import swing_constants
from ..model.hydraulics import head_loss_coefficient_pu
from ..model.steady_state import InitialConditions, OperatingState, initial_conditions
from ..model.turbine import characteristics_from_plan
from ..plan.schema import Plan, Test
from ..procedures import drive
from ..trace import Trace
from . import disturbances as dist
from .kernel import BAND_WIDTH, LAYOUT, N_OUT, N_PARAMS, OUT, SLOTS, P, run_kernel


@dataclass(frozen=True, kw_only=True)
class SimulationResult(Trace):
    """One simulated test: a :class:`~campaign.trace.Trace` with the simulation's own facts.

    Attributes
    ----------
    time_s : ndarray
        Time from the start of the record [s]; the disturbance is at ``start_s``.
    signals : dict of ndarray
        Every signal of :data:`campaign.signals.TABLE` by its bench name, per unit (bases in
        :data:`campaign.signals.BASES`).
    start_s : float
        Time of the disturbance [s].
    initial : InitialConditions
    stop_time_s : float or None
        When the closed-loop disturbance was stopped at a frequency limit [s].
    freq_dev_range_pu : (float, float)
        Lowest and highest simulated island frequency deviation [pu].
    step_s : float
        The integration step [s].
    """

    initial: InitialConditions
    freq_dev_range_pu: tuple[float, float] = (0.0, 0.0)
    step_s: float = 0.001


# ----------------------------------------------------------------- parameters


def _effective_governor(plan: Plan, test: Test):
    gov = plan.governor
    if test.governor is not None:
        changes = {k: v for k, v in test.governor.model_dump().items() if v is not None}
        gov = gov.model_copy(update=changes)
    feedback = test.feedback or gov.feedback
    return gov, feedback


def _valve_arrays(servo):
    vc = servo.valve_characteristic
    if vc is None:
        return np.array([0.0, 1.0]), np.zeros((2, 1)), 0.0
    o = np.asarray(vc.opening_pu, dtype=float)
    s = np.asarray(vc.speed_pu_per_s, dtype=float)
    breaks = np.concatenate([[o[0] - 1e3], o, [o[-1] + 1e3]])
    slopes = np.diff(s) / np.diff(o)
    c = np.zeros((2, o.size + 1))
    c[:, 0] = [0.0, s[0]]
    c[0, 1:-1] = slopes
    c[1, 1:-1] = s[:-1]
    c[:, -1] = [0.0, s[-1]]
    return breaks, c, 1.0


def _pss_bands(plan: Plan, dt: float):
    bands = np.zeros(3 * BAND_WIDTH)
    if plan.pss is None:
        return bands, 0
    for b, band in enumerate(plan.pss.bands):
        base = b * BAND_WIDTH
        bands[base + 0] = lag_gain(dt, band.washout_s)
        bands[base + 1] = band.gain_pu
        for j, ll in enumerate(list(band.lead_lags) + [None] * (2 - len(band.lead_lags))):
            if ll is None:
                bands[base + 2 + 2 * j] = 1.0  # pass-through
                bands[base + 3 + 2 * j] = 1.0
            else:
                bands[base + 2 + 2 * j] = ll.lead_s / ll.lag_s
                bands[base + 3 + 2 * j] = lag_gain(dt, ll.lag_s)
    return bands, len(plan.pss.bands)


@dataclass(frozen=True)
class _Setup:
    p: np.ndarray
    states: tuple  # (every extension's initial states, the offsets of each)
    bands: np.ndarray
    curves: tuple
    initial: InitialConditions
    state: OperatingState


def _pack_extensions(plan: Plan, p: np.ndarray, k: Packing) -> tuple:
    """Fill every extension's slots of ``p``; return its initial states and their offsets."""
    order = sorted(range(len(REGISTRY)), key=lambda i: POINTS.index(REGISTRY[i].point))
    states = [None] * len(REGISTRY)
    for i in order:
        ext = REGISTRY[i]
        value = getattr(plan.extensions, ext.key)
        values = tuple(float(v) for v in ext.pack(value, k))
        first, end = LAYOUT[i]
        if len(values) != end - first:
            raise RuntimeError(f"extension {ext.key}: pack() gave {len(values)} values for "
                               f"its {end - first} slots {ext.slots}")
        p[first:end] = values
        state = ext.initial_state(dict(zip(ext.slots, values, strict=True)), k)
        states[i] = np.asarray(state, dtype=float).ravel()
        if ext.scalars and states[i].size != len(ext.scalars):
            raise RuntimeError(f"extension {ext.key}: initial_state() gave {states[i].size} "
                               f"values for its {len(ext.scalars)} scalars {ext.scalars}")
    offsets = np.cumsum([0] + [s.size for s in states]).astype(np.int64)
    return np.concatenate(states + [np.zeros(0)]), offsets


def build_setup(plan: Plan, test: Test, turbine_model: str | None = None) -> _Setup:
    """Pack a plan's test into the kernel's parameter arrays (all per unit)."""
    u, gov_plan, sv, isl = plan.unit, plan.governor, plan.servo, plan.island
    gov, feedback = _effective_governor(plan, test)
    del gov_plan
    dt = plan.simulation.step_s
    model = turbine_model or plan.simulation.turbine_model
    ch = characteristics_from_plan(u)
    ic, st = initial_conditions(plan, test, ch, model)

    p = np.full(N_PARAMS, np.nan)  # every slot is filled below, or it is an error
    p[P.DT] = dt
    # what the disturbance drives: the frequency injected, the gate's set point, the load
    p[P.MODE] = drive(test.disturbance).kernel_mode
    p[P.EMULATION] = 1.0 if isl.emulation == "island" else 0.0
    p[P.TURBINE] = {"characteristic": 0, "ieee": 1, "linear": 2}[model]

    p[P.KP] = gov.kp
    p[P.KI] = gov.ki_per_s
    p[P.KD_OVER_TD] = gov.kd_s / gov.derivative_filter_s
    p[P.A_TD] = lag_gain(dt, gov.derivative_filter_s)
    p[P.D_SHARE] = gov.derivative_frequency_share
    p[P.R] = gov.permanent_droop_pu
    p[P.FB] = {"gate": 0, "pid_output": 1, "power": 2}[feedback]
    p[P.A_PT] = lag_gain(dt, gov.power_transducer_s)
    p[P.A_TF] = lag_gain(dt, gov.frequency_transducer_s)
    p[P.DB] = gov.dead_band_pu
    p[P.UMIN] = gov.output_min_pu
    p[P.UMAX] = gov.output_max_pu
    p[P.REF0] = st.power_pu if feedback == "power" else st.stroke_pu

    p[P.KV] = sv.valve_gain_per_s
    p[P.A_TV] = lag_gain(dt, sv.valve_time_constant_s)
    v_breaks, v_coefs, p[P.VALVE_TABLE] = _valve_arrays(sv)
    p[P.OPEN_RATE] = sv.opening_rate_pu_per_s
    p[P.CLOSE_RATE] = sv.closing_rate_pu_per_s
    p[P.GMIN] = sv.position_min_pu
    p[P.GMAX] = sv.position_max_pu

    tw = u.tw_s
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    k = Packing(plan=plan, test=test, dt_s=dt, gross_head_pu=st.gross_head_pu,
                stroke_pu=st.stroke_pu, flow_pu=st.flow_pu, head_pu=st.head_pu,
                power_pu=st.power_pu, water_starting_time_s=tw, penstock_loss_pu=phi,
                inlet_head_pu=st.gross_head_pu)
    states = _pack_extensions(plan, p, k)
    p[P.TW] = tw
    p[P.PHI] = k.penstock_loss_pu  # less what a surge tank's tunnel takes
    p[P.HG] = st.gross_head_pu
    p[P.A12] = u.a12
    p[P.AB22] = u.ab22
    p[P.HEAD_EXP] = u.power_head_exponent if model == "characteristic" else 1.0
    p[P.QNL] = p[P.AT] = 0.0
    if model == "ieee":
        qnl = ch.no_load_flow_pu()
        p[P.QNL] = qnl
        p[P.AT] = float(ch.power_at_rated_head_pu(1.0)) / (1.0 - qnl)
    p[P.G0] = st.stroke_pu
    p[P.Q0] = st.flow_pu
    p[P.H0] = st.head_pu
    p[P.P0] = st.power_pu

    swing = swing_constants(u, plan.grid)
    p[P.H2] = swing.two_h_s
    p[P.KS] = swing.synchronizing_pu_per_rad
    p[P.DG] = swing.damping_pu
    p[P.PE_MECH] = 1.0 if plan.grid.tu_pelec == "mechanical" else 0.0
    p[P.W0] = swing.w0_rad_s
    p[P.A_PE] = lag_gain(dt, plan.bench.pelec_filter_s)
    p[P.T_PM] = plan.bench.pmec_estimator_s
    p[P.A_PM] = lag_gain(dt, plan.bench.pmec_estimator_s)

    p[P.DL] = isl.load_damping_pu
    p[P.DPM] = isl.dpm_dw_pu
    p[P.FMIN] = isl.freq_dev_min_pu
    p[P.FMAX] = isl.freq_dev_max_pu

    bands, nb = _pss_bands(plan, dt)
    p[P.PSS] = p[P.NBANDS] = p[P.PSS_LIMIT] = p[P.KA] = p[P.A_EXC] = p[P.NP] = 0.0
    if test.pss:
        ps = plan.pss
        p[P.PSS] = 1.0
        p[P.NBANDS] = nb
        p[P.PSS_LIMIT] = ps.output_limit_pu
        p[P.KA] = ps.exciter_gain_pu
        p[P.A_EXC] = lag_gain(dt, ps.voltage_transducer_s / (1.0 + ps.exciter_gain_pu))
        p[P.NP] = ps.load_voltage_coefficient_np

    if model == "ieee":
        qb, qc = np.array([0.0, 1.0]), np.array([[1.0], [0.0]])
    else:
        qb, qc = ch.flow_of_stroke.breaks, ch.flow_of_stroke.coefs
    curves = (
        np.ascontiguousarray(qb, dtype=float),
        np.ascontiguousarray(qc, dtype=float),
        np.ascontiguousarray(ch.power_of_flow.breaks, dtype=float),
        np.ascontiguousarray(ch.power_of_flow.coefs, dtype=float),
        np.ascontiguousarray(v_breaks, dtype=float),
        np.ascontiguousarray(v_coefs, dtype=float),
    )
    # the disturbance's slots are the simulation's (_disturbance)
    p[P.DKIND] = p[P.START] = p[P.DF0] = p[P.DP0] = 0.0
    unset = [SLOTS[i] for i in np.flatnonzero(np.isnan(p))]
    if unset:
        raise RuntimeError(f"campaign.simulator: slots {unset} of the packed parameters "
                           "were not filled")
    return _Setup(p, states, bands, curves, ic, st)


# ----------------------------------------------------------------- inputs


def _disturbance(plan: Plan, test: Test, signal, p: np.ndarray):
    """Fill the disturbance's entries of ``p``; return its parameters and samples."""
    d = test.disturbance
    p[P.START] = test.start_s
    p[P.DF0] = test.panel.delta_f0_pu
    p[P.DP0] = test.panel.delta_p0_mw / plan.unit.rated_turbine_power_mw
    if signal is None and d.kind == "file":
        raise SimulationError(
            f"tests[#{test.number}].disturbance: a 'file' signal needs its samples "
            f"(read {d.path!r} first)"
        )
    if signal is not None:
        try:
            dpar, samples = dist.uniform_samples(*signal)
        except ValueError as exc:
            raise SimulationError(f"test #{test.number}: injected signal: {exc}") from None
        p[P.DKIND] = dist.KIND_CODES["samples"]
        return dpar, samples
    kind, dpar = dist.disturbance_parameters(d)
    p[P.DKIND] = kind
    return dpar, np.zeros(1)


def simulate(
    plan: Plan,
    test: Test | int,
    *,
    signal: tuple[np.ndarray, np.ndarray] | None = None,
    turbine_model: str | None = None,
    duration_s: float | None = None,
    gate_prescribed: bool = False,
) -> SimulationResult:
    """Simulate one test of a plan.

    Parameters
    ----------
    plan : Plan
        The campaign's plan (unit, governor, servo, island, PSS, extensions, simulation).
    test : Test or int
        The test, or its number.
    signal : (time_s, values), optional
        A disturbance signal to inject instead of the nominal one (a recorded signal, or the
        samples of a ``file`` disturbance): time from the disturbance [s] and values [pu],
        driving what the test's disturbance drives.
    turbine_model : {'characteristic', 'ieee', 'linear'}, optional
        Override of ``plan.simulation.turbine_model`` (the classical models).
    duration_s : float, optional
        Record length [s]; the test's if absent.
    gate_prescribed : bool
        With ``signal``, the signal is the stroke's change itself [pu] (a recorded gate
        movement): the servomotor chain is bypassed and the water and the turbine follow it.

    Returns
    -------
    SimulationResult
    """
    if isinstance(test, int):
        test = plan.test(test)
    sim = plan.simulation
    dt = sim.step_s
    n_sub = int(round(1.0 / (sim.sample_rate_hz * dt)))
    duration = duration_s or test.duration_s
    n_out = int(math.floor(duration * sim.sample_rate_hz + 1e-9)) + 1
    n_steps = (n_out - 1) * n_sub
    setup = build_setup(plan, test, turbine_model)
    p = setup.p.copy()
    dpar, samples = _disturbance(plan, test, signal, p)
    if gate_prescribed:
        if signal is None or test.mode != "open_loop":
            raise SimulationError(f"test #{test.number}: a prescribed stroke needs an open-loop "
                                  "test and its recorded gate signal")
        p[P.MODE] = 3
    out = np.empty((N_OUT, n_out))  # a row per signal: each signal a view, not a copy
    info = np.zeros(3)
    run_kernel(p, tuple(a.copy() for a in setup.states), setup.bands, setup.curves, dpar,
               samples, n_steps, n_sub, out, info)
    if not np.all(np.isfinite(out)):
        bad = int(np.argmax(~np.all(np.isfinite(out), axis=0)))
        raise SimulationError(
            f"test #{test.number}: the simulation diverged at t = {bad / sim.sample_rate_hz:.2f} s "
            f"(unstable settings, or simulation.step_s = {dt:g} s too large)"
        )
    signals = {name: out[i] for i, name in enumerate(OUT)}
    stop = None if math.isnan(info[0]) else float(info[0])
    return SimulationResult(
        test_number=test.number,
        time_s=np.arange(n_out) / sim.sample_rate_hz,
        signals=signals,
        start_s=test.start_s,
        initial=setup.initial,
        stop_time_s=stop,
        freq_dev_range_pu=(float(info[1]), float(info[2])),
        step_s=dt,
    )
