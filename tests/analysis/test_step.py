import numpy as np
from numpy.testing import assert_allclose

from campaign.analysis import step as st


def fopdt(t, start, gain, tau, dead):
    """Known first-order-plus-dead-time step response."""
    x = np.clip(t - start - dead, 0, None)
    return gain * (1 - np.exp(-x / tau))


def test_step_figures_on_a_first_order_plus_dead_time_response():
    fs = 100.0
    t = np.arange(0, 60, 1 / fs)
    y = 0.8 + fopdt(t, 10.0, 0.1, 2.0, 0.3)
    y = y + np.random.default_rng(2).normal(0, 2e-4, t.size)
    f = st.step_figures(t, y, 10.0)
    assert_allclose(f.change, 0.1, atol=1e-3)
    # first movement beyond 5 sigma (1e-3 pu, i.e. 1 % of the step): t = -tau ln(0.99)
    assert abs(f.dead_time_s - (0.3 + 2.0 * -np.log(1 - 0.02))) < 0.06
    assert_allclose(f.rise_time_s, 2.0 * np.log(9.0), atol=0.05)  # 10-90 %
    assert f.overshoot_pct < 0.5
    # into the 5 % band for good; noise near the band edge delays it by a few samples
    assert_allclose(f.settling_time_s, 0.3 + 2.0 * np.log(20.0), atol=0.2)


def test_dead_time_on_clean_signal():
    t = np.arange(0, 20, 0.01)
    y = fopdt(t, 5.0, -0.05, 0.5, 0.24)
    assert abs(st.dead_time_s(t, y, 5.0) - 0.24) < 0.03


def test_water_hammer_on_the_ideal_turbine():
    # gate step +0.05 at t=5: ideal turbine power = (1 - Tw s)/(1 + 0.5 Tw s)
    from scipy import signal

    tw = 1.5
    t = np.arange(0, 30, 0.01)
    g = 0.7 + 0.05 * (t >= 5)
    _, p, _ = signal.lsim(([-tw, 1], [0.5 * tw, 1]), g - 0.7, t)
    wh = st.water_hammer(t, 0.8 + p, g, 5.0)
    assert_allclose(wh.depth_pu, -0.1, rtol=0.02)  # initial jump -2 x the gate step
    assert wh.time_to_extreme_s < 0.05
    # crosses back at t: 1 - 3 exp(-t/(0.5 Tw)) = 0 -> t = 0.5 Tw ln 3
    assert_allclose(wh.duration_s, 0.5 * tw * np.log(3), atol=0.03)


def test_immediate_jump_and_rates():
    t = np.arange(0, 20, 0.01)
    y = 0.7 + (t >= 5) * (0.01 + 0.002 * (t - 5))
    assert_allclose(st.immediate_jump(t, y, 5.0), 0.0102, atol=1e-4)
    assert_allclose(st.rate_of_change_per_s(t, y, 6, 10), 0.002, rtol=1e-6)
    assert_allclose(st.max_rate_per_s(t, y, 5.0), 0.01 / 0.2 + 0.002, rtol=0.05)


def test_droop_check():
    d = st.droop_check(-0.005, 0.1, 0.05)
    assert_allclose(d.measured_droop_pu, 0.05)
    assert abs(d.error_pu) < 1e-12


def dip_and_recover(t, start, depth, final, tau=1.5):
    """A load step's island frequency: a dip of about ``depth`` that recovers to ``final``."""
    x = np.clip(t - start, 0, None)
    return final * (1 - np.exp(-x / (4 * tau))) + (depth - final) * (x / tau) * np.exp(1 - x / tau)


def test_a_dip_that_recovers_is_an_excursion_with_its_nadir_and_no_overshoot():
    # the frequency of a +5 % load step: down to about -0.02 pu, back to -0.003 pu (droop)
    t = np.arange(0, 120, 0.01)
    f = dip_and_recover(t, 5.0, -0.02, -0.003)
    fig = st.step_figures(t, f, 5.0)
    assert fig.response == "excursion"
    assert np.isnan(fig.overshoot_pct) and np.isnan(fig.rise_time_s)  # not "587 %"
    k = np.argmin(f)
    assert_allclose(fig.peak_deviation, f[k], rtol=1e-9)  # the nadir, signed
    assert_allclose(fig.peak_deviation_time_s, t[k] - 5.0, atol=0.011)
    assert fig.settled and fig.settling_time_s > fig.peak_deviation_time_s
    # a response going to a new level keeps its overshoot relative to the final change
    y = 0.8 + fopdt(t, 5.0, 0.05, 2.0, 0.2) + 0.004 * np.exp(-np.clip(t - 15, 0, None) / 3) * (t > 15)
    lv = st.step_figures(t, y, 5.0)
    assert lv.response == "level" and lv.overshoot_pct > 0 and np.isfinite(lv.rise_time_s)


def test_settling_near_the_end_of_the_record_is_not_settled():
    # a response that leaves its 5 % band again and is back in it 9 s before the record
    # ends (the bench's TU_pmec "settling at 289 s in a 300 s record"): not settled
    t = np.arange(0, 300, 0.01)
    y = 0.8 + fopdt(t, 10.0, 0.1, 2.0, 0.0) + 0.01 * ((t > 270) & (t < 291))
    fig = st.step_figures(t, y, 10.0)
    assert fig.settled is False and np.isnan(fig.settling_time_s)
    # back in the band 20 s before the end: settled, when it entered it for good
    y2 = 0.8 + fopdt(t, 10.0, 0.1, 2.0, 0.0) + 0.01 * ((t > 260) & (t < 280))
    fig2 = st.step_figures(t, y2, 10.0)
    assert fig2.settled
    assert_allclose(fig2.settling_time_s, 280.0 - 10.0, atol=0.02)
    # asked to stay 25 s in the band, the same record has not settled
    assert np.isnan(st.settling_time_s(t, y2, 0.9, 0.005, 10.0, hold_s=25.0))


def test_settling_on_noise_is_judged_on_the_averaged_trace():
    # noise of 1 % of the change: one sample in a hundred-odd beyond 3 sigma must not delay it
    rng = np.random.default_rng(4)
    t = np.arange(0, 300, 0.01)
    y = 0.8 + fopdt(t, 10.0, 0.1, 2.0, 0.2) + rng.normal(0, 1e-3, t.size)
    fig = st.step_figures(t, y, 10.0)
    assert fig.settled and fig.settling_time_s < 15.0  # 0.2 + 2 ln 20 = 6.2 s, not ~290 s


def test_the_closed_loop_water_hammer_is_found_in_noise():
    # a bench's TU_pelec after a load step: noise of 0.001 pu, the gate opening 0.04 pu, the
    # power dipping about 0.01 pu before rising: a noisy sample above the initial level just
    # after the step must not end the search (the depth was 0 and the verdict adequate)
    rng = np.random.default_rng(1)
    t = np.arange(0, 60, 0.01)
    start = 5.0
    x = np.clip(t - start, 0, None)
    gate = 0.685 + 0.04 * (1 - np.exp(-x / 3.0))
    clean = 0.854 + 0.047 * (1 - np.exp(-x / 3.0)) - 0.02 * (x / 0.5) * np.exp(1 - x / 0.5)
    truth = st.water_hammer(t, clean, gate, start)
    assert -0.015 < truth.depth_pu < -0.008
    power = clean + rng.normal(0, 1e-3, t.size)
    power[int(start * 100) + 3] = 0.854 + 0.004  # one noisy sample above 3 sigma
    wh = st.water_hammer(t, power, gate + rng.normal(0, 2e-4, t.size), start)
    assert_allclose(wh.depth_pu, truth.depth_pu, atol=1.5e-3)
    assert_allclose(wh.time_to_extreme_s, truth.time_to_extreme_s, atol=0.15)
    assert_allclose(wh.duration_s, truth.duration_s, atol=0.3)


def test_a_pid_jump_within_the_resolution_is_none():
    # a gate-control ramp: the PID output only drifts (-1.5e-3 pu/s) within the jump's window
    t = np.arange(0, 30, 0.01)
    y = 0.715 - 1.5e-3 * np.clip(t - 10.0, 0, None)
    assert st.immediate_jump(t, y, 10.0) == 0.0  # not -1.5e-4 pu "jump"
    y2 = y + 0.01 * (t >= 10.0)
    assert_allclose(st.immediate_jump(t, y2, 10.0), 0.01, atol=2e-4)


def test_delays_are_never_negative_and_the_power_delay_is_at_half_change():
    t = np.arange(0, 60, 0.01)
    gate = 0.7 + 0.01 * np.clip(t - 10.0, 0, 5.0)  # ramp 0.01 pu/s for 5 s: half at 2.5 s
    power = 0.8 + 0.01 * np.clip(t - 11.2, 0, 5.0)  # the same, 1.2 s later
    assert_allclose(st.delay_after_s(t, gate, power, 10.0), 1.2, atol=0.011)
    assert np.isnan(st.delay_after_s(t, power, gate, 10.0))  # the follower got there first
