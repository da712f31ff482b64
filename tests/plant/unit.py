"""An independent simulator of the hydro unit on the test bench: the plant the tests play.

Written from the methodology (Langevin 2014) and the plan language's meaning, without
anything of ``campaign.simulator`` or ``campaign.model``: numpy/scipy only. The parameters
are a plain dataclass of physical values (:class:`tests.plant.params.PlantParams`).

Integration
-----------
Fixed-step classical Runge-Kutta (RK4), ``dt = 2 ms``, on every continuous state (governor,
servomotor, water, tailwater, rotor, the bench's filters, island and PSS). Between steps the
discrete elements act: the history buffers of the delayed signals (servo dead time, frequency
measurement delay: linear interpolation of the stored step values at ``t - delay``), the
backlash (a play operator whose memory is updated after each step; the RK4 stages see it with
the memory of the step's start), the gate's stiction (stuck/moving state switched after each
step), the position clamp, and the island's disturbance stop at the frequency limits.
Rate limits, position limits, dead band and the PID's anti-windup (conditional integration)
are inside the derivative (piecewise smooth). Samples are taken at the step boundaries.

Modelling choices (where the methodology leaves room)
-----------------------------------------------------
* Turbine: hill-chart-like efficiency of unit discharge and unit speed (see
  :mod:`tests.plant.params`); ``P = rho g Q H eta``. Flow ``Q = Qr qd(G) sqrt(H/Hr)(1 + a12 dw)``.
* PID (Figure 5): ``e = -f - R (feedback - reference)``; ``u = kp e + I + D`` held in the
  output limits; the integral stops when ``u`` is at a limit and ``e`` pushes further.
  The derivative ``kd s / (1 + Td s)`` acts on ``derivative_on``: ``'error'`` (default: the
  error including the droop feedback, what the panel's diagram shows) or ``'frequency'``
  (on ``-f`` only). The dead band is the no-jump kind (``f - db sign f`` outside ``+/-db``).
* Servomotor (Figure 6): distributing valve ``v' = (kv (u - g) - v) / Tv``; the gate speed is
  ``v`` clipped to the opening/closing rates; the stroke is clipped to its limits.
* Water: rigid column ``Tw dq/dt = h_up - phi q|q| - h_tail - h`` with ``h = (q / qd)^2``; the
  elastic penstock (when a wave speed is given) is a ladder of ``n`` lumped sections
  (``n = 4..12`` from Te), each with inertance ``Tw_p / n`` and compliance ``Te^2 / (Tw_p n)``,
  half a section's compliance at the turbine node (a staggered grid with a head node at each
  end; the reservoir's end holds its level); the rigid intake adds to the first section.
  Friction is spread evenly. Surge tank: a rigid tunnel (``tunnel_loss_share`` of the head loss)
  into a chamber of filling time ``F = A Hr / Qr``, the chamber's level feeding the penstock.
  Tailwater: ``dz = k (Q - Q0)`` through a first-order lag, lowering the net head.
* Backlash: between the servomotor (the recorded stroke, the gate feedback) and the wicket
  gates (the water). It starts as after an opening movement: the gates lag the servo by half
  the band (``backlash_start='opened'``; ``'closed'`` or ``'middle'`` as parameters).
* Generator: swing against an infinite bus through ``Xq + Xgrid`` with a constant voltage
  ``E`` behind Xq: ``2H dw/dt = Pm - E V sin(delta) / X - D w`` (per unit on MVA). ``E`` is
  set at the start so that the power reaches the bus at unity power factor
  (``E cos delta0 = V``, hence a synchronising power ``1 / X`` at the operating point), then
  held (no voltage regulator in these tests); ``emf_pu`` fixes it instead. The stator
  loss is ``Ra I^2`` with ``I = |E e^(j delta) - V| / X``; the terminal power is the air-gap
  power minus that loss. The bench's TU_pelec is the terminal power plus its estimate of the
  loss (``bench_ra_pu``), through the 0.02 s filter; TU_pmec is the same before the filter
  plus ``2H S (w - w_f) / Tpm`` (the speed differentiated through a ``Tpm`` lag). Variant
  ``tu_pelec_is_pmec``: the bench's power is the turbine's mechanical power, no swing.
  The governor's power feedback reads the same measured power through its own transducer.
* Closed loop (the bench's island, the unit on the grid): ``2H S df/dt = Sim_pmec - Sim_pelec
  - D Pb f`` with ``Sim_pmec = TU_pelec + dpm_dw Pb f`` (the measured TU_pelec, noise
  included when the bench passes it) and ``Sim_pelec = TU_pelec(0-) (1 + Np dv) + dP``; the
  load disturbance is removed once ``f`` reaches a limit. The bench integrates the island
  from the disturbance on (``f = 0`` before it).
* Delays: the servo dead time delays the PID output (after ``output_filter_s``) into the
  servo; the frequency measurement delay acts on the frequency before its transducer lag.
  The injected frequency (open loop) is a function of time, delayed exactly; the island's
  frequency and the PID output are read from their step histories by linear interpolation.
* Not modelled: feedback on the PID output (``feedback: pid_output``), the panel's Delta P0
  and Delta F0, a voltage regulator, mechanical losses.
* PSS emulation (Figure 21): washout, gain, lead-lags per band, summed and limited, on the
  island frequency. The static exciter's loop ``dv = KA (v_pss - v_m)``, ``TR v_m' = dv - v_m``
  has a 0.1 ms pole; it is reduced by singular perturbation to
  ``dv = K'(v_pss + K' TR dv_pss/dt)``, ``K' = KA / (1 + KA)``, with ``dv_pss/dt`` computed
  from the PSS's states (the algebraic loop through ``df/dt`` solved exactly, it is linear).
* Gate-control mode (ramps of the gate set point): the servo follows ``g0 + ramp``; the PID is
  bypassed and the recorded PID output is that set point.
* Outside the project's library: stiction (the servo breaks away when the position error
  exceeds ``stiction_mm`` and sticks again when it falls below a tenth of it) and a filter on
  the governor's output (``output_filter_s``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .blocks import Electric, interp_hist, pss_forward, water_layout
from .params import PlantParams, Steady, backlash_offset, discharge, steady_state, turbine_power_mw

DT = 0.002

(F_T, XD, INT, PFB, VALVE, GATE, OMEGA, DELTA, PEL, WF, FISL, TAIL, PTX, OUTF, F_T2, GFB,
 VALVE2, EMF) = range(18)
N_BASE = 18
BACK_CALCULATION_S = 1.0
"""Tracking time constant of the ``back_calculation`` anti-windup [s]."""
INTEGRATORS = ("rk4", "rk3", "rk2")
"""The plant's explicit Runge-Kutta methods: classical fourth order, Kutta's third order,
Heun's second order."""
SIGNALS = ("freq_dev", "pid_out", "gate", "gate_water", "TU_pelec", "TU_pmec", "Sim_pmec",
           "Sim_pelec", "pss_dv", "head_m", "flow_m3s", "pm_mw")


@dataclass
class Run:
    time_s: np.ndarray
    signals: dict  # pu for freq_dev, pid_out, gate, pss_dv; MW, m, m3/s for the others
    steady: Steady
    stopped_at_s: float | None


def simulate(p: PlantParams, *, mode: str, drive, duration_s: float, start_s: float,
             power_mw: float, gross_head_m: float | None = None, feedback: str | None = None,
             pss: bool = False, sample_rate_hz: float = 100.0, dt: float | None = None,
             pelec_noise_mw=None, fine: bool = False) -> Run:
    """Simulate a bench test from the steady state at ``power_mw``.

    Parameters
    ----------
    mode : 'frequency', 'gate' or 'island'
        Frequency injected into the governor (open loop), gate-control set point (open
        loop, governor bypassed) or the bench's island with a load disturbance.
    drive : callable(tau_s) -> float
        The disturbance ``tau`` after its start (0 before): pu frequency, pu stroke added
        to the set point, or MW of load.
    pelec_noise_mw : array, optional
        Noise of the measured TU_pelec at the sample rate: in the island it enters
        Sim_pmec and Sim_pelec as the bench computes them from the measurement.
    dt : float, optional
        The integration step [s] (the plant's ``dt_s`` if absent).
    fine : bool
        Return the signals at every integration step instead of at the sample rate (for a
        recorder that filters or averages before it samples).
    """
    dt = p.dt_s if dt is None else dt
    if mode not in ("frequency", "gate", "island"):
        raise ValueError(f"mode {mode!r}")
    fb = feedback or p.feedback
    if fb not in ("gate", "power"):
        raise ValueError(f"feedback {fb!r}: the plant has 'gate' and 'power'")
    ss = steady_state(p, power_mw, gross_head_m)
    S, Pb = p.rated_mva, p.power_feedback_base_mw
    span = p.stroke_span_mm
    w0 = 2.0 * math.pi * p.rated_frequency_hz
    M = p.two_h_mws  # MW s
    two_h = 2.0 * p.inertia_s
    el = Electric(p)
    X, no_swing = el.X, el.no_swing
    electric = el.powers
    wl = water_layout(p, ss)
    phi_t, phi_p, tw, tw_t, F = wl.phi_t, wl.phi_p, wl.tw, wl.tw_t, wl.filling
    nsec, Ls, Cs, phs = wl.nsec, wl.L, wl.C, wl.phi_s
    q0, gross = ss.flow, ss.gross
    HY = N_BASE + sum(1 + len(b.lead_lags) for b in p.pss_bands)
    pm0 = ss.power_mw
    delta0 = el.angle(pm0)
    E = el.E
    _, raw0 = electric(delta0, pm0)
    g0 = ss.gate
    ref = g0 if fb == "gate" else raw0 / Pb
    x0 = [0.0] * N_BASE
    x0[INT] = g0
    x0[PFB] = raw0
    x0[GATE] = g0
    x0[DELTA] = delta0
    x0[PEL] = raw0
    x0[PTX] = raw0
    x0[OUTF] = g0
    x0[GFB] = g0
    x0[EMF] = E if E is not None else 0.0
    x0 += [0.0] * (HY - N_BASE) + wl.x0
    x = x0

    # ---- constants for the derivative
    kp, ki, kd, td = p.kp, p.ki_per_s, p.kd_s, p.derivative_filter_s
    R = p.droop
    d_on_err = p.derivative_on == "error"
    if p.derivative_on not in ("error", "frequency"):
        raise ValueError(f"derivative_on {p.derivative_on!r}")
    for name, value, allowed in (
            ("derivative_input", p.derivative_input, ("filtered", "raw")),
            ("anti_windup", p.anti_windup, ("conditional", "clamp", "back_calculation")),
            ("valve_law", p.valve_law, ("hard", "smooth", "knee")),
            ("valve_order", p.valve_order, (1, 2)),
            ("frequency_transducer_order", p.frequency_transducer_order, (1, 2)),
            ("generator_model", p.generator_model, ("classical", "flux_decay")),
            ("integrator", p.integrator, INTEGRATORS)):
        if value not in allowed:
            raise ValueError(f"{name} {value!r}: expected one of {allowed}")
    d_raw = p.derivative_input == "raw"
    windup = p.anti_windup
    ft2 = p.frequency_transducer_order == 2 and p.frequency_transducer_s > 0
    t_str = p.stroke_transducer_s
    valve_law = p.valve_law
    valve2 = p.valve_order == 2 and p.valve_time_constant_s > 0
    wn = 2.0 * p.valve_damping / p.valve_time_constant_s if valve2 else 0.0
    zeta = p.valve_damping
    flux = p.generator_model == "flux_decay" and not no_swing
    t_flux, k_flux = p.flux_decay_s, p.flux_decay_gain_pu
    cycle = p.pid_cycle_s
    n_cycle = int(round(cycle / dt)) if cycle > 0 else 0
    if n_cycle and abs(n_cycle * dt - cycle) > 1e-9:
        raise ValueError(f"pid_cycle_s {cycle:g}: not a whole number of steps of {dt:g} s")
    if n_cycle and fb == "power" and p.power_transducer_s <= 0:
        raise ValueError("a digital PID with power feedback reads it through its transducer "
                         "(power_transducer_s > 0)")
    db = p.dead_band_pu + p.frequency_dead_band_pu
    umin, umax = p.output_min, p.output_max
    tft, tpt = p.frequency_transducer_s, p.power_transducer_s
    kv, tv = p.valve_gain_per_s, p.valve_time_constant_s
    r_open = p.opening_rate_pu_s * p.opening_rate_factor
    r_close = p.closing_rate_pu_s * p.closing_rate_factor
    gmin, gmax = p.gate_min, p.gate_max
    half_bl = 0.5 * p.backlash_mm / span
    tau_s, tau_f = p.servo_dead_time_s, p.frequency_delay_s
    t_out = p.output_filter_s
    stiction = p.stiction_mm / span
    kt = p.tailwater_rise_m_per_m3s * p.rated_flow_m3s / p.rated_head_m  # pu head / pu flow
    t_tail = p.tailwater_lag_s
    t_ptl = p.power_transducer_lag_s
    t_pe, t_pm = p.pelec_filter_s, p.pmec_estimator_s
    a12 = p.a12
    D = p.damper_pu
    dl = p.island_load_damping_pu * Pb
    dpm = p.island_dpm_dw_pu * Pb
    fmin, fmax = p.island_freq_min_pu, p.island_freq_max_pu
    island = mode == "island"
    gate_mode = mode == "gate"
    pss_on = pss and island
    bands = [(b.washout_s, b.gain_pu, [(t1 / t2, t2) for t1, t2 in b.lead_lags])
             for b in p.pss_bands]
    kprime = p.exciter_gain / (1.0 + p.exciter_gain)
    k2 = kprime * kprime * p.voltage_transducer_s
    vlim = p.pss_limit_pu
    np_load = p.load_np
    fs = sample_rate_hz
    nsub = round(1.0 / (fs * dt))
    if abs(nsub * fs * dt - 1.0) > 1e-9:
        raise ValueError("the sample interval must be a whole number of steps")
    noise = np.zeros(1) if pelec_noise_mw is None else np.asarray(pelec_noise_mw, float)
    nn = noise.size
    i0 = max(int(round(start_s * fs)) - 1, 0)
    load0 = raw0 + (float(noise[min(i0, nn - 1)]) if island else 0.0)
    if island and pelec_noise_mw is not None:
        x[PEL] = raw0  # the filter's state is noise-free; the noise is added to its output
    e_field = (E + k_flux * (E - math.cos(delta0)) / X) if flux else 0.0

    # discrete memories (the digital PID's: its integral, filtered derivative, last input and
    # held output)
    mem = {"gw": g0 - backlash_offset(p), "stuck": stiction > 0.0, "stopped": False,
           "i": g0, "d": 0.0, "din": 0.0, "u": g0}
    u_hist, f_hist = [g0], [0.0]

    def governor_inputs(t, x, tau):
        """(the measured frequency after its transducer and dead band, the raw one, the
        droop's feedback) at ``t``, for the continuous and the digital PID alike."""
        if island:
            f = x[FISL]
            f_src = f if tau_f <= 0 else interp_hist(f_hist, t - tau_f, dt)
        else:
            tq = tau - tau_f
            f_src = drive(tq) if tq >= 0.0 else 0.0
        if tft > 0:
            fm = x[F_T2] if ft2 else x[F_T]
        else:
            fm = f_src
        if db > 0.0:
            fm = 0.0 if abs(fm) <= db else fm - math.copysign(db, fm)
        g_fb = x[GFB] if t_str > 0 else x[GATE]
        fbv = g_fb if fb == "gate" else (x[PFB] if tpt > 0 else None)
        return fm, f_src, fbv

    def deriv(t, x, out=None):
        tau = t - start_s
        gw_mem = mem["gw"]
        g = x[GATE]
        # ---- water-side stroke (backlash, memory of the step's start)
        if half_bl > 0.0:
            if g - gw_mem > half_bl:
                gw = g - half_bl
            elif gw_mem - g > half_bl:
                gw = g + half_bl
            else:
                gw = gw_mem
        else:
            gw = g
        w = 0.0 if no_swing else x[OMEGA]
        # ---- water
        qd = discharge(p, gw) * (1.0 + a12 * w)
        dx = [0.0] * len(x)
        j = HY
        tail = x[TAIL]
        if kt:  # the tailwater's level from the flow state (the column's, or the last section's)
            target = kt * (x[j + (2 if p.surge_tank else 0) + max(nsec - 1, 0)] - q0)
            if t_tail > 0:
                dx[TAIL] = (target - tail) / t_tail
            else:
                tail = target
        if p.surge_tank:
            q_tun, z = x[j], x[j + 1]
            h_up = z
            j += 2
        else:
            h_up = gross
        if nsec == 0:
            q = x[j]
            h = (q / qd) ** 2
            dx[j] = (h_up - tail - phi_p * q * abs(q) - h) / tw
            q_t = q
        else:
            qs = x[j:j + nsec]
            hs = x[j + nsec:j + 2 * nsec]
            h = max(hs[-1] - tail, 0.0)
            q_t = qd * math.sqrt(h)
            prev = h_up
            for i in range(nsec):
                dx[j + i] = (prev - hs[i] - phs * qs[i] * abs(qs[i])) / Ls[i]
                prev = hs[i]
                q_next = qs[i + 1] if i + 1 < nsec else q_t
                dx[j + nsec + i] = (qs[i] - q_next) / Cs[i]
        if p.surge_tank:
            dx[HY] = (gross - z - phi_t * q_tun * abs(q_tun)) / tw_t
            dx[HY + 1] = (q_tun - x[j]) / F  # into the penstock's first section
        pm = turbine_power_mw(p, q_t, h, w)
        # ---- generator and the bench's measured power
        delta = x[DELTA]
        if flux:
            e_now = x[EMF]
            pt, raw = electric(delta, pm, e_now)
            dx[EMF] = (e_field - e_now - k_flux * (e_now - math.cos(delta)) / X) / t_flux
        else:
            e_now = E
            pt, raw = electric(delta, pm)
        if not no_swing:
            pe_pu = e_now * math.sin(delta) / X
            dx[OMEGA] = (pm / S - pe_pu - D * w) / two_h
            dx[DELTA] = w0 * w
        if t_ptl > 0.0:
            dx[PTX] = (raw - x[PTX]) / t_ptl
            meas = x[PTX]
        else:
            meas = raw
        pel = x[PEL]
        dx[PEL] = (meas - pel) / t_pe
        dx[WF] = (w - x[WF]) / t_pm
        dx[PFB] = (meas - x[PFB]) / tpt if tpt > 0 else 0.0
        pfb = x[PFB] if tpt > 0 else meas
        tu_pmec = meas + M * (w - x[WF]) / t_pm
        # ---- the bench's island and the PSS
        dv = 0.0
        f = x[FISL]
        nz = float(noise[min(int(t * fs + 1e-9), nn - 1)]) if island else 0.0
        sim_pmec = pel + nz + dpm * f
        dp = 0.0
        if island:
            dp = drive(tau) if (tau >= 0.0 and not mem["stopped"]) else 0.0
            c = sim_pmec - load0 - dp - dl * f
            if pss_on:
                vp, va, vb = pss_forward(x, N_BASE, f, bands, dx)
                if vp > vlim or vp < -vlim:
                    vp = vlim if vp > 0 else -vlim
                    va = vb = 0.0
                fdot = (c - load0 * np_load * (kprime * vp + k2 * vb)) / (
                    M + load0 * np_load * k2 * va)
                dv = kprime * vp + k2 * (va * fdot + vb)
            else:
                fdot = c / M
            dx[FISL] = fdot if tau >= 0.0 else 0.0  # the bench's island starts at t = 0
            sim_pelec = load0 * (1.0 + np_load * dv) + dp
        else:
            sim_pmec = pel
            sim_pelec = load0
        if t_str > 0:
            dx[GFB] = (g - x[GFB]) / t_str
        # ---- governor
        if gate_mode:
            u_sat = g0 + (drive(tau) if tau >= 0.0 else 0.0)
            u_servo = u_sat
        else:
            fm, f_src, fbv = governor_inputs(t, x, tau)
            if tft > 0:
                if ft2:
                    dx[F_T] = (f_src - x[F_T]) / (0.5 * tft)
                    dx[F_T2] = (x[F_T] - x[F_T2]) / (0.5 * tft)
                else:
                    dx[F_T] = (f_src - x[F_T]) / tft
            if n_cycle:  # the digital PID's output, held between its cycles
                u_sat = mem["u"]
            else:
                fbv = fbv if fb == "gate" else pfb / Pb
                e = -fm - R * (fbv - ref)
                f_d = -f_src if d_raw else -fm
                din = (f_d - R * (fbv - ref)) if d_on_err else f_d
                dd = kd / td * (din - x[XD])
                dx[XD] = (din - x[XD]) / td
                u = kp * e + x[INT] + dd
                u_sat = umax if u > umax else (umin if u < umin else u)
                if windup == "conditional":
                    if not ((u >= umax and e > 0.0) or (u <= umin and e < 0.0)):
                        dx[INT] = ki * e
                elif windup == "clamp":
                    if not ((x[INT] >= umax and e > 0.0) or (x[INT] <= umin and e < 0.0)):
                        dx[INT] = ki * e
                else:
                    dx[INT] = ki * e + (u_sat - u) / BACK_CALCULATION_S
            if t_out > 0.0:
                dx[OUTF] = (u_sat - x[OUTF]) / t_out
                u_servo = x[OUTF]
            else:
                u_servo = u_sat
            if tau_s > 0.0:
                u_servo = interp_hist(u_hist, t - tau_s, dt)
        # ---- servomotor
        if valve2:
            dx[VALVE] = x[VALVE2]
            dx[VALVE2] = wn * wn * (kv * (u_servo - g) - x[VALVE]) - 2.0 * zeta * wn * x[VALVE2]
            v = x[VALVE]
        elif tv > 0:
            dx[VALVE] = (kv * (u_servo - g) - x[VALVE]) / tv
            v = x[VALVE]
        else:
            v = kv * (u_servo - g)
        if valve_law == "hard":
            speed = r_open if v > r_open else (-r_close if v < -r_close else v)
        else:
            r = r_open if v > 0.0 else r_close
            if valve_law == "smooth":
                speed = r * math.tanh(v / r)
            else:  # a knee: linear, then bending over to the rate within a few per cent
                speed = v / (1.0 + (v / r) ** 4) ** 0.25
        if (g >= gmax and speed > 0.0) or (g <= gmin and speed < 0.0) or mem["stuck"]:
            speed = 0.0
        dx[GATE] = speed
        if out is not None:
            fd = f if island else (0.0 if gate_mode or tau < 0.0 else drive(tau))
            out[:] = (fd, u_sat, g, gw, pel, tu_pmec, sim_pmec, sim_pelec, dv,
                      h * p.rated_head_m, q_t * p.rated_flow_m3s, pm, u_servo)
        return dx

    def digital_pid(t, x):
        """One cycle of the digital PID at ``t`` (backward Euler: the integral, the filtered
        derivative's difference), its output held until the next."""
        fm, f_src, fbv = governor_inputs(t, x, t - start_s)
        fbv = fbv if fb == "gate" else x[PFB] / Pb
        e = -fm - R * (fbv - ref)
        f_d = -f_src if d_raw else -fm
        din = (f_d - R * (fbv - ref)) if d_on_err else f_d
        d = (td * mem["d"] + kd * (din - mem["din"])) / (td + cycle)
        i_new = mem["i"] + ki * cycle * e
        u = kp * e + i_new + d
        u_sat = umax if u > umax else (umin if u < umin else u)
        if windup == "conditional":
            if (u >= umax and e > 0.0) or (u <= umin and e < 0.0):
                i_new = mem["i"]
        elif windup == "clamp":
            i_new = min(max(i_new, umin), umax)
        else:
            i_new += cycle * (u_sat - u) / BACK_CALCULATION_S
        mem.update(i=i_new, d=d, din=din, u=u_sat)

    n_steps = int(round(duration_s / dt))
    every = 1 if fine else nsub
    n_samples = n_steps // every + 1
    rec = np.empty((n_samples, 13))
    out = [0.0] * 13
    stopped_at = None
    nx = len(x)
    rng = range(nx)
    classic = p.integrator == "rk4"
    h2, h6 = 0.5 * dt, dt / 6.0
    for k in range(n_steps + 1):
        t = k * dt
        if k % every == 0:
            k1 = deriv(t, x, out)
            rec[k // every] = out
        else:
            k1 = deriv(t, x)
        if k == n_steps:
            break
        if classic:  # the plant's first integrator, written out
            x2 = [x[i] + h2 * k1[i] for i in rng]
            k2_ = deriv(t + h2, x2)
            x3 = [x[i] + h2 * k2_[i] for i in rng]
            k3 = deriv(t + h2, x3)
            x4 = [x[i] + dt * k3[i] for i in rng]
            k4 = deriv(t + dt, x4)
            x = [x[i] + h6 * (k1[i] + 2.0 * (k2_[i] + k3[i]) + k4[i]) for i in rng]
        elif p.integrator == "rk3":  # Kutta's third-order method
            k2_ = deriv(t + h2, [x[i] + h2 * k1[i] for i in rng])
            k3 = deriv(t + dt, [x[i] + dt * (2.0 * k2_[i] - k1[i]) for i in rng])
            x = [x[i] + h6 * (k1[i] + 4.0 * k2_[i] + k3[i]) for i in rng]
        else:  # Heun's second-order method
            k2_ = deriv(t + dt, [x[i] + dt * k1[i] for i in rng])
            x = [x[i] + h2 * (k1[i] + k2_[i]) for i in rng]
        # ---- discrete elements between steps
        if windup == "clamp" and not n_cycle:
            x[INT] = min(max(x[INT], umin), umax)
        if n_cycle and (k + 1) % n_cycle == 0 and not gate_mode:
            digital_pid(t + dt, x)
        g = min(max(x[GATE], gmin), gmax)
        x[GATE] = g
        if half_bl > 0.0:
            gw = mem["gw"]
            if g - gw > half_bl:
                mem["gw"] = g - half_bl
            elif gw - g > half_bl:
                mem["gw"] = g + half_bl
        if stiction > 0.0 or tau_s > 0.0:
            deriv(t + dt, x, out)  # the command and position error at t + dt
            u_now = out[1] if t_out <= 0.0 else x[OUTF]  # the command before the delay
            if stiction > 0.0:
                err = abs(out[12] - g)
                if mem["stuck"] and err > stiction:
                    mem["stuck"] = False
                elif not mem["stuck"] and err < 0.1 * stiction:
                    mem["stuck"] = True
            u_hist.append(u_now)
        if island:
            f_hist.append(x[FISL])
            if not mem["stopped"] and not fmin < x[FISL] < fmax:
                mem["stopped"] = True
                stopped_at = t + dt
    signals = {name: rec[:, i].copy() for i, name in enumerate(SIGNALS)}
    return Run(np.arange(n_samples) * (dt if fine else 1.0 / fs), signals, ss, stopped_at)
