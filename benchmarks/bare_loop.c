/* Bare compiled loops of the simulator's equations, the yardstick of benchmarks/simulator.py.
 *
 * The same equations, in the same floating-point order, as campaign/simulator/kernel.py's
 * run_kernel, written as straight-line C for the benchmark's cases only: the parameters come
 * from build_setup() (the packed array p, indexed as kernel.P), the disturbance's parameters
 * from _disturbance() and the steady-state curves as scipy PPoly arrays. What the cases do not
 * use is left out (valve table, other feedbacks and turbine models, island emulation); lags
 * with a gain below 1 are advanced without the kernel's "gain >= 1" branch, and the lags the
 * baseline switches off (gain 1) are left out. simulator.py checks these assumptions before
 * calling, and compares the recorded outputs with simulate()'s.
 *
 * Records every n_sub-th step, the kernel's 11 signals (row-major out[n_out][11]):
 * freq_dev, pid_out, gate, TU_pelec, TU_pmec, Sim_pmec, Sim_pelec, head, flow, pss_dv, pmec.
 *
 * Build: gcc -O2 -shared -fPIC bare_loop.c -o bare_loop.so -lm   (no -ffast-math)
 */

#include <math.h>
#include <stdlib.h>

/* the parameters, by name: benchmarks/simulator.py rearranges the kernel's packed array
   (campaign/simulator/kernel.py, SLOTS) into this order by these names */
enum {
    DT, MODE, EMULATION, TURBINE, KP, KI, KD_OVER_TD, A_TD, R, FB, A_PT, A_TF, DB, UMIN, UMAX,
    REF0, KV, A_TV, VALVE_TABLE, OPEN_RATE, CLOSE_RATE, GMIN, GMAX, DEAD_STEPS, BACKLASH, A_PL,
    A_FL, TAIL_K, A_TAIL, TW, PHI, HG, A12, AB22, AT, QNL, G0, Q0, H0, P0, ELASTIC, NSEG, L_SEG,
    C_SEG, PHI_SEG, L_FIRST, SEG_SUBSTEPS, DT_SEG_SUBSTEP, SURGE, TW_TUN, PHI_TUN, CS, H2, KS, DG, W0, A_PE, T_PM, A_PM, DL, DPM, FMIN,
    FMAX, PSS, NBANDS, PSS_LIMIT, KA, A_EXC, NP, DKIND, START, DF0, DP0, N_PARAMS
};
enum { N_OUT = 11, BAND_WIDTH = 6, MAX_SEG = 64 };
#define MIN_GATE_FLOW_PU 1e-3

static const double TWO_PI = 2.0 * 3.141592653589793;

/* piecewise polynomial, scipy PPoly layout: breaks[m + 1], coefs[k][m] (row-major) */
typedef struct {
    const double *breaks;
    const double *coefs;
    long m;
    long k;
} ppoly;

static inline double ppoly_eval(const ppoly *c, double x)
{
    long m = c->m, i;
    if (x >= c->breaks[m - 1]) {
        i = m - 1;
    } else {
        long lo = 0, hi = m - 1;
        while (lo < hi) {
            long mid = (lo + hi + 1) / 2;
            if (c->breaks[mid] <= x)
                lo = mid;
            else
                hi = mid - 1;
        }
        i = lo;
    }
    double dx = x - c->breaks[i];
    double y = c->coefs[i];
    for (long j = 1; j < c->k; j++)
        y = y * dx + c->coefs[j * m + i];
    return y;
}

static inline double clip(double x, double lo, double hi)
{
    if (x < lo)
        return lo;
    if (x > hi)
        return hi;
    return x;
}

/* logarithmic sweep, d = [crest, duration, f0, f1, law (0), ln(f1/f0)] */
static inline double sweep(const double *d, double tau)
{
    if (tau < 0.0 || tau > d[1])
        return 0.0;
    double phase = TWO_PI * d[2] * d[1] / d[5] * expm1(tau * d[5] / d[1]);
    return d[0] * sin(phase);
}

/* ------------------------------------------------------------------ baseline
 * Rigid water column, characteristic turbine, open loop (frequency sweep injected), gate
 * feedback, no extension, on the grid.
 */
void baseline_sweep(const double *p, const double *dpar,
                    const double *q_breaks, const double *q_coefs, long q_m, long q_k,
                    const double *pq_breaks, const double *pq_coefs, long pq_m, long pq_k,
                    long n_steps, long n_sub, double *out)
{
    const ppoly qc = {q_breaks, q_coefs, q_m, q_k};
    const ppoly pc = {pq_breaks, pq_coefs, pq_m, pq_k};
    const double dt = p[DT], kp = p[KP], ki = p[KI], kd_td = p[KD_OVER_TD], a_td = p[A_TD];
    const double r = p[R], a_tf = p[A_TF], db = p[DB], umin = p[UMIN], umax = p[UMAX];
    const double ref0 = p[REF0], kv = p[KV], a_tv = p[A_TV];
    const double up = p[OPEN_RATE] * dt, down = p[CLOSE_RATE] * dt;
    const double gmin = p[GMIN], gmax = p[GMAX];
    const double tw = p[TW], phi = p[PHI], hg = p[HG], g0 = p[G0], q0 = p[Q0], p0 = p[P0];
    const double h2 = p[H2], ks = p[KS], dg = p[DG], w0 = p[W0], a_pe = p[A_PE];
    const double t_pm = p[T_PM], a_pm = p[A_PM];
    const double start = p[START], df0 = p[DF0], dp0 = p[DP0];

    double gate = g0, valve = 0.0, integ = g0, xd = 0.0, ft = 0.0, q = q0;
    double omega_r = 0.0, omega_f = 0.0, delta = 0.0, pex = p0, pel = p0;

    for (long k = 0;; k++) {
        /* algebra at t_k */
        double tau = k * dt - start;
        int panel = tau >= 0.0;
        double dval = sweep(dpar, tau);
        double qg = ppoly_eval(&qc, gate);
        if (qg < MIN_GATE_FLOW_PU)
            qg = MIN_GATE_FLOW_PU;
        double rr = q / qg;
        double head = rr * rr;
        double pm = head * ppoly_eval(&pc, q);
        double pe = p0 + ks * delta;
        double tu_pelec = pel;
        double tu_pmec = pex + h2 * (omega_r - omega_f) / t_pm;

        double fg = dval;
        if (panel)
            fg += df0;
        double f_in = ft > db ? ft - db : (ft < -db ? ft + db : 0.0);
        double ref = panel ? ref0 + dp0 : ref0;
        double err = -f_in - r * (gate - ref);
        double u = kp * err + integ + kd_td * (err - xd);
        double u_sat = clip(u, umin, umax);

        if (k % n_sub == 0) {
            double *o = out + (k / n_sub) * N_OUT;
            o[0] = fg;
            o[1] = u_sat;
            o[2] = gate;
            o[3] = tu_pelec;
            o[4] = tu_pmec;
            o[5] = tu_pelec;
            o[6] = p0;
            o[7] = head;
            o[8] = q;
            o[9] = 0.0;
            o[10] = pm;
        }
        if (k == n_steps)
            break;

        /* advance to t_{k+1} */
        if (!((u >= umax && err > 0.0) || (u <= umin && err < 0.0)))
            integ += ki * err * dt;
        xd = xd + a_td * (err - xd);
        ft = ft + a_tf * (fg - ft);
        valve = valve + a_tv * (kv * (u_sat - gate) - valve);
        double target = gate + valve * dt;
        double step = target - gate;
        double g = step > up ? gate + up : (step < -down ? gate - down : target);
        gate = clip(g, gmin, gmax);
        double f_q = (hg - head - phi * q * fabs(q)) / tw;
        double df_q = -(2.0 * q / (qg * qg) + 2.0 * phi * fabs(q)) / tw;
        q += dt * f_q / (1.0 - dt * df_q);
        omega_r += dt * (pm - pe - dg * omega_r) / h2;
        delta += dt * w0 * omega_r;
        omega_f = omega_f + a_pm * (omega_r - omega_f);
        pex = pe;
        pel = pel + a_pe * (pex - pel);
    }
}

/* ------------------------------------------------------------------ full model
 * Every extension: servo dead time (fractional delay line), backlash, elastic penstock of
 * NSEG segments behind a surge tank, tailwater rise, extra power and frequency transducer
 * lags; characteristic turbine, gate feedback, on the grid. Open loop with the frequency
 * sweep injected (closed = 0), or closed loop on the bench's island with a load step and the
 * PSS and exciter emulation (closed = 1). Returns info = [stop time (NaN if none), lowest and
 * highest island frequency deviation].
 */
static inline __attribute__((always_inline)) int
full_body(const double *p, const double *bands, const double *dpar,
          const double *q_breaks, const double *q_coefs, long q_m, long q_k,
          const double *pq_breaks, const double *pq_coefs, long pq_m, long pq_k,
          long n_steps, long n_sub, double *out, double *info, const int closed)
{
    const ppoly qc = {q_breaks, q_coefs, q_m, q_k};
    const ppoly pc = {pq_breaks, pq_coefs, pq_m, pq_k};
    const double dt = p[DT], kp = p[KP], ki = p[KI], kd_td = p[KD_OVER_TD], a_td = p[A_TD];
    const double r = p[R], a_tf = p[A_TF], db = p[DB], umin = p[UMIN], umax = p[UMAX];
    const double ref0 = p[REF0], kv = p[KV], a_tv = p[A_TV];
    const double up = p[OPEN_RATE] * dt, down = p[CLOSE_RATE] * dt;
    const double gmin = p[GMIN], gmax = p[GMAX];
    const double dead_steps = p[DEAD_STEPS], blw = p[BACKLASH], a_pl = p[A_PL], a_fl = p[A_FL];
    const double tail_k = p[TAIL_K], a_tail = p[A_TAIL];
    const double hg = p[HG], g0 = p[G0], q0 = p[Q0], p0 = p[P0];
    const long nseg = (long)p[NSEG];
    const double l_seg = p[L_SEG], c_seg = p[C_SEG], phi_seg = p[PHI_SEG];
    const double l_first = p[L_FIRST];  /* the first segment's, with the rigid intake's */
    const long sub = (long)p[SEG_SUBSTEPS];
    const double dt_sub = p[DT_SEG_SUBSTEP];
    const double tw_tun = p[TW_TUN], phi_tun = p[PHI_TUN], cs = p[CS];
    const double h2 = p[H2], ks = p[KS], dg = p[DG], w0 = p[W0], a_pe = p[A_PE];
    const double t_pm = p[T_PM], a_pm = p[A_PM];
    const double dl = p[DL], dpm = p[DPM], fmin = p[FMIN], fmax = p[FMAX];
    const long nbands = (long)p[NBANDS];
    const double pss_limit = p[PSS_LIMIT], ka = p[KA], a_exc = p[A_EXC], np_load = p[NP];
    const double start = p[START], df0 = p[DF0], dp0 = p[DP0];
    const double half = 0.5 * blw;
    const long whole = (long)dead_steps;
    const double frac = dead_steps - whole;

    if (nseg < 1 || nseg > MAX_SEG || nbands > 3)
        return -1;
    const long nbuf = whole + 3;
    double *buf = malloc(nbuf * sizeof(double));
    if (!buf)
        return -2;

    double gate = g0, gate_h = g0, valve = 0.0, integ = g0, xd = 0.0, ft = 0.0, ft2 = 0.0;
    for (long i = 0; i < nbuf; i++)
        buf[i] = g0;
    long widx = 0;
    double qn[MAX_SEG], hn[MAX_SEG];
    double q_tun = q0, h_tank = hg - phi_tun * q0 * fabs(q0), h_up = h_tank;
    for (long i = 0; i < nseg; i++) {
        qn[i] = q0;
        h_up -= phi_seg * q0 * fabs(q0);
        hn[i] = h_up;
    }
    double tail = 0.0, omega_r = 0.0, omega_f = 0.0, delta = 0.0;
    double pex = p0, pel = p0, f_isl = 0.0, load0 = p0;
    int stopped = 0;
    double w_state[3] = {0.0, 0.0, 0.0}, s1[3] = {0.0, 0.0, 0.0}, s2[3] = {0.0, 0.0, 0.0};
    double vm = 0.0, fmin_seen = 0.0, fmax_seen = 0.0, vpss_prev = 0.0;
    const double exc_gain = ka / (1.0 + ka), exc_a = 1.0 - a_exc;
    const double exc_tau_h = (closed && exc_a > 0.0 && exc_a < 1.0) ? -1.0 / log(exc_a) : 0.0;
    info[0] = NAN;

    for (long k = 0;; k++) {
        /* algebra at t_k */
        double tau = k * dt - start;
        int panel = tau >= 0.0;
        double dval = closed ? (tau < 0.0 ? 0.0 : dpar[0]) : sweep(dpar, tau);
        double qg = ppoly_eval(&qc, gate_h);
        if (qg < MIN_GATE_FLOW_PU)
            qg = MIN_GATE_FLOW_PU;
        double head = hn[nseg - 1];
        double q_t = qg * sqrt(head > 0.0 ? head : 0.0);
        double pm = head * ppoly_eval(&pc, q_t);

        double dv = 0.0, vpss = 0.0;
        if (closed) {
            for (long b = 0; b < nbands; b++) {
                const double *bd = bands + b * BAND_WIDTH;
                double x = f_isl - w_state[b];
                x = bd[2] * x + (1.0 - bd[2]) * s1[b];
                x = bd[4] * x + (1.0 - bd[4]) * s2[b];
                vpss += bd[1] * x;
            }
            vpss = clip(vpss, -pss_limit, pss_limit);
            double ramp = (vpss - vpss_prev) * exc_tau_h;
            vm = exc_gain * (vpss - ramp) + (vm - exc_gain * (vpss_prev - ramp)) * exc_a;
            vpss_prev = vpss;
            dv = ka * (vpss - vm);
        }
        double sim_pelec;
        if (closed)
            sim_pelec = load0 * (1.0 + np_load * dv) + (stopped ? 0.0 : dval);
        else
            sim_pelec = load0;
        double pe = p0 + ks * delta;
        double tu_pelec = pel;
        double tu_pmec = pex + h2 * (omega_r - omega_f) / t_pm;
        double sim_pmec = closed ? tu_pelec + dpm * f_isl : tu_pelec;

        double fg = closed ? f_isl : dval;
        if (panel)
            fg += df0;
        double f_in = ft2 > db ? ft2 - db : (ft2 < -db ? ft2 + db : 0.0);
        double ref = panel ? ref0 + dp0 : ref0;
        double err = -f_in - r * (gate - ref);
        double u = kp * err + integ + kd_td * (err - xd);
        double u_sat = clip(u, umin, umax);

        if (k % n_sub == 0) {
            double *o = out + (k / n_sub) * N_OUT;
            o[0] = fg;
            o[1] = u_sat;
            o[2] = gate;
            o[3] = tu_pelec;
            o[4] = tu_pmec;
            o[5] = sim_pmec;
            o[6] = sim_pelec;
            o[7] = head;
            o[8] = q_t;
            o[9] = dv;
            o[10] = pm;
        }
        if (k == n_steps)
            break;

        /* advance to t_{k+1}: governor */
        if (!((u >= umax && err > 0.0) || (u <= umin && err < 0.0)))
            integ += ki * err * dt;
        xd = xd + a_td * (err - xd);
        ft = ft + a_tf * (fg - ft);
        ft2 = ft2 + a_fl * (ft - ft2);

        /* servomotor: dead time, valve, rate limits, stops, backlash */
        buf[widx] = u_sat;
        long i0 = widx - whole;
        if (i0 < 0)
            i0 += nbuf;
        long i1 = i0 - 1;
        if (i1 < 0)
            i1 += nbuf;
        double u_servo = (1.0 - frac) * buf[i0] + frac * buf[i1];
        if (++widx == nbuf)
            widx = 0;
        valve = valve + a_tv * (kv * (u_servo - gate) - valve);
        double target = gate + valve * dt;
        double step = target - gate;
        double g = step > up ? gate + up : (step < -down ? gate - down : target);
        gate = clip(g, gmin, gmax);
        if (gate_h < gate - half)
            gate_h = gate - half;
        else if (gate_h > gate + half)
            gate_h = gate + half;

        /* elastic penstock from the surge tank */
        double h_in = h_tank - tail;
        for (long m = 0; m < sub; m++) {  /* the column's sub-steps of dt_sub */
            for (long i = 0; i < nseg; i++) {
                double hu = i == 0 ? h_in : hn[i - 1];
                qn[i] += dt_sub / (i == 0 ? l_first : l_seg) * (hu - hn[i] - phi_seg * qn[i] * fabs(qn[i]));
            }
            for (long i = 0; i < nseg - 1; i++)
                hn[i] += dt_sub / c_seg * (qn[i] - qn[i + 1]);
            double hl = hn[nseg - 1] > 1e-9 ? hn[nseg - 1] : 1e-9;
            double sq = sqrt(hl);
            double fh = (qn[nseg - 1] - qg * sq) / (0.5 * c_seg);
            double dfh = -qg / (2.0 * sq * 0.5 * c_seg);
            hn[nseg - 1] = hl + dt_sub * fh / (1.0 - dt_sub * dfh);
        }
        /* headrace tunnel and tank, tailwater */
        q_tun += dt / tw_tun * (hg - h_tank - phi_tun * q_tun * fabs(q_tun));
        h_tank += dt / cs * (q_tun - qn[0]);
        tail = tail + a_tail * (tail_k * (q_t - q0) - tail);

        /* generator on the grid, the bench's power estimates */
        omega_r += dt * (pm - pe - dg * omega_r) / h2;
        delta += dt * w0 * omega_r;
        omega_f = omega_f + a_pm * (omega_r - omega_f);
        pex = pex + a_pl * (pe - pex);
        pel = pel + a_pe * (pex - pel);

        if (closed) {
            /* PSS and exciter */
            for (long b = 0; b < nbands; b++) {
                const double *bd = bands + b * BAND_WIDTH;
                double x = f_isl - w_state[b];
                double y1 = bd[2] * x + (1.0 - bd[2]) * s1[b];
                w_state[b] = w_state[b] + bd[0] * (f_isl - w_state[b]);
                s1[b] = s1[b] + bd[3] * (x - s1[b]);
                s2[b] = s2[b] + bd[5] * (y1 - s2[b]);
            }
            /* the bench's island */
            f_isl += dt * (sim_pmec - sim_pelec - dl * f_isl) / h2;
            if (f_isl < fmin_seen)
                fmin_seen = f_isl;
            if (f_isl > fmax_seen)
                fmax_seen = f_isl;
            if (!stopped && (f_isl <= fmin || f_isl >= fmax)) {
                stopped = 1;
                info[0] = (k + 1) * dt;
            }
        }
    }
    info[1] = fmin_seen;
    info[2] = fmax_seen;
    free(buf);
    return 0;
}

int full_sweep(const double *p, const double *bands, const double *dpar,
               const double *q_breaks, const double *q_coefs, long q_m, long q_k,
               const double *pq_breaks, const double *pq_coefs, long pq_m, long pq_k,
               long n_steps, long n_sub, double *out, double *info)
{
    return full_body(p, bands, dpar, q_breaks, q_coefs, q_m, q_k, pq_breaks, pq_coefs, pq_m,
                     pq_k, n_steps, n_sub, out, info, 0);
}

int full_closed(const double *p, const double *bands, const double *dpar,
                const double *q_breaks, const double *q_coefs, long q_m, long q_k,
                const double *pq_breaks, const double *pq_coefs, long pq_m, long pq_k,
                long n_steps, long n_sub, double *out, double *info)
{
    return full_body(p, bands, dpar, q_breaks, q_coefs, q_m, q_k, pq_breaks, pq_coefs, pq_m,
                     pq_k, n_steps, n_sub, out, info, 1);
}
