from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.analysis import operating as op

TROLLHEIM = (Path(__file__).resolve().parents[2].parent / "shared" / "real-plant" / "trollheim"
             / "trollheim_1h.csv")


def ar1(rng, n, rho, std):
    """A stationary AR(1) sequence of lag-1 correlation ``rho`` and standard deviation ``std``."""
    e = rng.normal(0.0, std * np.sqrt(1 - rho**2), n)
    x = np.empty(n)
    x[0] = rng.normal(0.0, std)
    for i in range(1, n):
        x[i] = rho * x[i - 1] + e[i]
    return x


# ----------------------------------------------------------------- effective sample size


def test_effective_sample_size_of_white_and_ar1_noise():
    rng = np.random.default_rng(0)
    assert_allclose(op.effective_sample_size(rng.normal(size=20_000)), 20_000, rtol=0.03)
    # AR(1) at rho = 0.8: n (1 - 0.8) / (1 + 0.8) = n / 9
    assert_allclose(op.effective_sample_size(ar1(rng, 20_000, 0.8, 1.0)), 20_000 / 9, rtol=0.1)
    # alternating residuals are not worth more than n samples
    assert op.effective_sample_size(np.tile([1.0, -1.0], 50)) == 100


# ----------------------------------------------------------------- steady windows


def test_steady_windows_find_the_plateaus_of_two_signals():
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 801.0)
    flow = np.interp(t, [0, 300, 400, 800], [0.1, 0.1, 36.0, 36.0]) + rng.normal(0, 0.01, t.size)
    head = np.interp(t, [0, 600, 650, 800], [392.0, 392.0, 390.0, 390.0])
    head = head + rng.normal(0, 0.01, t.size)
    w = op.steady_windows(t, flow, head, tolerance=(0.1, 0.1), window_s=30.0)
    # the flow ramps at 0.36 m3/s per s, the head at 0.04 m/s: each leaves its 0.1 band
    # within 3 s of its ramp's start
    assert len(w) == 3
    expected = [(0, 300), (400, 600), (650, 800)]
    assert_allclose(np.array(w), expected, atol=3.0)
    assert all(isinstance(x, op.SteadyWindow) for x in w)
    # one tolerance serves every signal; a tighter one finds nothing steady in the noise
    assert len(op.steady_windows(t, flow, head, tolerance=0.1)) == 3
    assert op.steady_windows(t, flow, head, tolerance=0.01) == []


def test_steady_windows_skip_a_nan_and_need_a_whole_window():
    t = np.arange(0.0, 200.0)
    y = np.zeros(t.size)
    y[100] = np.nan
    w = op.steady_windows(t, y, tolerance=0.1, window_s=30.0)
    assert_allclose(np.array(w), [(0, 99), (101, 199)])
    assert op.steady_windows(t[:20], y[:20], tolerance=0.1, window_s=30.0) == []


def test_window_means_and_mask():
    t = np.arange(0.0, 100.0)
    y = t.copy()
    assert_allclose(op.window_means(t, y, [(0, 9), (50, 59)]), [4.5, 54.5])
    assert_allclose(op.window_means(t, y, [(0, 19)], split_s=10.0), [4.5, 14.5])
    m = op.window_mask(t, [(10, 12)])
    assert m.sum() == 3 and m[10] and m[12]


def test_steady_windows_reject_bad_input():
    t = np.arange(10.0)
    with pytest.raises(ValueError, match="got 1 tolerances for 2 signals"):
        op.steady_windows(t, t, t, tolerance=[0.1])
    with pytest.raises(ValueError, match="at least one signal"):
        op.steady_windows(t, tolerance=0.1)
    with pytest.raises(ValueError, match="window_s must be positive"):
        op.steady_windows(t, t, tolerance=0.1, window_s=0.0)
    with pytest.raises(ValueError, match="signal 1 has 9 samples but time_s has 10"):
        op.steady_windows(t, t[:-1], tolerance=0.1)
    with pytest.raises(ValueError, match="increase strictly"):
        op.steady_windows(t[::-1], t, tolerance=0.1)


# ----------------------------------------------------------------- head loss


H0_M, K = 392.9, 0.006


def test_head_loss_recovers_h0_and_k_within_their_uncertainty():
    rng = np.random.default_rng(3)
    q = np.linspace(0.0, 38.0, 10)
    noise = rng.normal(0, 0.1, q.size)
    f = op.head_loss_coefficient(q, H0_M - K * q**2 + noise)
    assert abs(f.static_head_m - H0_M) < 3 * f.static_head_std_m
    assert abs(f.loss_coefficient - K) < 3 * f.loss_coefficient_std
    assert f.loss_coefficient_std < 0.05 * K  # and the uncertainty is small enough to be useful
    assert f.n_points == 10 and "10 steady points" in f.basis
    assert_allclose(f.loss_at(36.4), f.loss_coefficient * 36.4**2)
    assert_allclose(f.head_at(0.0), f.static_head_m)
    assert_allclose(f.head_std_at(0.0), f.static_head_std_m)
    # least squares leaves less than the noise it was given, by about sqrt((n - 2)/n)
    rms_noise = np.sqrt(np.mean(noise**2))
    assert 0.7 * rms_noise < f.rms_residual_m <= rms_noise


def test_head_loss_uncertainty_covers_the_truth_as_a_one_sigma_should():
    z = []
    for seed in range(200):
        rng = np.random.default_rng(seed)
        q = np.linspace(0.0, 38.0, 12)
        f = op.head_loss_coefficient(q, H0_M - K * q**2 + rng.normal(0, 0.1, q.size))
        z.append([(f.static_head_m - H0_M) / f.static_head_std_m,
                  (f.loss_coefficient - K) / f.loss_coefficient_std])
    z = np.abs(np.array(z))
    assert np.all((z < 1).mean(axis=0) > 0.55) and np.all((z < 1).mean(axis=0) < 0.8)
    assert np.all((z < 3).mean(axis=0) > 0.96)


def test_head_loss_on_raw_correlated_samples_inflates_its_uncertainty():
    # an operating record's two steady stretches (standstill, full load), 1 Hz samples whose
    # head wanders slowly: as independent samples the fit's uncertainty would be ~6x too small
    z, n_eff = [], []
    for seed in range(60):
        rng = np.random.default_rng(seed)
        q = np.concatenate([0.1 + ar1(rng, 400, 0.9, 0.02), 36.4 + ar1(rng, 400, 0.95, 0.2)])
        h = H0_M - K * q**2 + ar1(rng, q.size, 0.95, 0.15)
        f = op.head_loss_coefficient(q, h)
        z.append((f.loss_coefficient - K) / f.loss_coefficient_std)
        n_eff.append(f.n_effective)
    z = np.abs(np.array(z))
    assert np.median(n_eff) < 800 / 20
    assert 0.5 < (z < 1).mean() < 0.85 and (z < 3).mean() > 0.95


def test_head_loss_rejects_too_few_or_equal_flows():
    with pytest.raises(ValueError, match="at least 3 finite points"):
        op.head_loss_coefficient([0.0, 30.0], [393.0, 387.0])
    with pytest.raises(ValueError, match="the flows do not spread"):
        op.head_loss_coefficient([30.0, 30.0, 30.0], [387.0, 387.1, 386.9])
    with pytest.raises(ValueError, match="flow_m3s has 3 points but head_m has 2"):
        op.head_loss_coefficient([0.0, 1.0, 2.0], [1.0, 2.0])


# ----------------------------------------------------------------- free oscillation

T_S, TAU_S = 87.0, 600.0
ZETA = (1 / TAU_S) / np.hypot(1 / TAU_S, 2 * np.pi / T_S)


def surge(seed, duration_s=900.0, noise=0.1, rho=0.0):
    """The net head after a stop: a decaying 87 s oscillation on a drifting mean, 1 Hz."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration_s + 1.0)
    e = ar1(rng, t.size, rho, noise) if rho else rng.normal(0, noise, t.size)
    y = 392.5 + 0.5 * t / 900 + 1.5 * np.exp(-t / TAU_S) * np.cos(2 * np.pi * t / T_S + 0.7)
    return t, y + e


def test_free_oscillation_recovers_the_period_and_the_damping():
    t, y = surge(4)
    o = op.free_oscillation(2000.0 + t, y)  # any time origin
    assert abs(o.period_s - T_S) < 3 * o.period_std_s and abs(o.period_s / T_S - 1) < 0.005
    assert abs(o.damping_ratio - ZETA) < 3 * o.damping_ratio_std
    assert abs(o.damping_ratio / ZETA - 1) < 0.1
    assert abs(o.decay_time_s / TAU_S - 1) < 0.1
    assert_allclose(o.amplitude, 1.5, rtol=0.03)
    assert_allclose(o.drift_per_s, 0.5 / 900, rtol=0.3)
    assert_allclose(o.rms_residual, 0.1, rtol=0.1)
    assert o.n_points == 901 and len(o.modes) == 1


def test_free_oscillation_uncertainty_holds_on_correlated_noise():
    # AR(1) noise at rho = 0.8: the Jacobian's uncertainty, not inflated, would be 3x small
    z = []
    for seed in range(30):
        o = op.free_oscillation(*surge(seed, rho=0.8))
        z.append([(o.period_s - T_S) / o.period_std_s,
                  (o.damping_ratio - ZETA) / o.damping_ratio_std])
    z = np.abs(np.array(z))
    assert np.all((z < 1).mean(axis=0) > 0.5) and np.all((z < 3).mean(axis=0) > 0.9)
    assert o.residual_lag1 > 0.6 and o.n_effective < 901 / 4


def test_free_oscillation_refuses_less_than_one_and_a_half_periods():
    t, y = surge(5, duration_s=0.8 * T_S)
    with pytest.raises(ValueError, match="fewer periods .* than the 1.5 needed"):
        op.free_oscillation(t, y)
    # told where to start, the fit finds the period, and still refuses it
    with pytest.raises(ValueError, match=r"holds 0\.[6-9]\d* periods of mode 1 .* fewer than the 1.5"):
        op.free_oscillation(t, y, period_guess_s=T_S)


def test_free_oscillation_refuses_noise_without_an_oscillation():
    rng = np.random.default_rng(6)
    t = np.arange(0.0, 901.0)
    with pytest.raises(ValueError, match="no oscillation stands above the noise"):
        op.free_oscillation(t, 392.0 + 0.001 * t + rng.normal(0, 0.1, t.size))


def test_free_oscillation_fits_two_modes():
    t, y = surge(7)
    y = y + 0.8 * np.exp(-t / 900) * np.cos(2 * np.pi * t / 190.0)
    o = op.free_oscillation(t, y, n_modes=2)
    periods = sorted(m.period_s for m in o.modes)
    assert_allclose(periods, [T_S, 190.0], rtol=0.02)
    assert o.period_s == o.modes[0].period_s


# ----------------------------------------------------------------- characteristic of a ramp


def test_characteristic_from_a_slow_ramp_gives_the_known_curves():
    from campaign.plan.schema.unit import TableCharacteristics

    rng = np.random.default_rng(8)
    g = np.linspace(0.05, 1.0, 600)  # a ramp over 10 minutes at 1 Hz

    def flow(x):
        return 1.2 * x - 0.25 * x**2

    def power(q):
        return (q - 0.08) / 0.87

    q = flow(g) + rng.normal(0, 0.004, g.size)
    p = power(flow(g)) + rng.normal(0, 0.006, g.size)
    c = op.characteristic_from_ramp(g, q, p, n_bins=12)
    assert c.stroke_pu.size == 12 and c.n_points == 600 and c.n_samples.sum() == 600
    # each bin's means lie on the curves at its mean stroke, within a few standard errors
    se = c.flow_spread_pu / np.sqrt(c.n_samples)
    assert np.all(np.abs(c.flow_pu - flow(c.stroke_pu)) < 4 * se + 2e-4)
    assert np.all(np.abs(c.power_pu - power(flow(c.stroke_pu))) < 4 * c.power_spread_pu
                  / np.sqrt(c.n_samples) + 2e-4)
    # the spread is the noise, not the curve's rise across a bin (0.08 pu of flow)
    assert_allclose(np.median(c.flow_spread_pu), 0.004, rtol=0.25)
    assert c.rising
    table = TableCharacteristics(**c.as_table(rated_flow_m3s=37.0, rated_power_mw=130.0))
    assert_allclose(table.flow_m3s, 37.0 * c.flow_pu)


def test_characteristic_from_ramp_scales_to_rated_head():
    g = np.linspace(0.1, 1.0, 300)
    h = 1.04 + 0.02 * np.sin(g * 20)  # the head moves during the ramp
    c = op.characteristic_from_ramp(g, g * np.sqrt(h), 0.9 * g * h**1.5, head_pu=h)
    assert_allclose(c.flow_pu, c.stroke_pu, atol=1e-12)
    assert_allclose(c.power_pu, 0.9 * c.stroke_pu, atol=1e-12)
    assert "rated head" in c.basis


def test_characteristic_from_ramp_rejects_no_ramp():
    with pytest.raises(ValueError, match="the stroke does not move"):
        op.characteristic_from_ramp(np.full(50, 0.5), np.ones(50), np.ones(50))
    with pytest.raises(ValueError, match="only 2 of 15 stroke bins"):
        op.characteristic_from_ramp([0.1] * 5 + [0.9] * 5, np.ones(10), np.ones(10))


# ----------------------------------------------------------------- droop on the grid


def grid_unit(seed, droop_pu=0.04, freq_std_pu=4e-4, setpoint_ramp_pu=0.0):
    """An hour at 1 Hz: an Ornstein-Uhlenbeck grid frequency (2 minutes' correlation) and a
    unit whose power follows -f/R through a 5 s first-order lag, with measurement noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 3601.0)
    f = ar1(rng, t.size, np.exp(-1 / 120.0), freq_std_pu)
    b = np.exp(-1 / 5.0)
    p = np.empty(t.size)
    p[0] = -f[0] / droop_pu
    for i in range(1, t.size):
        p[i] = b * p[i - 1] + (1 - b) * (-f[i - 1] / droop_pu)
    p = 0.9 + setpoint_ramp_pu * t / 3600 + p + rng.normal(0, 0.002, t.size)
    return t, f, p


def test_droop_from_the_ambient_frequency_is_recovered():
    t, f, p = grid_unit(9)
    d = op.droop_from_ambient(t, f, p, averaging_s=60.0)
    assert abs(d.droop_pu - 0.04) < 3 * d.droop_std_pu and abs(d.droop_pu / 0.04 - 1) < 0.03
    assert d.droop_std_pu < 0.002
    assert d.correlation < -0.95 and d.n_points == 60
    assert_allclose(d.slope, -1 / d.droop_pu)


def test_droop_where_the_frequency_barely_moves_is_flagged_by_its_correlation():
    t, f, p = grid_unit(10, freq_std_pu=2e-6)
    d = op.droop_from_ambient(t, f, p)
    assert abs(d.correlation) < 0.5
    assert d.droop_std_pu > 0.01  # a droop of 4 % cannot be told from nothing
    assert d.frequency_std_pu < 1e-5


def test_a_setpoint_ramp_biases_the_droop_unless_detrended():
    t, f, p = grid_unit(11, setpoint_ramp_pu=0.05)
    biased = op.droop_from_ambient(t, f, p)
    fixed = op.droop_from_ambient(t, f, p, detrend=True)
    assert abs(fixed.droop_pu - 0.04) < 3 * fixed.droop_std_pu
    assert abs(biased.droop_pu - 0.04) > abs(fixed.droop_pu - 0.04)
    assert "trend" in fixed.basis


def test_droop_rejects_a_short_record_or_a_still_frequency():
    t = np.arange(0.0, 200.0)
    with pytest.raises(ValueError, match="got 3 complete 60 s blocks"):
        op.droop_from_ambient(t, np.sin(t), np.cos(t))
    t = np.arange(0.0, 601.0)
    with pytest.raises(ValueError, match="the averaged frequency does not move"):
        op.droop_from_ambient(t, np.zeros(t.size), np.ones(t.size))


# ----------------------------------------------------------------- clipped sensors


def speed_sensor(seed):
    """A speed sensor clipped to 370-380 rpm: standstill, a start with an overspeed past
    380, 375 rpm on the grid, a stop; the converter adds 1e-4 rpm of noise after the clip."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 600.0)
    true = np.interp(t, [0, 100, 130, 140, 160, 400, 450, 600], [0, 0, 383, 383, 375, 375, 0, 0])
    true = true + rng.normal(0, 0.02, t.size)
    return np.clip(true, 370.0, 380.0) + rng.normal(0, 1e-4, t.size)


def test_clipped_stretches_find_standstill_and_overspeed():
    y = speed_sensor(12)
    s = op.clipped_stretches(y)
    # the true speed passes 370 rpm at t = 128.98 s and 400.67 s, is above 380 rpm from
    # t = 129.77 s to 147.5 s
    assert [(a, b) for a, b, _ in s] == [(0, 128), (130, 147), (401, 599)]
    assert_allclose([x.level for x in s], [370.0, 380.0, 370.0], atol=1e-3)
    m = op.clipped_mask(y)
    assert m.sum() == sum(b - a + 1 for a, b, _ in s)
    assert not m[200:400].any()  # on the grid the speed is measured


def test_a_flat_or_peaked_signal_is_not_clipped():
    rng = np.random.default_rng(13)
    t = np.arange(0.0, 900.0)
    # a noisy steady measurement: its extremes are single samples
    assert op.clipped_stretches(375.0 + rng.normal(0, 0.02, t.size)) == []
    # an oscillation peaks for one sample, and a held value inside the range is no limit
    y = np.sin(2 * np.pi * t / 87)
    y[300:400] = 0.3
    assert op.clipped_stretches(y) == []
    # a constant signal has no range to be clipped to
    assert op.clipped_stretches(np.full(100, 370.0)) == []
    # a closed gate sits flat at the signal's minimum, but not at the sensor's range
    gate = np.concatenate([np.zeros(100), np.linspace(0, 90, 100), np.full(100, 90.0)])
    gate = gate + rng.normal(0, 1e-3, gate.size)
    assert len(op.clipped_stretches(gate)) == 2  # the signal's own extremes alone cannot tell
    assert op.clipped_stretches(gate, low=-5.0, high=105.0) == []


def test_clipped_stretches_reject_bad_arguments():
    with pytest.raises(ValueError, match="min_samples must be at least 2"):
        op.clipped_stretches([1.0, 2.0], min_samples=1)
    with pytest.raises(ValueError, match="tolerance must be zero or positive"):
        op.clipped_stretches([1.0, 2.0], tolerance=-1.0)


# ----------------------------------------------------------------- a real plant's hour


@pytest.mark.skipif(not TROLLHEIM.exists(),
                    reason=f"the real-plant data folder is absent ({TROLLHEIM.parent})")
def test_trollheim_hour_surge_period_head_loss_and_clipped_speed():
    data = np.genfromtxt(TROLLHEIM, delimiter=",", names=True)
    t = data["time_s"]
    assert t.size == 3601

    # the surge tank's free oscillation in the net head after the stop; the net head also
    # holds a ~190 s and the tail water's ~140 s oscillations: three modes, or the residual
    # is correlated to 0.997 and the uncertainty explodes
    after = t >= 2700
    with pytest.raises(ValueError, match="lag-1 autocorrelation is 0.99.*fit more modes"):
        op.free_oscillation(t[after], data["net_head_m"][after])
    o = op.free_oscillation(t[after], data["net_head_m"][after], n_modes=3)
    assert 80.0 < o.period_s < 95.0 and o.period_std_s < 5.0
    assert abs(o.period_s - 72.6) > 10 * o.period_std_s  # not the published model's period
    assert 0.0 < o.damping_ratio < 0.05

    # steady head against flow: standstill (~392.9 m) and full load (~385 m at 36-37 m3/s);
    # windows longer than the surge period keep the oscillating standstill after the stop out
    w = op.steady_windows(t, data["flow_m3s"], data["net_head_m"], tolerance=(0.5, 1.0),
                          window_s=120.0)
    m = op.window_mask(t, w)
    f = op.head_loss_coefficient(data["flow_m3s"][m], data["net_head_m"][m])
    assert 392.5 < f.static_head_m < 393.2 and f.static_head_std_m < 0.2
    assert 0.005 < f.loss_coefficient < 0.007 and f.loss_coefficient_std < 0.0005

    # the speed sensor is clipped at 370.00 rpm at standstill, 379.99 rpm at the overspeed
    s = op.clipped_stretches(data["speed_rpm"])
    low = [x for x in s if abs(x.level - 370.0) < 0.01]
    assert len(low) == 2
    assert low[0].first_index == 0 and low[0].last_index >= 759
    assert low[1].first_index <= 2700 and low[1].last_index == 3600
    assert any(abs(x.level - 379.99) < 0.01 for x in s)
    assert not op.clipped_mask(data["speed_rpm"])[1000:2400].any()
