"""The example plan's anticipated results are the numbers the methodology anticipates, derived
from the plan's own values (each derivation is in a comment of ``plans/example.yaml``).

Each number is recomputed here from the plan's gains, droop, servomotor, turbine and machine
data, and the YAML's expected value must agree with it to a small share of its tolerance:
change a gain in the plan and forget an anticipated result, and this fails.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from campaign.analysis import step as st
from campaign.model.generator import swing_constants
from campaign.model.hydraulics import head_loss_coefficient_pu
from campaign.model.linear import generator_tf, open_loop_tfs, turbine_tf
from campaign.model.steady_state import initial_conditions, state_at_power
from campaign.model.turbine import characteristics_from_plan
from campaign.plan import load_plan

from .cases import EXAMPLE

SHARE = 0.2
"""The YAML's expected value must be within this share of its tolerance of the derivation."""


@pytest.fixture(scope="module")
def plan():
    return load_plan(EXAMPLE)


def expected(plan, number: int, metric: str, signal_name: str | None = None,
             frequency_hz: float | None = None):
    """The anticipated result of test ``number`` on ``metric`` (and signal, frequency)."""
    found = [e for e in plan.test(number).anticipated if e.metric == metric
             and (signal_name is None or e.signal == signal_name)
             and (frequency_hz is None or e.frequency_hz == frequency_hz)]
    assert len(found) == 1, f"test #{number}: {metric} {signal_name} {frequency_hz}: {found}"
    return found[0]


def check(e, value: float):
    """The expectation's number agrees with the derivation."""
    if e.expected is not None:
        assert abs(e.expected - value) <= SHARE * e.tolerance, (e.expected, value, e.tolerance)
    else:  # a bound: the derivation itself
        bound = e.max if e.max is not None else e.min
        assert bound == pytest.approx(value, rel=0.05, abs=1e-4), (bound, value)


# ----------------------------------------------------------------- the governor alone


def pid_against_error(plan, frequency_hz: float, gate: bool = False) -> complex:
    """PID output (or gate) over the frequency error at ``frequency_hz`` in open loop with
    gate feedback: C F / (1 + R C S), times S for the gate.

    C = Kp + Ki/s + Kd s/(1 + Td s), F = 1/(1 + Tf s) the frequency transducer,
    S = Kv/(s (1 + Tv s) + Kv) the servomotor's position loop, R the permanent droop.
    """
    g, sv = plan.governor, plan.servo
    s = 2j * math.pi * frequency_hz
    c = g.kp + g.ki_per_s / s + g.kd_s * s / (1 + g.derivative_filter_s * s)
    f = 1 / (1 + g.frequency_transducer_s * s)
    servo = sv.valve_gain_per_s / (s * (1 + sv.valve_time_constant_s * s) + sv.valve_gain_per_s)
    h = c * f / (1 + g.permanent_droop_pu * c * servo)
    return h * servo if gate else h


@pytest.mark.parametrize("number, metric_gain, metric_phase",
                         [(2, "sweep_gain", "sweep_phase_deg"), (3, "sinus_gain", "sinus_phase_deg")])
@pytest.mark.parametrize("signal_name", ["pid_out", "gate"])
def test_pid_and_gate_gain_and_phase_at_0_05_hz(plan, number, metric_gain, metric_phase,
                                                signal_name):
    h = pid_against_error(plan, 0.05, gate=signal_name == "gate")
    at = 0.05 if number == 2 else None
    check(expected(plan, number, metric_gain, signal_name, at), abs(h))
    check(expected(plan, number, metric_phase, signal_name, at), math.degrees(np.angle(h)))


def test_the_pid_jump_is_kp_and_the_filtered_derivative_times_the_step(plan):
    # the PID's step response through the frequency transducer, its largest value within the
    # jump's 0.1 s window: Kp + Kd/Td at once, less what the transducer smooths
    g = plan.governor
    amplitude = abs(plan.test(1).disturbance.amplitude_pu)
    td, tf = g.derivative_filter_s, g.frequency_transducer_s
    num = np.polyadd(np.polyadd(g.kp * np.array([td, 1, 0]), g.ki_per_s * np.array([td, 1])),
                     [g.kd_s, 0, 0])
    den = np.polymul([td, 1, 0], [tf, 1])
    t = np.linspace(0, 0.1, 2001)
    _, y = signal.step((num, den), T=t)
    check(expected(plan, 1, "immediate_jump", "pid_out"), amplitude * float(y.max()))
    assert amplitude * (g.kp + g.kd_s / td) > amplitude * float(y.max())  # the filter's share


# ----------------------------------------------------------------- the droop's final values


@pytest.mark.parametrize("number", [1, 7, 8, 9])
def test_power_feedback_steps_change_the_power_by_the_step_over_the_droop(plan, number):
    step = plan.test(number).disturbance.amplitude_pu
    check(expected(plan, number, "steady_state_change", "TU_pelec"),
          -step / plan.governor.permanent_droop_pu)


@pytest.mark.parametrize("number", [10, 11])
def test_gate_feedback_ramps_move_the_gate_by_the_ramp_over_the_droop(plan, number):
    d = plan.test(number).disturbance
    check(expected(plan, number, "steady_state_change", "gate"),
          -d.rate_pu_per_s * d.ramp_duration_s / plan.governor.permanent_droop_pu)


def closed_loop_final(plan, number: int) -> tuple[float, float]:
    """(frequency deviation, electric power change) in steady state after a load step with
    gate feedback, on the model's steady-state characteristics at the test's gross head.

    The turbine's power meets the load, less the load's damping: P(G0 + dG) - P0 = L + D df,
    and the droop with gate feedback sets df = -R dG; solved by fixed point.
    """
    u = plan.unit
    test = plan.test(number)
    ch = characteristics_from_plan(u)
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    hg = (test.operating_point.gross_head_m or u.gross_head_m) / u.rated_net_head_m
    _, s0 = initial_conditions(plan, test, ch)
    r, d, load = (plan.governor.permanent_droop_pu, plan.island.load_damping_pu,
                  test.disturbance.amplitude_pu)
    df = 0.0
    for _ in range(50):
        s1 = state_at_power(ch, s0.power_pu + load + d * df, hg, phi,
                            head_exponent=u.power_head_exponent)
        df = -r * (s1.stroke_pu - s0.stroke_pu)
    return df, load + d * df


@pytest.mark.parametrize("number", [4, 5, 6, 14, 15, 16])
def test_closed_loop_final_frequency_is_the_droop_times_the_gate_change(plan, number):
    df, dp = closed_loop_final(plan, number)
    check(expected(plan, number, "final_value", "freq_dev"), df)
    check(expected(plan, number, "droop_pu"), plan.governor.permanent_droop_pu)
    if number in (4, 5, 6):
        check(expected(plan, number, "steady_state_change", "TU_pelec"), dp)
        check(expected(plan, number, "peak_deviation", "freq_dev"), df)  # dips at least so far


def test_the_pss_output_moves_by_at_least_its_gain_times_the_frequency_deviation(plan):
    df, _ = closed_loop_final(plan, 5)
    gain = sum(b.gain_pu for b in plan.pss.bands)
    check(expected(plan, 5, "min_value", "pss_dv"), -gain * abs(df))


# ----------------------------------------------------------------- the unit's dynamics


def test_the_sweep_resonance_is_the_swing_natural_frequency(plan):
    sw = swing_constants(plan.unit, plan.grid)
    fn = math.sqrt(sw.synchronizing_pu_per_rad * sw.w0_rad_s / sw.two_h_s) / (2 * math.pi)
    check(expected(plan, 2, "resonance_hz", "TU_pelec"), fn)


def _linear_step(tf, amplitude, duration_s=20.0, fs=100.0):
    t = np.arange(0, duration_s, 1 / fs)
    _, y = signal.step(tf, T=t)
    return t, amplitude * y


def test_test_1_gate_speed_and_water_hammer_from_the_linearised_unit(plan):
    test = plan.test(1)
    tfs = open_loop_tfs(plan, test)
    a = test.disturbance.amplitude_pu
    t, gate = _linear_step(tfs["gate"], a)
    _, pe = _linear_step(tfs["TU_pelec"], a)
    pad = np.zeros(100)  # a second before the step, as a record has it
    tt = np.concatenate([t[:100] - 1.0, t])
    rate = st.max_rate_per_s(tt, np.concatenate([pad, gate]), 0.0)
    check(expected(plan, 1, "rate_of_change", "gate"), rate)
    check(expected(plan, 1, "water_hammer_depth", "TU_pelec"), float(pe[t < 3].min()))
    # Test 3's power lags the frequency error as the linearised unit does at 0.05 Hz
    w = 2 * math.pi * 0.05
    _, h = signal.freqresp(open_loop_tfs(plan, plan.test(3))["TU_pelec"], [w])
    phase = math.degrees(np.angle(-h[0]))  # against the error, -freq_dev
    check(expected(plan, 3, "sinus_phase_deg", "TU_pelec"), phase)


def test_test_12_water_hammer_of_the_gate_ramp_on_the_linearised_turbine(plan):
    test = plan.test(12)
    u = plan.unit
    ch = characteristics_from_plan(u)
    _, s0 = initial_conditions(plan, test, ch)
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    tf = turbine_tf(u.tw_s, phi, float(ch.flow_of_stroke.derivative(s0.stroke_pu)), s0.flow_pu,
                    s0.head_pu, float(ch.power_of_flow(s0.flow_pu)),
                    float(ch.power_of_flow.derivative(s0.flow_pu)), u.power_head_exponent)
    # the electric power: the generator swinging on the grid, and the bench's power filter
    sw = swing_constants(u, plan.grid)
    gen = generator_tf(sw.two_h_s, sw.synchronizing_pu_per_rad, sw.damping_pu, sw.w0_rad_s)
    num = np.polymul(np.polymul(tf[0], gen[0]), [1.0])
    den = np.polymul(np.polymul(tf[1], gen[1]), [plan.bench.pelec_filter_s, 1.0])
    d = test.disturbance
    t = np.arange(0, 20, 0.01)
    ramp = d.rate_pu_per_s * np.clip(t, 0, d.ramp_duration_s)
    _, p, _ = signal.lsim((num, den), ramp, t)
    check(expected(plan, 12, "water_hammer_depth", "TU_pelec"), float(p.min()))


def test_every_anticipated_result_of_the_example_is_checkable(plan):
    # no free text left for the report to list as "not judged"
    free = [(t.number, e.text) for t in plan.tests for e in t.anticipated if e.metric is None]
    assert free == []
