"""The simulator's time loop, generated from the extension registry and compiled with numba.

One fixed-step loop over the whole unit: governor, servomotor chain, conduits, turbine,
generator on the grid, bench island and PSS emulation. Linear lags are advanced exactly over
the step (``1 - exp(-dt/T)``), the water column with a linearly implicit Euler step, the rest
with semi-implicit Euler.

The loop's source is :data:`TEMPLATE` with, at each named point of the loop
(:data:`campaign.model.extensions.POINTS`), the calls of the registry's extensions that act
there. The generated module is written once into the cache folder (named by a hash of every
source it compiles, so that a changed extension compiles anew) and imported from there, and
numba caches its machine code beside it; :func:`source` gives it.

Parameters come packed in one float array: the baseline model's slots (:data:`BASE_SLOTS`,
indexed by :class:`P`) and then each extension's slots in the registry's order
(:data:`LAYOUT`); each extension's states come in one float array with the offsets of each.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import os
import sys
import tempfile
from pathlib import Path

from ..model.extensions import REGISTRY
from ..model.extensions.base import POINTS

MIN_GATE_FLOW_PU = 1e-3

BASE_SLOTS = (
    # time and modes
    "DT", "MODE", "EMULATION", "TURBINE",
    # governor
    "KP", "KI", "KD_OVER_TD", "A_TD", "R", "FB", "A_PT", "A_TF", "DB", "UMIN", "UMAX",
    "REF0",
    # servo
    "KV", "A_TV", "VALVE_TABLE", "OPEN_RATE", "CLOSE_RATE", "GMIN", "GMAX",
    # conduits and turbine
    "TW", "PHI", "HG", "A12", "AB22", "AT", "QNL", "G0", "Q0", "H0", "P0",
    # generator, grid, bench
    "H2", "KS", "DG", "W0", "A_PE", "T_PM", "A_PM",
    # island
    "DL", "DPM", "FMIN", "FMAX",
    # PSS and exciter
    "PSS", "NBANDS", "PSS_LIMIT", "KA", "A_EXC", "NP",
    # disturbance and controller panel
    "DKIND", "START", "DF0", "DP0",
)
"""The baseline model's slots of the packed parameters, in order."""


def _layout():
    spans, at = [], len(BASE_SLOTS)
    for ext in REGISTRY:
        spans.append((at, at + len(ext.slots)))
        at += len(ext.slots)
    return tuple(spans)


LAYOUT = _layout()
"""Each registered extension's ``(first, end)`` slots in the packed parameters."""

SLOTS = BASE_SLOTS + tuple(s for ext in REGISTRY for s in ext.slots)
"""Every slot of the packed parameters, by name, in order."""
N_PARAMS = len(SLOTS)

if len(set(SLOTS)) != len(SLOTS):
    _twice = sorted({s for s in SLOTS if SLOTS.count(s) > 1})
    raise ImportError(f"campaign.model.extensions: slot names used twice: {_twice}")


class P:
    """Indices of the packed parameter array, by name (``p[P.KP]``, ``p[P.BACKLASH]``)."""


for _i, _n in enumerate(SLOTS):
    setattr(P, _n, _i)

# PSS band layout in the band array: per band [A_W, K, R1, A1, R2, A2]
BAND_WIDTH = 6

OUT = ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec", "Sim_pmec", "Sim_pelec",
       "head", "flow", "pss_dv", "pmec")
N_OUT = len(OUT)

TEMPLATE = '''
@njit(cache=True)
def run_kernel(p, states, bands, curves, dpar, samples, n_steps, n_sub, out, info):
    """Integrate the unit over ``n_steps`` steps, writing every ``n_sub``-th state to ``out``.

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
    at = p[I_AT]
    qnl = p[I_QNL]
    g0 = p[I_G0]
    q0 = p[I_Q0]
    h0 = p[I_H0]
    p0 = p[I_P0]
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
    # each extension's parameters and states
#@slices
    # the conduit that replaces the rigid column, if any
    conduit = -1
#@conduit_choice

    # ---- states, from the steady state
    gate = g0
    gate_h = g0  # gate seen by the water
    valve = 0.0
    integ = g0  # the PID's integral holds the steady-state output
    xd = 0.0  # derivative filter state (error)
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
                pm = francis_power_pu(head, ppoly_eval(pq_breaks, pq_coefs, q_t), omega_t, ab22)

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


def _fn(i: int, role: str) -> str:
    return f"x{i}_{role}"


def source() -> str:
    """The generated module's source: the template with every extension's calls."""
    lines = [
        "# Generated by campaign.simulator.kernel from campaign.model.extensions: do not edit.",
        "import numpy as np",
        "from numba import njit",
        "",
        "from campaign.model.blocks import dead_band, lag_step, rate_limit, saturation",
        "from campaign.model.hydraulics import rigid_column_dq_dt",
        "from campaign.model.turbine import (francis_head_pu, francis_power_pu, ieee_power_pu,",
        "                                    ppoly_eval)",
        "from campaign.simulator.disturbances import disturbance_pu",
    ]
    for i, ext in enumerate(REGISTRY):
        module = inspect.getmodule(next(iter(ext.functions.values()))).__name__
        for role, fn in ext.functions.items():
            lines.append(f"from {module} import {fn.__name__} as {_fn(i, role)}")
    lines.append("")
    lines.append(f"MIN_GATE_FLOW_PU = {MIN_GATE_FLOW_PU!r}")
    lines.append(f"BAND_WIDTH = {BAND_WIDTH}")
    for i, name in enumerate(BASE_SLOTS):
        lines.append(f"I_{name} = {i}")
    at = {p: [i for i, e in enumerate(REGISTRY) if e.point == p] for p in POINTS}

    def block(marker: str, indent: str) -> list[str]:
        point, _, var = marker.partition(" ")
        out = []
        if point == "slices":
            for i, (a, b) in enumerate(LAYOUT):
                out.append(f"{indent}ep{i} = p[{a}:{b}]")
                out.append(f"{indent}es{i} = xs[xoff[{i}]:xoff[{i + 1}]]")
        elif point == "conduit_choice":
            for i in reversed(at["conduit"]):
                out.append(f"{indent}if {_fn(i, 'active')}(ep{i}):")
                out.append(f"{indent}    conduit = {i}")
        elif point == "conduit_output":
            word = "if"
            for i in at["conduit"]:
                out.append(f"{indent}{word} conduit == {i}:")
                out.append(f"{indent}    head, q_t = {_fn(i, 'output')}(ep{i}, es{i}, qg_eff)")
                word = "elif"
            out.append(f"{indent}else:" if at["conduit"] else f"{indent}if True:")
        elif point == "conduit_advance":
            for i in at["conduit"]:
                out.append(f"{indent}elif conduit == {i}:")
                out.append(f"{indent}    q_in = {_fn(i, 'advance')}(ep{i}, es{i}, dt, h_in, qg_eff)")
        elif point == "head_advance":
            for i in at["head"]:
                out.append(f"{indent}{_fn(i, 'advance')}(ep{i}, es{i}, dt, q_in, q_t)")
        else:
            for i in at[point]:
                out.append(f"{indent}{var} = {_fn(i, 'step')}(ep{i}, es{i}, dt, {var})")
        return out

    indents = {"conduit_output": 12, "conduit_advance": 8, "head_advance": 8, "slices": 4,
               "conduit_choice": 4}
    body = []
    template = TEMPLATE.splitlines()
    for n, line in enumerate(template):
        if line.startswith("#@"):
            marker = line[2:]
            point = marker.split(" ")[0]
            width = indents.get(point)
            if width is None:  # as deep as the line before
                prev = template[n - 1]
                width = len(prev) - len(prev.lstrip())
            body.extend(block(marker, " " * width))
        else:
            body.append(line)
    return "\n".join(lines) + "\n\n" + "\n".join(body) + "\n"


def _sources_hash(text: str) -> str:
    """A hash of the generated source and of every module it compiles."""
    h = hashlib.sha256(text.encode())
    modules = {"campaign.model.blocks", "campaign.model.hydraulics", "campaign.model.turbine",
               "campaign.simulator.disturbances"}
    modules |= {inspect.getmodule(f).__name__ for e in REGISTRY for f in e.functions.values()}
    for name in sorted(modules):
        h.update(Path(sys.modules[name].__file__).read_bytes())
    return h.hexdigest()[:16]


def _folder() -> Path:
    base = os.environ.get("NUMBA_CACHE_DIR") or tempfile.gettempdir()
    return Path(base) / "campaign-loops"


def _write(text: str, name: str) -> Path:
    for folder in (_folder(), Path(tempfile.gettempdir()) / f"campaign-loops-{os.getuid()}"
                   if hasattr(os, "getuid") else Path(tempfile.gettempdir()) / "campaign-loops"):
        path = folder / f"{name}.py"
        try:
            if path.is_file() and path.read_text() == text:
                return path
            folder.mkdir(parents=True, exist_ok=True)
            tmp = folder / f".{name}.{os.getpid()}.tmp"
            tmp.write_text(text)
            os.replace(tmp, path)
            return path
        except OSError:
            continue
    raise OSError(f"campaign.simulator: cannot write the compiled loop's source into "
                  f"{_folder()} or the temporary folder")


def _register():
    from numba.extending import register_jitable

    from ..model.jit import MARKED

    for fn in MARKED:
        if not getattr(fn, "_campaign_registered", False):
            register_jitable(fn)
            fn._campaign_registered = True


def _load():
    import campaign.model.blocks  # noqa: F401  (every marked function is defined)
    import campaign.model.hydraulics  # noqa: F401
    import campaign.model.turbine  # noqa: F401

    _register()
    text = source()
    name = f"campaign_loop_{_sources_hash(text)}"
    if name in sys.modules:
        return sys.modules[name]
    path = _write(text, name)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


run_kernel = _load().run_kernel
