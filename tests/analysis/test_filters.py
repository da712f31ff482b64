import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import signal

from campaign.analysis.filters import butterworth_lowpass, butterworth_sos


def test_order_and_cutoff_from_the_frequency_response():
    sos = butterworth_sos(100.0, 0.5, 5)
    assert sos.shape == (3, 6)  # fifth order: three sections, one of them first order
    f, h = signal.sosfreqz(sos, worN=np.array([0.5, 5.0, 50.0 / 2 - 1]), fs=100.0)
    assert_allclose(20 * np.log10(abs(h[0])), -3.0103, atol=0.01)  # -3 dB at the cutoff
    # fifth order: -100 dB per decade well above the cutoff
    assert_allclose(20 * np.log10(abs(h[1])), -100.0, atol=0.5)


def test_zero_phase_and_attenuation_forward_backward():
    fs = 100.0
    t = np.arange(0, 200, 1 / fs)
    slow = np.sin(2 * np.pi * 0.05 * t)
    fast = 0.5 * np.sin(2 * np.pi * 3.0 * t)
    y = butterworth_lowpass(slow + fast, fs)
    mid = slice(2000, -2000)
    assert_allclose(y[mid], slow[mid], atol=2e-3)  # no delay of the slow part, fast part gone


def test_a_0p6_hz_resonance_is_mostly_removed():
    # the reason dead times and resonances are measured unfiltered
    fs = 100.0
    t = np.arange(0, 100, 1 / fs)
    y = butterworth_lowpass(np.sin(2 * np.pi * 0.6 * t), fs)
    amp = np.max(np.abs(y[2000:-2000]))
    one_way = 1 / np.sqrt(1 + (0.6 / 0.5) ** 10)
    assert_allclose(one_way, 0.37, atol=0.01)
    assert_allclose(amp, one_way**2, atol=0.01)


def test_cutoff_above_nyquist_is_refused():
    with pytest.raises(ValueError, match=r"0 < cutoff_hz < fs_hz/2 \(cutoff_hz=60, fs_hz=100 -> fs/2=50\)"):
        butterworth_sos(100.0, 60.0)
