import numpy as np
from numpy.testing import assert_allclose
from scipy import signal

from campaign.analysis import frequency as fr
from campaign.plan.schema import FrequencySweep
from campaign.simulator.disturbances import disturbance_signal


def test_sine_fit_recovers_gain_and_phase_under_noise():
    rng = np.random.default_rng(1)
    fs, f = 100.0, 0.05
    t = np.arange(0, 200, 1 / fs)
    x = 0.005 * np.sin(2 * np.pi * f * t)
    y = 0.7 + 1e-4 * t + 2.5 * 0.005 * np.sin(2 * np.pi * f * t - np.radians(37.0))
    y = y + rng.normal(0, 2e-4, t.size)
    x = x + rng.normal(0, 2e-5, t.size)
    r = fr.sinus_response(t, x, y, f)
    assert abs(r.gain / 2.5 - 1) < 1e-3
    assert abs(r.phase_deg - (-37.0)) < 0.5
    assert r.quality > 0.99


def _first_order_plus_lag(t, x, k, tau):
    sys = signal.TransferFunction([k], [tau, 1])
    _, y, _ = signal.lsim(sys, x, t)
    return y


def test_sweep_reproduces_a_known_transfer_function():
    # H(s) = 2 / (0.5 s^2 + 0.3 s + 1) * 1/(1 + 0.1 s): a resonance near 0.22 Hz
    fs = 50.0
    t = np.arange(0, 630, 1 / fs)
    d = FrequencySweep(kind="frequency_sweep", start_hz=0.02, end_hz=3.0, crest_pu=0.005,
                       sweep_duration_s=600.0)
    x = disturbance_signal(d, t, 10.0)
    num, den = [2.0], np.polymul([0.5, 0.3, 1.0], [0.1, 1.0])
    _, y, _ = signal.lsim((num, den), x, t)
    y = y + np.random.default_rng(0).normal(0, 1e-5, t.size)
    resp = fr.sweep_response(t, x, y, 10.0, 0.02, 3.0)
    _, h = signal.freqs(num, den, worN=2 * np.pi * resp.f_hz)
    ok = resp.coherence > 0.9
    assert ok.sum() > 15
    assert np.max(np.abs(resp.gain_db[ok] - 20 * np.log10(np.abs(h[ok])))) < 0.5
    ph = np.degrees(np.unwrap(np.angle(h)))
    assert np.max(np.abs(resp.phase_deg[ok] - ph[ok])) < 3.0
    assert_allclose(fr.resonance_hz(resp), np.sqrt(1 / 0.5) / (2 * np.pi), rtol=0.08)


def test_h1_estimate_with_coherence():
    fs = 50.0
    rng = np.random.default_rng(3)
    t = np.arange(0, 400, 1 / fs)
    x = rng.normal(0, 1, t.size)
    num, den = [1.0], [0.2, 1.0]
    _, y, _ = signal.lsim((num, den), x, t)
    resp = fr.h1_response(t, x, y, f_min_hz=0.05, f_max_hz=2.0, resolution_hz=0.05)
    _, h = signal.freqs(num, den, worN=2 * np.pi * resp.f_hz)
    ok = resp.coherence > 0.9
    assert ok.mean() > 0.9
    assert np.max(np.abs(resp.gain_db[ok] - 20 * np.log10(np.abs(h[ok])))) < 0.5
    assert np.max(np.abs(resp.phase_deg[ok] - np.degrees(np.angle(h[ok])))) < 3.0


def test_phase_inversion_of_a_second_order_lag():
    f = np.geomspace(0.01, 10, 200)
    # 1/(1 + s/w)^3 with w = 2 pi: phase crosses -180 deg at tan(60 deg) w -> 1.732 Hz
    h = 1 / (1 + 1j * f / 1.0) ** 3
    resp = fr.FrequencyResponse(f, np.abs(h), np.degrees(np.unwrap(np.angle(h))), np.ones_like(f))
    inv = fr.phase_inversions_hz(resp)
    assert len(inv) == 1
    assert_allclose(inv[0], np.sqrt(3), rtol=0.01)
