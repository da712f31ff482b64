"""The simulator's time loop, compiled with numba.

One fixed-step loop over the whole unit: governor, servomotor chain, conduits, turbine,
generator on the grid, bench island and PSS emulation. Parameters come packed in a float
array indexed by the names of :class:`P`; the caller (``campaign.simulator.core``) fills it
from the plan. Linear lags are advanced exactly over the step (``1 - exp(-dt/T)``), the water
column with a linearly implicit Euler step, the rest with semi-implicit Euler.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..model.blocks import backlash, dead_band, delay_line, lag_step, rate_limit, saturation
from ..model.turbine import ppoly_eval
from .disturbances import disturbance_pu

MIN_GATE_FLOW_PU = 1e-3


_NAMES = (
        # time and modes
        "DT", "MODE", "EMULATION", "TURBINE",
        # governor
        "KP", "KI", "KD_OVER_TD", "A_TD", "R", "FB", "A_PT", "A_TF", "DB", "UMIN", "UMAX",
        "REF0",
        # servo
        "KV", "A_TV", "VALVE_TABLE", "OPEN_RATE", "CLOSE_RATE", "GMIN", "GMAX",
        # extensions
        "DEAD_STEPS", "BACKLASH", "A_PL", "A_FL", "TAIL_K", "A_TAIL",
        # conduits and turbine
        "TW", "PHI", "HG", "A12", "AB22", "AT", "QNL", "G0", "Q0", "H0", "P0",
        "ELASTIC", "NSEG", "L_SEG", "C_SEG", "PHI_SEG",
        "SURGE", "TW_TUN", "PHI_TUN", "CS",
        # generator, grid, bench
        "H2", "KS", "DG", "W0", "A_PE", "T_PM", "A_PM",
        # island
        "DL", "DPM", "FMIN", "FMAX",
        # PSS and exciter
        "PSS", "NBANDS", "PSS_LIMIT", "KA", "A_EXC", "NP",
        # disturbance and controller panel
        "DKIND", "START", "DF0", "DP0",
    )
# indices of the packed parameter array (module constants, so numba folds them)
(
    I_DT, I_MODE, I_EMULATION, I_TURBINE, I_KP, I_KI,
    I_KD_OVER_TD, I_A_TD, I_R, I_FB, I_A_PT, I_A_TF,
    I_DB, I_UMIN, I_UMAX, I_REF0, I_KV, I_A_TV,
    I_VALVE_TABLE, I_OPEN_RATE, I_CLOSE_RATE, I_GMIN, I_GMAX, I_DEAD_STEPS,
    I_BACKLASH, I_A_PL, I_A_FL, I_TAIL_K, I_A_TAIL, I_TW,
    I_PHI, I_HG, I_A12, I_AB22, I_AT, I_QNL,
    I_G0, I_Q0, I_H0, I_P0, I_ELASTIC, I_NSEG,
    I_L_SEG, I_C_SEG, I_PHI_SEG, I_SURGE, I_TW_TUN, I_PHI_TUN,
    I_CS, I_H2, I_KS, I_DG, I_W0, I_A_PE,
    I_T_PM, I_A_PM, I_DL, I_DPM, I_FMIN, I_FMAX,
    I_PSS, I_NBANDS, I_PSS_LIMIT, I_KA, I_A_EXC, I_NP,
    I_DKIND, I_START, I_DF0, I_DP0,
) = range(70)
N_PARAMS = len(_NAMES)


class P:
    """Indices of the packed parameter array, by name (``p[P.KP]``)."""


for _i, _n in enumerate(_NAMES):
    setattr(P, _n, _i)

# PSS band layout in the band array: per band [A_W, K, R1, A1, R2, A2]
BAND_WIDTH = 6

OUT = ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec", "Sim_pmec", "Sim_pelec",
       "head", "flow", "pss_dv", "pmec")
N_OUT = len(OUT)


@njit(cache=True)
def run_kernel(p, bands, q_breaks, q_coefs, pq_breaks, pq_coefs, v_breaks, v_coefs,
               dpar, samples, n_steps, n_sub, out, info):
    """Integrate the unit over ``n_steps`` steps, writing every ``n_sub``-th state to ``out``.

    ``info`` receives [disturbance stop time (s, NaN if none), lowest and highest frequency
    deviation].
    """
    dt = p[I_DT]
    # 0 open loop (frequency injected), 1 gate control, 2 closed loop, 3 prescribed stroke
    mode = int(p[I_MODE])
    island_mode = int(p[I_EMULATION]) == 1
    turbine = int(p[I_TURBINE])  # 0 characteristic, 1 ieee, 2 linear
    kp = p[I_KP]
    ki = p[I_KI]
    kd_td = p[I_KD_OVER_TD]
    a_td = p[I_A_TD]
    r = p[I_R]
    fb = int(p[I_FB])  # 0 gate, 1 pid output, 2 power
    a_pt = p[I_A_PT]
    a_tf = p[I_A_TF]
    db = p[I_DB]
    umin = p[I_UMIN]
    umax = p[I_UMAX]
    ref0 = p[I_REF0]
    kv = p[I_KV]
    a_tv = p[I_A_TV]
    valve_table = p[I_VALVE_TABLE] > 0.0
    open_rate = p[I_OPEN_RATE]
    close_rate = p[I_CLOSE_RATE]
    gmin = p[I_GMIN]
    gmax = p[I_GMAX]
    dead_steps = p[I_DEAD_STEPS]
    blw = p[I_BACKLASH]
    a_pl = p[I_A_PL]
    a_fl = p[I_A_FL]
    tail_k = p[I_TAIL_K]
    a_tail = p[I_A_TAIL]
    tw = p[I_TW]
    phi = p[I_PHI]
    hg = p[I_HG]
    a12 = p[I_A12]
    ab22 = p[I_AB22]
    at = p[I_AT]
    qnl = p[I_QNL]
    g0 = p[I_G0]
    q0 = p[I_Q0]
    h0 = p[I_H0]
    p0 = p[I_P0]
    elastic = p[I_ELASTIC] > 0.0
    nseg = int(p[I_NSEG])
    l_seg = p[I_L_SEG]
    c_seg = p[I_C_SEG]
    phi_seg = p[I_PHI_SEG]
    surge = p[I_SURGE] > 0.0
    tw_tun = p[I_TW_TUN]
    phi_tun = p[I_PHI_TUN]
    cs = p[I_CS]
    h2 = p[I_H2]
    ks = p[I_KS]
    dg = p[I_DG]
    w0 = p[I_W0]
    a_pe = p[I_A_PE]
    t_pm = p[I_T_PM]
    a_pm = p[I_A_PM]
    dl = p[I_DL]
    dpm = p[I_DPM]
    fmin = p[I_FMIN]
    fmax = p[I_FMAX]
    pss_on = p[I_PSS] > 0.0
    nbands = int(p[I_NBANDS])
    pss_limit = p[I_PSS_LIMIT]
    ka = p[I_KA]
    a_exc = p[I_A_EXC]
    np_load = p[I_NP]
    dkind = int(p[I_DKIND])
    start = p[I_START]
    df0 = p[I_DF0]
    dp0 = p[I_DP0]

    # ---- states, from the steady state
    gate = g0
    gate_h = g0  # gate seen by the water, after the backlash
    valve = 0.0
    integ = g0  # the PID's integral holds the steady-state output
    xd = 0.0  # derivative filter state (error)
    ft = 0.0  # frequency transducer
    ft2 = 0.0  # extra frequency lag
    u_prev = g0
    buf = np.full(int(dead_steps) + 3, g0)
    widx = 0
    q = q0
    x_lin = 0.0
    qn = np.full(max(nseg, 1), q0)
    hn = np.empty(max(nseg, 1))
    q_tun = q0
    h_tank = hg - phi_tun * q0 * abs(q0)
    if elastic:
        # steady heads along the penstock: friction spread evenly
        h_up = h_tank if surge else hg
        for i in range(nseg):
            h_up -= phi_seg * q0 * abs(q0)
            hn[i] = h_up
    tail = 0.0
    omega_r = 0.0
    omega_f = 0.0
    delta = 0.0
    pe0 = p0
    pex = pe0
    pel = pe0
    pfb = pe0
    f_isl = 0.0
    stopped = False
    load0 = pe0
    w_state = np.zeros(3)
    s1 = np.zeros(3)
    s2 = np.zeros(3)
    vm = 0.0
    vpss_prev = 0.0
    # exciter loop: vm is a lag of gain ka/(1+ka) and time constant tr/(1+ka), far shorter
    # than the step; it is advanced exactly for a PSS output that ramps over the step
    exc_gain = ka / (1.0 + ka)
    exc_a = 1.0 - a_exc
    exc_tau_h = -1.0 / np.log(exc_a) if pss_on and 0.0 < exc_a < 1.0 else 0.0
    fmin_seen = 0.0
    fmax_seen = 0.0
    info[0] = np.nan

    for k in range(n_steps + 1):
        # ======== algebra at t_k
        tau = k * dt - start
        dval = disturbance_pu(dkind, dpar, tau, samples)
        panel = tau >= 0.0
        omega_t = f_isl if island_mode else 0.0
        # turbine and conduit
        if turbine == 1:
            qg = gate_h if gate_h > MIN_GATE_FLOW_PU else MIN_GATE_FLOW_PU
        else:
            qg = ppoly_eval(q_breaks, q_coefs, gate_h)
            if qg < MIN_GATE_FLOW_PU:
                qg = MIN_GATE_FLOW_PU
        qg_eff = qg * (1.0 + a12 * omega_t)
        if turbine == 2:
            dgate = gate_h - g0
            q_t = q0 + x_lin
            head = h0 + 2.0 * (x_lin - dgate)
            pm = p0 + 3.0 * x_lin - 2.0 * dgate
        else:
            if elastic:
                head = hn[nseg - 1]
                q_t = qg_eff * np.sqrt(head if head > 0.0 else 0.0)
            else:
                q_t = q
                rr = q / qg_eff
                head = rr * rr
            if turbine == 1:
                pm = at * head * (q_t - qnl)
            else:
                pm = head * ppoly_eval(pq_breaks, pq_coefs, q_t) * (1.0 + ab22 * omega_t)

        # PSS and exciter (closed loop)
        dv = 0.0
        vpss = 0.0
        if pss_on:
            for b in range(nbands):
                base = b * BAND_WIDTH
                x = f_isl - w_state[b]
                x = bands[base + 2] * x + (1.0 - bands[base + 2]) * s1[b]
                x = bands[base + 4] * x + (1.0 - bands[base + 4]) * s2[b]
                vpss += bands[base + 1] * x
            vpss = saturation(vpss, -pss_limit, pss_limit)
            ramp = (vpss - vpss_prev) * exc_tau_h
            vm = exc_gain * (vpss - ramp) + (vm - exc_gain * (vpss_prev - ramp)) * exc_a
            vpss_prev = vpss
            dv = ka * (vpss - vm)

        # island load and mechanical power seen by the bench
        if mode == 2:
            dist = 0.0 if stopped else dval
            sim_pelec = load0 * (1.0 + np_load * dv) + dist
        else:
            sim_pelec = load0

        # electric power
        if island_mode and mode == 2:
            pe = sim_pelec
        else:
            pe = pe0 + ks * delta
        tu_pelec = pel
        tu_pmec = pex + h2 * (omega_r - omega_f) / t_pm
        if mode == 2:
            sim_pmec = pm if island_mode else tu_pelec + dpm * f_isl
        else:
            sim_pmec = tu_pelec

        # governor
        if mode == 2:
            fg = f_isl
        elif mode == 0:
            fg = dval
        else:
            fg = 0.0
        if panel:
            fg += df0
        f_in = dead_band(ft2, db)
        ref = ref0 + dp0 if panel else ref0
        a_err = -f_in
        if fb == 0:
            a_err -= r * (gate - ref)
        elif fb == 2:
            a_err -= r * (pfb - ref)
        if fb == 1:
            # droop on the PID's own output: solve the algebraic loop exactly
            kk = kp + kd_td
            u = (kk * (a_err + r * ref) + integ - kd_td * xd) / (1.0 + kk * r)
            err = a_err - r * (u - ref)
        else:
            err = a_err
            u = kp * err + integ + kd_td * (err - xd)
        u_sat = saturation(u, umin, umax)

        # ======== record
        if k % n_sub == 0:
            j = k // n_sub
            out[j, 0] = fg
            out[j, 1] = u_sat
            out[j, 2] = gate
            out[j, 3] = tu_pelec
            out[j, 4] = tu_pmec
            out[j, 5] = sim_pmec
            out[j, 6] = sim_pelec
            out[j, 7] = head
            out[j, 8] = q_t
            out[j, 9] = dv
            out[j, 10] = pm
        if k == n_steps:
            break

        # ======== advance to t_{k+1}
        # PID: integral with anti-windup, derivative filter
        if not ((u >= umax and err > 0.0) or (u <= umin and err < 0.0)):
            integ += ki * err * dt
        xd = lag_step(xd, err, a_td)
        u_prev = u_sat
        # frequency transducers
        ft = lag_step(ft, fg, a_tf)
        ft2 = lag_step(ft2, ft, a_fl)

        # servomotor chain
        if mode == 3:
            # the stroke is prescribed (a recorded gate movement replayed): no servo
            gate = saturation(g0 + disturbance_pu(dkind, dpar, tau + dt, samples), gmin, gmax)
        else:
            u_servo = g0 + dval if mode == 1 else u_prev
            u_servo = delay_line(buf, widx, u_servo, dead_steps)
            widx += 1
            if widx == buf.shape[0]:
                widx = 0
            valve = lag_step(valve, kv * (u_servo - gate), a_tv)
            speed = ppoly_eval(v_breaks, v_coefs, valve) if valve_table else valve
            gate_new = rate_limit(gate + speed * dt, gate, open_rate, close_rate, dt)
            gate = saturation(gate_new, gmin, gmax)
        if blw > 0.0:
            gate_h = backlash(gate, gate_h, blw)
        else:
            gate_h = gate

        # conduits
        h_in = (h_tank if surge else hg) - tail
        if turbine == 2:
            x_lin += (1.0 - np.exp(-dt / (0.5 * tw))) * ((gate_h - g0) - x_lin)
            q_in = q0 + x_lin
        elif elastic:
            for i in range(nseg):
                hu = h_in if i == 0 else hn[i - 1]
                qn[i] += dt / l_seg * (hu - hn[i] - phi_seg * qn[i] * abs(qn[i]))
            for i in range(nseg - 1):
                hn[i] += dt / c_seg * (qn[i] - qn[i + 1])
            # turbine node, half a segment's storage, linearly implicit
            hl = hn[nseg - 1] if hn[nseg - 1] > 1e-9 else 1e-9
            sq = np.sqrt(hl)
            fh = (qn[nseg - 1] - qg_eff * sq) / (0.5 * c_seg)
            dfh = -qg_eff / (2.0 * sq * 0.5 * c_seg)
            hn[nseg - 1] = hl + dt * fh / (1.0 - dt * dfh)
            q_in = qn[0]
        else:
            f_q = (h_in - head - phi * q * abs(q)) / tw
            df_q = -(2.0 * q / (qg_eff * qg_eff) + 2.0 * phi * abs(q)) / tw
            q += dt * f_q / (1.0 - dt * df_q)
            q_in = q
        if surge:
            q_tun += dt / tw_tun * (hg - h_tank - phi_tun * q_tun * abs(q_tun))
            h_tank += dt / cs * (q_tun - q_in)
        if tail_k > 0.0:
            tail = lag_step(tail, tail_k * (q_t - q0), a_tail)

        # generator on the grid, and the bench's power estimates
        if not (island_mode and mode == 2):
            omega_r += dt * (pm - pe - dg * omega_r) / h2
            delta += dt * w0 * omega_r
        omega_f = lag_step(omega_f, omega_r, a_pm)
        pex = lag_step(pex, pe, a_pl)
        pel = lag_step(pel, pex, a_pe)
        pfb = lag_step(pfb, pex, a_pt)

        # PSS and exciter states (inputs of t_k)
        if pss_on:
            for b in range(nbands):
                base = b * BAND_WIDTH
                x = f_isl - w_state[b]
                y1 = bands[base + 2] * x + (1.0 - bands[base + 2]) * s1[b]
                w_state[b] = lag_step(w_state[b], f_isl, bands[base + 0])
                s1[b] = lag_step(s1[b], x, bands[base + 3])
                s2[b] = lag_step(s2[b], y1, bands[base + 5])

        # island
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
