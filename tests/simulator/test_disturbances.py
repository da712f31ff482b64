"""The bench's disturbance signals (campaign.simulator.disturbances)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.plan.schema import (
    FrequencyRamp,
    FrequencyStep,
    FrequencySweep,
    GateRamp,
    LoadStep,
    SignalFile,
    Sinus,
)
from campaign.simulator.disturbances import (
    KIND_CODES,
    disturbance_parameters,
    disturbance_pu,
    disturbance_signal,
    sweep_frequency_hz,
    uniform_samples,
)

NO_SAMPLES = np.zeros(1)


@pytest.mark.parametrize("d", [
    FrequencyStep(kind="frequency_step", amplitude_pu=-0.005),
    LoadStep(kind="load_step", amplitude_pu=0.05),
])
def test_step(d):
    t = np.array([0.0, 9.99, 10.0, 10.5, 300.0])
    assert_allclose(disturbance_signal(d, t, 10.0), [0, 0, d.amplitude_pu, d.amplitude_pu,
                                                     d.amplitude_pu])


@pytest.mark.parametrize("d", [
    FrequencyRamp(kind="frequency_ramp", rate_pu_per_s=0.0005, ramp_duration_s=10.0),
    GateRamp(kind="gate_ramp", rate_pu_per_s=-0.01, ramp_duration_s=10.0),
])
def test_ramp_is_held_after_its_duration(d):
    t = np.array([-1.0, 0.0, 2.5, 10.0, 12.0, 100.0])
    r = d.rate_pu_per_s
    assert_allclose(disturbance_signal(d, t, 0.0), [0, 0, 2.5 * r, 10 * r, 10 * r, 10 * r],
                    rtol=1e-14)


def test_sinus_with_and_without_duration():
    d = Sinus(kind="sinus", frequency_hz=0.05, crest_pu=0.005)
    t = np.linspace(-5.0, 100.0, 1051)
    tau = t - 2.0
    expected = np.where(tau >= 0, 0.005 * np.sin(2 * np.pi * 0.05 * tau), 0.0)
    assert_allclose(disturbance_signal(d, t, 2.0), expected, atol=1e-15)
    d = Sinus(kind="sinus", frequency_hz=0.05, crest_pu=0.005, sinus_duration_s=30.0)
    expected = np.where((tau >= 0) & (tau <= 30.0), expected, 0.0)
    assert_allclose(disturbance_signal(d, t, 2.0), expected, atol=1e-15)


@pytest.mark.parametrize("law", ["logarithmic", "linear"])
def test_sweep_instantaneous_frequency(law):
    d = FrequencySweep(kind="frequency_sweep", start_hz=0.2, end_hz=5.0, crest_pu=0.005,
                       sweep_duration_s=20.0, law=law)
    dt = 1e-4
    t = np.arange(-1.0, 22.0, dt)
    x = disturbance_signal(d, t, 0.0)
    # zero outside the sweep, crest inside
    assert np.all(x[(t < 0) | (t > 20.0)] == 0.0)
    assert_allclose(np.max(np.abs(x)), 0.005, rtol=1e-4)
    # zero crossings (interpolated) inside the sweep: half a period apart
    m = (t > 0.5) & (t < 19.5)
    tm, xm = t[m], x[m]
    i = np.nonzero(np.signbit(xm[1:]) != np.signbit(xm[:-1]))[0]
    tc = tm[i] - xm[i] * dt / (xm[i + 1] - xm[i])
    f_measured = 0.5 / np.diff(tc)
    # the mean instantaneous frequency between two crossings (the phase advances by pi)
    f_model = np.array([
        np.mean(sweep_frequency_hz(np.linspace(a, b, 201), 0.2, 5.0, 20.0, law))
        for a, b in zip(tc[:-1], tc[1:], strict=True)
    ])
    assert len(tc) > 20
    assert_allclose(f_measured, f_model, rtol=2e-4)
    assert_allclose(sweep_frequency_hz([0.0, 20.0], 0.2, 5.0, 20.0, law), [0.2, 5.0])


def test_sweep_frequency_is_nan_outside():
    f = sweep_frequency_hz([-0.1, 10.0, 20.1], 0.01, 5.0, 20.0)
    assert np.isnan(f[0]) and np.isnan(f[2])
    assert_allclose(f[1], 0.01 * (500.0 ** 0.5))


def test_samples_interpolate_and_hold_at_the_ends():
    dpar, samples = uniform_samples([1.0, 1.5, 2.0, 2.5], [0.0, 1.0, 3.0, 2.0])
    assert_allclose(dpar, [1.0, 0.5])
    k = KIND_CODES["samples"]
    taus = [-5.0, 1.0, 1.25, 1.75, 2.5, 9.0]
    values = [disturbance_pu(k, dpar, tau, samples) for tau in taus]
    assert_allclose(values, [0.0, 0.0, 0.5, 2.0, 2.0, 2.0], atol=1e-15)


def test_uniform_samples_resamples_uneven_times():
    t = np.array([0.0, 0.1, 0.3, 0.4])
    v = np.array([0.0, 1.0, 3.0, 4.0])
    dpar, samples = uniform_samples(t, v)
    assert_allclose(dpar, [0.0, 0.1])
    assert_allclose(samples, [0.0, 1.0, 2.0, 3.0, 4.0], atol=1e-12)


@pytest.mark.parametrize("t", [[0.0, 0.1, 0.1, 0.2], [0.0, 0.2, 0.1], [0.0]])
def test_uniform_samples_rejects_non_increasing_time(t):
    with pytest.raises(ValueError, match="at least 2 samples at increasing times"):
        uniform_samples(t, np.zeros(len(t)))


def test_file_disturbance_has_no_parameters():
    d = SignalFile(kind="file", target="frequency", path="x.csv", value_column="v")
    kind, dpar = disturbance_parameters(d)
    assert kind == KIND_CODES["none"]
    assert disturbance_pu(kind, dpar, 3.0, NO_SAMPLES) == 0.0
