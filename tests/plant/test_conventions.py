"""The independent plant's conventions (:mod:`tests.plant.conventions`) and its recorder's
(:mod:`tests.plant.recorder`): each holds the steady state, each changes the response by a
small amount in the way it should, the recorder's filters, sampling and latency have their
known answers, and the fleet's draws are reproducible."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from .conventions import draw_conventions
from .fleet import EFFECTS, FAMILIES, draw_plant
from .params import PlantParams
from .recorder import Channel, Recorder, acquire, coloured, delay_samples, lag, sample
from .unit import simulate

NAMEPLATE = PlantParams()

ONE_AT_A_TIME = {
    "frequency_transducer_order": 2, "stroke_transducer_s": 0.03, "pid_cycle_s": 0.02,
    "derivative_input": "raw", "anti_windup": "back_calculation", "valve_law": "smooth",
    "valve_order": 2, "eta_k": 0.95, "eta_xo": 0.72, "eta_kn": 0.3,
    "generator_model": "flux_decay", "integrator": "rk3",
}


def _step(p, **kw):
    return simulate(p, mode="frequency", drive=lambda tau: -0.005, duration_s=20.0,
                    start_s=1.0, power_mw=75.0, **kw)


@pytest.mark.parametrize("name", list(ONE_AT_A_TIME) + ["all drawn"])
def test_every_convention_holds_the_steady_state(name):
    if name == "all drawn":
        fields, _ = draw_conventions(np.random.default_rng(7))
        p = dataclasses.replace(NAMEPLATE, **fields)
    else:
        p = dataclasses.replace(NAMEPLATE, **{name: ONE_AT_A_TIME[name]})
    for mode in ("frequency", "gate", "island"):
        for fb in ("gate", "power"):
            run = simulate(p, mode=mode, drive=lambda tau: 0.0, duration_s=3.0, start_s=1.0,
                           power_mw=75.0, feedback=fb)
            for sig in ("gate", "pid_out", "TU_pelec", "head_m", "flow_m3s"):
                assert np.ptp(run.signals[sig]) < 1e-7 * max(1.0, abs(run.signals[sig][0])), \
                    (name, mode, fb, sig)


@pytest.mark.parametrize("name", list(ONE_AT_A_TIME))
def test_every_convention_changes_a_step_response_a_little(name):
    """A convention is a legitimate variant: the response moves, by less than 2 % of the
    stroke's change and 0.5 MW of the power's (about 9.5 MW)."""
    base = _step(NAMEPLATE)
    run = _step(dataclasses.replace(NAMEPLATE, **{name: ONE_AT_A_TIME[name]}))
    moved = {s: float(np.max(np.abs(run.signals[s] - base.signals[s])))
             for s in ("pid_out", "gate", "TU_pelec")}
    gate_change = float(np.ptp(base.signals["gate"]))
    if name == "anti_windup":  # no limit is reached: the anti-windup cannot show
        assert max(moved.values()) == 0.0
        return
    assert max(moved.values()) > 0, name
    assert moved["gate"] < 0.02 * gate_change + 0.002 and moved["TU_pelec"] < 0.5, (name, moved)


@pytest.mark.parametrize("kind", ["clamp", "back_calculation"])
def test_the_anti_windups_differ_once_the_output_saturates(kind):
    """A PID output held at a limit of 0.62: the integral winds up less, or not at all, and
    the output leaves the limit sooner when the frequency comes back."""
    p = dataclasses.replace(NAMEPLATE, output_max=0.62)

    def pulse(tau):
        return -0.02 if tau < 8.0 else 0.0

    kw = dict(mode="frequency", drive=pulse, duration_s=25.0, start_s=1.0, power_mw=75.0)
    base = simulate(p, **kw)
    run = simulate(dataclasses.replace(p, anti_windup=kind), **kw)
    assert np.max(base.signals["pid_out"]) == pytest.approx(0.62)
    assert np.max(np.abs(run.signals["gate"] - base.signals["gate"])) > 1e-3


def test_the_integrators_and_their_steps_agree():
    base = _step(NAMEPLATE)
    for integrator, dt in (("rk4", 0.005), ("rk3", 0.002), ("rk2", 0.001)):
        run = _step(dataclasses.replace(NAMEPLATE, integrator=integrator, dt_s=dt))
        assert np.max(np.abs(run.signals["TU_pelec"] - base.signals["TU_pelec"])) < 0.02, \
            integrator


def test_a_digital_pid_at_the_step_is_the_continuous_one():
    """At a cycle of one integration step the digital PID (backward Euler, its output held
    for one step) follows the continuous one closely."""
    base = _step(NAMEPLATE)
    run = _step(dataclasses.replace(NAMEPLATE, pid_cycle_s=NAMEPLATE.dt_s))
    assert np.max(np.abs(run.signals["gate"] - base.signals["gate"])) < 2e-4
    late = _step(dataclasses.replace(NAMEPLATE, pid_cycle_s=0.02))
    assert np.max(np.abs(late.signals["gate"] - base.signals["gate"])) > 2e-4


# ---------------------------------------------------------------------- recorder


def test_the_analogue_filter_is_exact_for_a_ramp():
    dt = 0.002
    t = np.arange(0.0, 1.0, dt)
    u = np.where(t > 0.1, t - 0.1, 0.0)
    tau = 0.04
    exact = np.where(t > 0.1, (t - 0.1) - tau * (1 - np.exp(-(t - 0.1) / tau)), 0.0)
    assert np.max(np.abs(lag(u, tau, dt) - exact)) < 1e-14


def test_sampling_holds_or_averages_and_latency_delays():
    y = np.arange(11.0)
    assert sample(y, 5, False).tolist() == [0.0, 5.0, 10.0]
    assert sample(y, 5, True).tolist() == [0.0, 3.0, 8.0]  # the mean of the 5 values up to it
    assert delay_samples(np.array([1.0, 2.0, 3.0, 4.0]), 2).tolist() == [1.0, 1.0, 1.0, 2.0]


def test_the_recorder_filters_only_analogue_channels():
    t = np.arange(0.0, 1.0, 0.002)
    step = np.where(t > 0.5, 1.0, 0.0)
    rec = Recorder(channels={"TU_pelec": Channel(1, 0.05, 1), "freq_dev": Channel(2, 0.05, 0)})
    out = acquire({"TU_pelec": step, "freq_dev": step}, 5, 0.002, rec)
    assert out["freq_dev"].tolist() == step[::5].tolist()  # the bench's own number
    assert out["TU_pelec"][-1] == pytest.approx(1.0 - np.exp(-0.5 / 0.05 + 0.01 / 0.05), rel=0.05)
    assert out["TU_pelec"][51] == 0.0  # one sample late, and filtered


def test_coloured_noise_has_unit_variance_and_its_correlation_time():
    x = coloured(np.random.default_rng(1), 200_000, 20.0)
    assert x.std() == pytest.approx(1.0, rel=0.05)
    rho = np.corrcoef(x[:-20], x[20:])[0, 1]
    assert rho == pytest.approx(np.exp(-1.0), abs=0.03)


# ---------------------------------------------------------------------- the fleet's draws


def test_the_draws_are_reproducible_and_span_the_axes():
    a, b = draw_plant(5, "control", 3), draw_plant(5, "control", 3)
    assert a.conventions == b.conventions and a.recorder == b.recorder
    assert draw_plant(5, "control", 4).conventions != a.conventions
    axes = set(a.conventions) | {"recorder filters", "latency", "sampling", "noise colour",
                                 "drift", "bits"}
    assert len(axes) >= 10
    # over many draws every discrete axis takes each of its values
    seen: dict = {}
    for i in range(60):
        fields, rec = draw_conventions(np.random.default_rng(i))
        for k in ("valve_law", "valve_order", "pid_cycle_s", "anti_windup", "head_law",
                  "generator_model", "integrator", "derivative_input"):
            seen.setdefault(k, set()).add(fields[k])
        seen.setdefault("averaging", set()).add(rec.averaging)
    assert {len(v) for v in seen.values()} >= {2} and len(seen["valve_law"]) == 3
    assert len(seen["pid_cycle_s"]) == 3 and len(seen["integrator"]) == 3


def test_every_effect_family_hides_what_it_says():
    for i, name in enumerate(EFFECTS):
        fp = draw_plant(2, "effect", i)
        assert list(fp.truth) == [name]
        for field, value in fp.effects.items():
            assert getattr(fp.plant, field) == value
        assert any(getattr(fp.conventional, f) != v for f, v in fp.effects.items()), name
    control = draw_plant(2, "control", 0)
    assert control.truth == {} and control.effects == {}
    assert FAMILIES == ("control", "effect", "pair")
