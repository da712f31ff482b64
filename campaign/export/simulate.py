"""A standard model on the campaign's test bench: one test, replayed as the validation does.

:func:`simulate_standard` runs a standard model (:mod:`.models`) through a bench test under
the test's recorded conditions (:func:`campaign.validation.replay.replay_test`: the measured
initial power, the recorded injected frequency or the nominal load step), with the plan's
generator, grid, bench and island (:mod:`.kernel`). It returns a
:class:`~campaign.trace.Trace` with the bench's signal names, per unit on the campaign's
bases.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import CampaignError
from ..plan.schema import Plan, Test
from ..simulator.core import _disturbance, build_setup
from ..simulator.kernel import P
from ..trace import Trace
from ..validation.fit import at_step
from ..validation.replay import replay_test
from .kernel import BENCH, OUT, gate_to_power_pu, run_standard
from .models import HYGOV, StandardModel

FIT_STEP_S = 0.005
"""The integration step of the fit [s] (the final figures are computed at the plan's step):
the standard models' fastest lags (Tf, Ta, Tg of tens of ms) and the bench's 0.02 s power
filter are advanced exactly, the 1.3 Hz electromechanical swing at 150 steps a period."""


class ExportError(CampaignError):
    """A run cannot be exported as the standard model asked (bad model, format, limits)."""


@dataclass(frozen=True)
class BenchCase:
    """One test's bench, packed once for every evaluation of a fit."""

    number: int
    b: np.ndarray
    bands: np.ndarray
    dpar: np.ndarray
    samples: np.ndarray
    n_steps: int
    n_sub: int
    n_out: int
    rate_hz: float
    start_s: float
    power_pu: float  # the initial (measured) power [pu of the rated turbine power]


def bench_case(plan: Plan, test: Test, trace, step_s: float | None = None) -> BenchCase:
    """Pack a test's bench for :func:`run_case` (the replay's conditions; see module)."""
    replayed, signal, stroke = replay_test(plan, test, trace)
    if stroke or replayed.mode not in ("open_loop", "closed_loop"):
        raise ExportError(f"test #{test.number}: a gate-control test drives the stroke itself; "
                          "a standard model's fit uses frequency and load tests only")
    coarse = at_step(plan, step_s) if step_s else plan
    setup = build_setup(coarse, replayed)
    p = setup.p.copy()
    dpar, samples = _disturbance(coarse, replayed, signal, p)
    if int(p[P.MODE]) not in (0, 2):
        raise ExportError(f"test #{test.number}: a gate-control test drives the stroke itself; "
                          "a standard model's fit uses frequency and load tests only")
    b = np.array([p[getattr(P, name)] for name in BENCH], dtype=float)
    sim = coarse.simulation
    dt = sim.step_s
    n_sub = int(round(1.0 / (sim.sample_rate_hz * dt)))
    duration = float(trace.time_s[-1])
    n_out = int(math.floor(duration * sim.sample_rate_hz + 1e-9)) + 1
    return BenchCase(test.number, b, setup.bands, np.ascontiguousarray(dpar, dtype=float),
                     np.ascontiguousarray(samples, dtype=float), (n_out - 1) * n_sub, n_sub,
                     n_out, float(sim.sample_rate_hz), float(test.start_s),
                     float(setup.state.power_pu))


def inverse_gate_power(values: np.ndarray, power_pu: float) -> float:
    """The gate of WPIDHY's gate-power curve that gives ``power_pu`` [pu gate]."""
    lo, hi = -0.5, 1.5
    f_lo = gate_to_power_pu(lo, values) - power_pu
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        f_mid = gate_to_power_pu(mid, values) - power_pu
        if (f_mid > 0) == (f_lo > 0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def initial_states(model: StandardModel, values: np.ndarray, power_pu: float) -> np.ndarray:
    """The standard model's steady state at ``power_pu`` [pu turbine]: HYGOV's gate and flow
    ``g0 = q0 = P0/At + qNL`` (head 1); WPIDHY's gate on its curve and the water column's
    lag state (the power)."""
    if model is HYGOV:
        at, qnl = values[model.index("At")], values[model.index("qNL")]
        g0 = power_pu / at + qnl
        lo, hi = values[model.index("GMIN")], values[model.index("GMAX")]
        if not lo <= g0 <= hi:
            raise ExportError(f"HYGOV: the initial power {power_pu:.3f} pu needs a gate of "
                              f"{g0:.3f} pu, outside GMIN {lo:g} - GMAX {hi:g}: limits that "
                              "cannot be met")
        return np.array([g0, g0])
    g0 = inverse_gate_power(values, power_pu)
    lo, hi = values[model.index("GATMN")], values[model.index("GATMX")]
    if not lo <= g0 <= hi:
        raise ExportError(f"WPIDHY: the initial power {power_pu:.3f} pu needs a gate of "
                          f"{g0:.3f} pu, outside GATMN {lo:g} - GATMX {hi:g}: limits that "
                          "cannot be met")
    return np.array([g0, power_pu])


def run_case(model: StandardModel, values: np.ndarray, case: BenchCase) -> dict:
    """The standard model's signals (by bench name) on one packed test."""
    values = np.ascontiguousarray(values, dtype=float)
    init = initial_states(model, values, case.power_pu)
    out = np.empty((len(OUT), case.n_out))
    info = np.zeros(3)
    run_standard(model.code, values, init, case.b, case.bands, case.dpar, case.samples,
                 case.n_steps, case.n_sub, out, info)
    return {name: out[i] for i, name in enumerate(OUT)}


def simulate_standard(model: StandardModel, values, plan: Plan, test: Test, trace,
                      step_s: float | None = None) -> Trace:
    """A standard model through a bench test (see module); ``values`` in the model's order
    on the campaign's bases, ``step_s`` a coarser step than the plan's if given."""
    case = bench_case(plan, test, trace, step_s)
    signals = run_case(model, np.asarray(values, dtype=float), case)
    if "pid_out" not in model.compared:
        signals.pop("pid_out")
    if not np.all(np.isfinite(np.vstack(list(signals.values())))):
        raise ExportError(f"{model.name}: the simulation of test #{test.number} diverged "
                          "(unstable parameters)")
    return Trace(time_s=np.arange(case.n_out) / case.rate_hz, signals=signals,
                 start_s=test.start_s, test_number=test.number)


def governor_response(model: StandardModel, values, time_s, speed_dev_pu, power_pu: float,
                      step_s: float = 0.001) -> dict:
    """A standard model alone, driven by a speed deviation: its desired gate (HYGOV),
    gate and mechanical power [pu, campaign bases] on ``time_s``.

    The turbine's own speed term (Dturb, D) is not driven (the open loop's turbine sees no
    speed, as in the simulator). WPIDHY's droop sees the mechanical power (a machine whose
    electric power follows the turbine's). A pure function of its arguments: what a program that integrates the model alone
    (ANDES, a block diagram's transfer function) is compared with.
    """
    t = np.asarray(time_s, dtype=float)
    w = np.asarray(speed_dev_pu, dtype=float)
    rate = 1.0 / float(np.median(np.diff(t)))
    n_sub = max(1, int(round(1.0 / (rate * step_s))))
    dt = 1.0 / (rate * n_sub)
    dpar, samples = uniform_samples_of(t - t[0], w)
    b = dict.fromkeys(BENCH, 0.0)
    b.update(DT=dt, MODE=0.0, DKIND=7.0, H2=1e9, PE_MECH=1.0, W0=2 * math.pi * 60.0,
             A_PE=1.0, T_PM=1.0, A_PM=1.0, FMIN=-1.0, FMAX=1.0, P0=power_pu)
    values = np.ascontiguousarray(values, dtype=float)
    init = initial_states(model, values, power_pu)
    out = np.empty((len(OUT), t.size))
    run_standard(model.code, values, init, np.array([b[k] for k in BENCH]),
                 np.zeros(18), dpar, samples, (t.size - 1) * n_sub, n_sub, out,
                 np.zeros(3))
    sig = {name: out[i] for i, name in enumerate(OUT)}
    return {"time_s": t, "desired_gate_pu": sig["pid_out"], "gate_pu": sig["gate"],
            "pmec_pu": sig["pmec"]}


def uniform_samples_of(tau_s, values):
    """:func:`campaign.simulator.disturbances.uniform_samples` (kind 7's parameters)."""
    from ..simulator.disturbances import uniform_samples

    return uniform_samples(tau_s, values)
