"""The time loop of a standard governor-turbine model in the campaign's own bench.

One fixed-step loop, compiled with numba, of a standard model (:data:`HYGOV` or
:data:`WPIDHY`, :mod:`campaign.export.models`) in place of the plan's governor, servomotor,
conduit and turbine, with the same generator, grid, bench and island equations as the
simulator's loop (:data:`campaign.simulator.loop.TEMPLATE`): the generator swings against the
stiff grid through ``KS`` with damping ``DG`` (or, ``PE_MECH``, its electric power is the
mechanical power), the bench filters ``TU_pelec`` and estimates ``TU_pmec``, and in closed
loop the bench's island integrates ``Sim_pmec - Sim_pelec`` with the load damping, the load
step stopped at the frequency limits, the PSS emulation modulating the load through its
voltage coefficient. Those lines are the simulator's, in the same order, so that the standard
model and the plan's model see the same test bench; the simulator's kernel itself is not
changed (its governor-turbine is generated from the extension registry and cannot be
swapped).

Per unit on the campaign's bases throughout: powers on the rated turbine power, gate on the
stroke calibration, frequency on the rated frequency (:mod:`campaign.export.bases` converts
to the programs' bases when a file is written). Linear lags are advanced exactly over the
step, the water column with a linearly implicit Euler step (as the simulator does).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..model.blocks import lag_gain, saturation
from ..simulator import kernel as _kernel  # noqa: F401  (registers the model's blocks with numba)
from ..simulator.disturbances import disturbance_pu

HYGOV_CODE = 0
WPIDHY_CODE = 1

# the bench's slots this loop reads (filled from the simulator's packed parameters)
BENCH = ("DT", "MODE", "EMULATION", "START", "DF0", "DP0", "DKIND", "H2", "KS", "DG",
         "PE_MECH", "W0", "A_PE", "T_PM", "A_PM", "DL", "DPM", "FMIN", "FMAX", "PSS", "NBANDS",
         "PSS_LIMIT", "KA", "A_EXC", "NP", "P0")
"""The slots of :class:`campaign.simulator.kernel.P` that the bench part of the loop takes,
in the order of the ``b`` array."""

OUT = ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec", "Sim_pmec", "Sim_pelec",
       "pss_dv", "pmec")
"""The recorded signals, the rows of ``out``, by their bench names."""

BAND_WIDTH = 6



@njit(cache=True)
def gate_to_power_pu(gate, g):
    """WPIDHY's gate-to-power curve: straight lines through (G0, 0), (G1, P1), (G2, P2),
    (1, P3), extended beyond the ends with the end slopes."""
    g0, g1, p1, g2, p2, p3 = g[15], g[16], g[17], g[18], g[19], g[20]
    if gate <= g1:
        return p1 * (gate - g0) / (g1 - g0)
    if gate <= g2:
        return p1 + (p2 - p1) * (gate - g1) / (g2 - g1)
    return p2 + (p3 - p2) * (gate - g2) / (1.0 - g2)


@njit(cache=True)
def run_standard(code, g, init, b, bands, dpar, samples, n_steps, n_sub, out, info):
    """Integrate a standard model on the bench over ``n_steps`` steps, writing every
    ``n_sub``-th step to ``out`` (a row per signal of :data:`OUT`).

    ``code`` is :data:`HYGOV_CODE` or :data:`WPIDHY_CODE`; ``g`` the model's parameters in
    the order of its :class:`~campaign.export.models.StandardModel` (on the campaign's
    bases); ``init`` its initial states (:func:`campaign.export.simulate.initial_states`);
    ``b`` the bench's slots (:data:`BENCH`). ``info`` receives [disturbance stop time (s, NaN
    if none), lowest and highest frequency deviation].
    """
    dt = b[0]
    mode = int(b[1])  # 0 open loop (frequency injected), 2 closed loop
    island_mode = b[2] == 1.0
    start = b[3]
    df0 = b[4]
    dp0 = b[5]
    dkind = int(b[6])
    h2 = b[7]
    ks = b[8]
    dg = b[9]
    pe_mech = b[10] > 0.0
    w0 = b[11]
    a_pe = b[12]
    t_pm = b[13]
    a_pm = b[14]
    dl = b[15]
    dpm = b[16]
    fmin = b[17]
    fmax = b[18]
    pss_on = b[19] > 0.0
    nbands = int(b[20])
    pss_limit = b[21]
    ka = b[22]
    a_exc = b[23]
    np_load = b[24]
    p0 = b[25]

    # ---- the standard model's states (see the models' docstrings)
    if code == HYGOV_CODE:
        big_r, r_t, t_r, t_f, t_g, velm, gmax, gmin, t_w, a_t, d_t, q_nl = (
            g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9], g[10], g[11])
        a_f = lag_gain(dt, t_f)
        a_g = lag_gain(dt, t_g)
        c = init[0]
        gate = init[0]
        q = init[1]
        xi = init[0]  # the PI's integral: holds the desired gate (e_f = 0 in steady state)
        ef = 0.0
        pref0 = big_r * init[0]
        pid = c
    else:
        t_reg, reg, kp, ki, kd, ta, tb, velmx, velmn, gatmx, gatmn, t_w, pmax, pmin, d_t = (
            g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9], g[10], g[11], g[12],
            g[13], g[14])
        kp2 = kp - ta * ki  # (Kp + Ki/s + Kd s)/(1 + s Ta)^2 as (Kp' + Ki/s + Kd' s/(1 + s Ta))
        kd2 = ta * ta * ki - ta * kp + kd  # followed by 1/(1 + s Ta)
        a_reg = lag_gain(dt, t_reg)
        a_ta = lag_gain(dt, ta)
        a_tb = lag_gain(dt, tb)
        a_ll = lag_gain(dt, 0.5 * t_w)
        gate = init[0]
        y_ll = init[1]  # the water column's lag state: the power of the gate in steady state
        x1 = 0.0  # REG x (Pe - Pref), lagged
        x2 = 0.0  # Ki x integral of the error
        x4 = 0.0  # the derivative's lag (of the error)
        x3 = 0.0  # the PID's lag (a gate speed)
        x5 = 0.0  # the gate servo's lag (a gate speed)
        pref0 = p0
        pid = 0.0

    # ---- the bench (the simulator's loop, same lines)
    omega_r = 0.0
    omega_f = 0.0
    delta = 0.0
    pe0 = p0
    pex = pe0
    pel = pe0
    f_isl = 0.0
    stopped = False
    load0 = pe0
    w_state = np.zeros(3)
    s1 = np.zeros(3)
    s2 = np.zeros(3)
    vm = 0.0
    vpss_prev = 0.0
    exc_gain = ka / (1.0 + ka)
    exc_a = 1.0 - a_exc
    exc_tau_h = -1.0 / np.log(exc_a) if pss_on and 0.0 < exc_a < 1.0 else 0.0
    fmin_seen = 0.0
    fmax_seen = 0.0
    info[0] = np.nan

    for k in range(n_steps + 1):
        tau = k * dt - start
        dval = disturbance_pu(dkind, dpar, tau, samples)
        panel = tau >= 0.0
        omega_t = f_isl if island_mode else 0.0

        # the standard model's turbine
        if code == HYGOV_CODE:
            gg = gate if gate > 1e-3 else 1e-3
            head = (q / gg) * (q / gg)
            pm = a_t * head * (q - q_nl) - d_t * omega_t * gate
        else:
            pw = gate_to_power_pu(gate, g)
            pm = saturation(3.0 * y_ll - 2.0 * pw, pmin, pmax) - d_t * omega_t

        # PSS and exciter (closed loop)
        dv = 0.0
        vpss = 0.0
        if pss_on:
            for bb in range(nbands):
                base = bb * BAND_WIDTH
                x = f_isl - w_state[bb]
                x = bands[base + 2] * x + (1.0 - bands[base + 2]) * s1[bb]
                x = bands[base + 4] * x + (1.0 - bands[base + 4]) * s2[bb]
                vpss += bands[base + 1] * x
            vpss = saturation(vpss, -pss_limit, pss_limit)
            ramp = (vpss - vpss_prev) * exc_tau_h
            vm = exc_gain * (vpss - ramp) + (vm - exc_gain * (vpss_prev - ramp)) * exc_a
            vpss_prev = vpss
            dv = ka * (vpss - vm)

        if mode == 2:
            dist = 0.0 if stopped else dval
            sim_pelec = load0 * (1.0 + np_load * dv) + dist
        else:
            sim_pelec = load0
        if island_mode and mode == 2:
            pe = sim_pelec
        elif pe_mech:
            pe = pm
        else:
            pe = pe0 + ks * delta
        tu_pelec = pel
        tu_pmec = pex + h2 * (omega_r - omega_f) / t_pm
        if mode == 2:
            sim_pmec = pm if island_mode else tu_pelec + dpm * f_isl
        else:
            sim_pmec = tu_pelec

        # the governor's input: the injected or the island's frequency
        if mode == 2:
            fg = f_isl
        else:
            fg = dval
        if panel:
            fg += df0

        # the standard model's governor (algebra at t_k)
        if code == HYGOV_CODE:
            pref = big_r * (init[0] + dp0) if panel else pref0
            e = pref - fg - big_r * c
            pid = c
        else:
            e = -fg - x1
            pref = pref0 + dp0 if panel else pref0

        if k % n_sub == 0:
            j = k // n_sub
            out[0, j] = fg
            out[1, j] = pid
            out[2, j] = gate
            out[3, j] = tu_pelec
            out[4, j] = tu_pmec
            out[5, j] = sim_pmec
            out[6, j] = sim_pelec
            out[7, j] = dv
            out[8, j] = pm
        if k == n_steps:
            break

        # ---- advance the standard model to t_{k+1}
        if code == HYGOV_CODE:
            ef += a_f * (e - ef)
            xi += dt * ef / (r_t * t_r)
            c_free = xi + ef / r_t
            c_new = saturation(c_free, c - velm * dt, c + velm * dt)
            c_new = saturation(c_new, gmin, gmax)
            if c_new != c_free:  # non-windup: the integral holds the limited output
                xi = c_new - ef / r_t
            c = c_new
            gate += a_g * (c - gate)
            gg = gate if gate > 1e-3 else 1e-3
            fq = (1.0 - (q / gg) * (q / gg)) / t_w
            dfq = -2.0 * q / (gg * gg * t_w)
            q += dt * fq / (1.0 - dt * dfq)
        else:
            pi_out = kp2 * e + x2
            pd_out = kd2 * (e - x4) / ta
            x3 += a_ta * (pi_out + pd_out - x3)
            x5 += a_tb * (x3 - x5)
            x2 += dt * ki * e
            x4 += a_ta * (e - x4)
            gate = saturation(gate + dt * saturation(x5, velmn, velmx), gatmn, gatmx)
            y_ll += a_ll * (gate_to_power_pu(gate, g) - y_ll)
            x1 += a_reg * (reg * (pe - pref) - x1)

        # ---- the bench, as the simulator advances it
        if not (island_mode and mode == 2):
            omega_r += dt * (pm - pe - dg * omega_r) / h2
            delta += dt * w0 * omega_r
        omega_f += a_pm * (omega_r - omega_f)
        pex = pe
        pel += a_pe * (pex - pel)
        if pss_on:
            for bb in range(nbands):
                base = bb * BAND_WIDTH
                x = f_isl - w_state[bb]
                y1 = bands[base + 2] * x + (1.0 - bands[base + 2]) * s1[bb]
                w_state[bb] += bands[base + 0] * (f_isl - w_state[bb])
                s1[bb] += bands[base + 3] * (x - s1[bb])
                s2[bb] += bands[base + 5] * (y1 - s2[bb])
        if mode == 2:
            f_isl += dt * (sim_pmec - sim_pelec - dl * f_isl) / h2
            if f_isl < fmin_seen:
                fmin_seen = f_isl
            if f_isl > fmax_seen:
                fmax_seen = f_isl
            if not stopped and (f_isl <= fmin or f_isl >= fmax):
                stopped = True
                info[0] = (k + 1) * dt
    info[1] = fmin_seen
    info[2] = fmax_seen
