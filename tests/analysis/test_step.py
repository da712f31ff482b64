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
