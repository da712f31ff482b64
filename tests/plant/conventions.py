"""The conventions of a real unit that its nameplate does not state, drawn at random.

Every real governor, turbine, bench and recorder differs from the plan's model in choices
that no nameplate, panel or datasheet states, and that an engineer could not know before the
tests. :func:`draw_conventions` draws one legitimate variant of the unit along these axes,
each over a plausible range (a uniform draw unless said):

===============================  =========================================================
axis                             draw
===============================  =========================================================
distributing valve               its speed saturation hard, smooth (tanh) or a knee; first
                                 or second order (damping 0.6-1.0); its time constant
                                 x 0.8-1.25 of the datasheet's
frequency transducer             first or second order, 0-50 ms (the panel says 20 ms;
                                 below 10 ms none)
stroke transducer                the droop's stroke feedback through 0-30 ms (below 10 ms
                                 none)
power transducer                 x 0.8-1.2 of the panel's time constant
PID                              continuous, or digital at a 10 or 20 ms cycle (its output
                                 held); the derivative on the filtered or the raw
                                 frequency; conditional, clamping or back-calculation
                                 anti-windup
turbine                          the efficiency following the unit discharge (similarity)
                                 or the flow (the plan's law); the hill's curvature
                                 0.7-1.0, its best unit discharge 0.66-0.74, its speed
                                 curvature 0.2-0.8; a12 -0.1-0.1
generator                        classical (constant E) or with flux decay (T'd0 3-8 s,
                                 Xd - X'd 0.5-1.5 pu); damping x 0.7-1.4; H x 0.97-1.03;
                                 Xq x 0.95-1.05; grid reactance 0.22-0.30 pu (0.25 in the
                                 plan)
bench                            TU_pmec's estimator 0.10-0.25 s (0.15 in the plan); its
                                 estimate of Ra 0-2 x the true one
waterway                         Tw x 0.96-1.04 of the drawings'; head loss x 0.9-1.1
servo rates                      x 0.9-1.1 of the datasheet's
integrator                       RK4 at 2 or 5 ms, Kutta's RK3 at 2 ms, Heun's RK2 at 1 ms
each recorded channel            an analogue filter of order 0, 1 or 2 and 0-50 ms; a
                                 latency of 0, 1 or 2 samples (probabilities 0.6, 0.25,
                                 0.15); the recorder samples and holds or averages over the
                                 interval; 12-14 bits for the powers, 14-16 for the others
noise                            0-70 % of its variance coloured (correlation time
                                 0.05-1 s); each channel's zero drifting by up to 0.05 % of
                                 its range over the record
===============================  =========================================================

The derivative's structure (on the error or on the frequency) is not among them: it is a
hypothesis of the library (``pid_structure``), drawn as an effect.
"""

from __future__ import annotations

import numpy as np

from .params import PlantParams
from .recorder import Channel, Recorder

INTEGRATORS = (("rk4", 0.002), ("rk4", 0.005), ("rk3", 0.002), ("rk2", 0.001))
RECORDED = ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec", "Sim_pmec", "Sim_pelec",
            "pss_dv", "head")


def _pick(rng: np.random.Generator, options, p=None):
    return options[int(rng.choice(len(options), p=p))]


def draw_conventions(rng: np.random.Generator, nameplate: PlantParams | None = None
                     ) -> tuple[dict, Recorder]:
    """One unit's conventions: the :class:`PlantParams` fields that differ from the
    ``nameplate`` (a dict), and its recorder's (see the module)."""
    n = nameplate or PlantParams()
    u = rng.uniform

    def small_lag(high: float) -> float:
        """A lag of 0 to ``high`` seconds, none below 10 ms (which no step here integrates)."""
        x = u(0.0, high)
        return x if x >= 0.01 else 0.0

    integrator, dt = _pick(rng, INTEGRATORS)
    fields = {
        "valve_law": _pick(rng, ("hard", "smooth", "knee")),
        "valve_order": _pick(rng, (1, 2)),
        "valve_damping": u(0.6, 1.0),
        "valve_time_constant_s": n.valve_time_constant_s * u(0.8, 1.25),
        "frequency_transducer_order": _pick(rng, (1, 2)),
        "frequency_transducer_s": small_lag(0.05),
        "stroke_transducer_s": small_lag(0.03),
        "power_transducer_s": n.power_transducer_s * u(0.8, 1.2),
        "pid_cycle_s": _pick(rng, (0.0, 0.01, 0.02)),
        "derivative_input": _pick(rng, ("filtered", "raw")),
        "anti_windup": _pick(rng, ("conditional", "clamp", "back_calculation")),
        "head_law": _pick(rng, ("similarity", "flow")),
        "eta_k": u(0.7, 1.0),
        "eta_xo": u(0.66, 0.74),
        "eta_kn": u(0.2, 0.8),
        "a12": u(-0.1, 0.1),
        "generator_model": _pick(rng, ("classical", "flux_decay")),
        "flux_decay_s": u(3.0, 8.0),
        "flux_decay_gain_pu": u(0.5, 1.5),
        "damper_pu": n.damper_pu * u(0.7, 1.4),
        "inertia_s": n.inertia_s * u(0.97, 1.03),
        "xq_pu": n.xq_pu * u(0.95, 1.05),
        "grid_x_pu": u(0.22, 0.30),
        "pmec_estimator_s": u(0.10, 0.25),
        "bench_ra_pu": n.ra_pu * u(0.0, 2.0),
        "water_inertia_factor": u(0.96, 1.04),
        "head_loss_m": n.head_loss_m * u(0.9, 1.1),
        "opening_rate_factor": u(0.9, 1.1),
        "closing_rate_factor": u(0.9, 1.1),
        "integrator": integrator,
        "dt_s": dt,
    }
    channels = {}
    for name in RECORDED:
        order = _pick(rng, (0, 1, 2))
        channels[name] = Channel(order=order, filter_s=u(0.0, 0.05) if order else 0.0,
                                 latency_samples=_pick(rng, (0, 1, 2), p=(0.6, 0.25, 0.15)))
    recorder = Recorder(
        channels=channels,
        averaging=bool(rng.random() < 0.5),
        noise_colour_s=u(0.05, 1.0),
        coloured_share=u(0.0, 0.7),
        drift_frac={name: u(-5e-4, 5e-4) for name in ("pid_out", "gate", "TU_pelec",
                                                      "TU_pmec", "head")},
        bits={"TU_pelec": _pick(rng, (12, 13, 14)), "TU_pmec": _pick(rng, (12, 13, 14)),
              "gate": _pick(rng, (14, 15, 16)), "pid_out": _pick(rng, (14, 15, 16)),
              "head": _pick(rng, (14, 15, 16))},
    )
    return fields, recorder
