"""The source of the simulator's time loop, before the extensions' calls are put in.

:mod:`campaign.simulator.kernel` replaces each ``#@point`` line of :data:`TEMPLATE` with the
calls of the extensions that act at that point of the loop (see
:data:`campaign.model.extensions.POINTS`), compiles the result with numba and caches it.
Per unit throughout; the names ``I_*`` are the baseline's slots of the packed parameters.
"""

TEMPLATE = '''
@njit(cache=True)
def run_kernel(p, states, bands, curves, dpar, samples, n_steps, n_sub, out, info):
    """Integrate the unit over ``n_steps`` steps, writing every ``n_sub``-th state to ``out``
    (a row per recorded signal, in :data:`OUT` order).

    ``states`` is (every extension's states, the offsets of each); ``curves`` the turbine's
    and the valve's piecewise polynomials (breaks, coefficients) x 3. ``info`` receives
    [disturbance stop time (s, NaN if none), lowest and highest frequency deviation].
    """
    q_breaks, q_coefs, pq_breaks, pq_coefs, v_breaks, v_coefs = curves
    xs, xoff = states
    dt = p[I_DT]
    # 0 open loop (frequency injected), 1 gate control, 2 closed loop, 3 prescribed stroke
    mode = int(p[I_MODE])
    island_mode = int(p[I_EMULATION]) == 1
    turbine = int(p[I_TURBINE])  # 0 characteristic, 1 ieee, 2 linear
    kp = p[I_KP]
    ki = p[I_KI]
    kd_td = p[I_KD_OVER_TD]
    a_td = p[I_A_TD]
    # the derivative acts on w e - s f: s = 0 on the error e, s = 1 on the frequency f alone
    d_share = p[I_D_SHARE]
    d_weight = 1.0 - d_share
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
    tw = p[I_TW]
    phi = p[I_PHI]
    hg = p[I_HG]
    a12 = p[I_A12]
    ab22 = p[I_AB22]
    head_exp = p[I_HEAD_EXP]  # the power's exponent of the head (1: Equation 7)
    at = p[I_AT]
    qnl = p[I_QNL]
    g0 = p[I_G0]
    q0 = p[I_Q0]
    h0 = p[I_H0]
    p0 = p[I_P0]
    h2 = p[I_H2]
    ks = p[I_KS]
    dg = p[I_DG]
    pe_mech = p[I_PE_MECH] > 0.0  # the electric power is the mechanical power (no swing)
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
    # each extension's parameters and states
#@slices
    # the conduit that replaces the rigid column, if any
    conduit = -1
    sub_stepped = False  # and whether it advances in sub-steps of its own
#@conduit_choice

    # ---- states, from the steady state
    gate = g0
    gate_h = g0  # gate seen by the water
    valve = 0.0
    integ = g0  # the PID's integral holds the steady-state output
    xd = 0.0  # derivative filter state (of the derivative's input e_d)
    ft = 0.0  # frequency transducer
    ft2 = 0.0  # frequency into the governor
    u_prev = g0
    q = q0
    x_lin = 0.0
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
    j = 0  # the next record's column in out
    k_record = 0  # and its step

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
#@conduit_output
                q_t = q
                head = francis_head_pu(q, qg, omega_t, a12)
            if turbine == 1:
                pm = ieee_power_pu(head, q_t, qnl, at, gate_h, omega_t, 0.0)
            else:
                # the exponent's test stays in the loop: without it, the compiler computes the
                # power function at every step and then selects the head (Equation 7's 1)
                factor = head
                if head_exp != 1.0:
                    factor = head_power_factor(head, head_exp)
                rated = ppoly_eval(pq_breaks, pq_coefs, q_t)  # P_Q(q), Equation 9
                pm = francis_power_pu(factor, rated, omega_t, ab22)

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
            kk = kp + kd_td * d_weight
            u = (kk * (a_err + r * ref) + integ - kd_td * (xd + d_share * f_in)) / (1.0 + kk * r)
            err = a_err - r * (u - ref)
            e_d = d_weight * err - d_share * f_in
        else:
            err = a_err
            e_d = d_weight * err - d_share * f_in
            u = kp * err + integ + kd_td * (e_d - xd)
        u_sat = saturation(u, umin, umax)

        # ======== record
        if k == k_record:  # every n_sub-th step (a count, not k % n_sub at every step)
            out[0, j] = fg
            out[1, j] = u_sat
            out[2, j] = gate
            out[3, j] = tu_pelec
            out[4, j] = tu_pmec
            out[5, j] = sim_pmec
            out[6, j] = sim_pelec
            out[7, j] = head
            out[8, j] = q_t
            out[9, j] = dv
            out[10, j] = pm
            j += 1
            k_record += n_sub
        if k == n_steps:
            break

        # ======== advance to t_{k+1}
        # PID: integral with anti-windup, derivative filter
        if not ((u >= umax and err > 0.0) or (u <= umin and err < 0.0)):
            integ += ki * err * dt
        xd = lag_step(xd, e_d, a_td)
        u_prev = u_sat
        # frequency transducer, and the frequency into the governor
        ft = lag_step(ft, fg, a_tf)
        ft2 = ft
#@governor_frequency ft2

        # servomotor chain
        if mode == 3:
            # the stroke is prescribed (a recorded gate movement replayed): no servo
            gate = saturation(g0 + disturbance_pu(dkind, dpar, tau + dt, samples), gmin, gmax)
        else:
            u_servo = g0 + dval if mode == 1 else u_prev
#@servo_command u_servo
            valve = lag_step(valve, kv * (u_servo - gate), a_tv)
            speed = ppoly_eval(v_breaks, v_coefs, valve) if valve_table else valve
            gate_new = rate_limit(gate + speed * dt, gate, open_rate, close_rate, dt)
            gate = saturation(gate_new, gmin, gmax)
        gate_h = gate
#@gate_to_water gate_h

        # conduits: the heads at the ends, the water column, then the levels
        h_in = hg
#@head h_in
        if turbine == 2:
            x_lin += (1.0 - np.exp(-dt / (0.5 * tw))) * ((gate_h - g0) - x_lin)
            q_in = q0 + x_lin
#@conduit_advance
        else:
            df_q = -(2.0 * q / (qg_eff * qg_eff) + 2.0 * phi * abs(q)) / tw
            q += dt * rigid_column_dq_dt(h_in, head, q, tw, phi) / (1.0 - dt * df_q)
            q_in = q
#@head_advance

        # generator on the grid, and the bench's power estimates
        if not (island_mode and mode == 2):
            omega_r += dt * (pm - pe - dg * omega_r) / h2
            delta += dt * w0 * omega_r
        omega_f = lag_step(omega_f, omega_r, a_pm)
        pex = pe
#@measured_power pex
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
'''
"""The loop, with ``#@point`` lines where the extensions' calls go (see :func:`source`)."""
