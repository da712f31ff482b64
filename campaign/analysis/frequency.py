"""Frequency responses: the sinus test (Test #3) and the frequency sweep (Test #2).

Gain and phase of an output against the injected frequency deviation. The phase is the
output's phase minus the input's, in degrees (negative: the output lags).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal


@dataclass(frozen=True)
class SineFit:
    """``y ~ offset + slope t + amplitude sin(2 pi f t + phase)``."""

    frequency_hz: float
    amplitude: float
    phase_deg: float
    offset: float
    r2: float

    @property
    def phasor(self) -> complex:
        return self.amplitude * np.exp(1j * np.radians(self.phase_deg))


def sine_fit(time_s, values, frequency_hz: float, trend: bool = True) -> SineFit:
    """Least-squares fit of a sinusoid of known frequency (with offset and linear drift).

    Parameters
    ----------
    time_s, values : array_like
        The samples (any spacing).
    frequency_hz : float
        The known frequency [Hz].
    trend : bool
        Also fit a linear drift (recommended on bench data).
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    w = 2 * np.pi * frequency_hz
    tc = t - t.mean()
    cols = [np.sin(w * t), np.cos(w * t), np.ones_like(t)]
    if trend:
        cols.append(tc)
    a = np.column_stack(cols)
    c, *_ = np.linalg.lstsq(a, y, rcond=None)
    fitted = a @ c
    ss = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum((y - fitted) ** 2)) / ss if ss > 0 else 0.0
    amp = float(np.hypot(c[0], c[1]))
    # c0 sin + c1 cos = amp sin(wt + phase)
    phase = float(np.degrees(np.arctan2(c[1], c[0])))
    return SineFit(frequency_hz, amp, phase, float(c[2]), r2)


@dataclass(frozen=True)
class Response:
    """Gain and phase of an output against an input at one frequency."""

    frequency_hz: float
    gain: float
    phase_deg: float
    quality: float


def _wrap_deg(x):
    return (np.asarray(x) + 180.0) % 360.0 - 180.0


def sinus_response(time_s, input_pu, output, frequency_hz: float, t_from_s=None, t_to_s=None) -> Response:
    """Gain and phase of ``output`` against ``input_pu`` at the sinus' frequency.

    Parameters
    ----------
    t_from_s, t_to_s : float, optional
        The analysed window (e.g. after the transient: whole cycles at the end).

    Returns
    -------
    Response
        ``gain`` in output units per input unit, ``phase_deg`` wrapped to (-180, 180],
        ``quality`` the smaller R^2 of the two fits.
    """
    t = np.asarray(time_s, dtype=float)
    m = np.ones_like(t, dtype=bool)
    if t_from_s is not None:
        m &= t >= t_from_s
    if t_to_s is not None:
        m &= t <= t_to_s
    fin = sine_fit(t[m], np.asarray(input_pu)[m], frequency_hz)
    fout = sine_fit(t[m], np.asarray(output)[m], frequency_hz)
    gain = fout.amplitude / fin.amplitude if fin.amplitude > 0 else float("nan")
    phase = float(_wrap_deg(fout.phase_deg - fin.phase_deg))
    return Response(frequency_hz, gain, phase, min(fin.r2, fout.r2))


@dataclass(frozen=True)
class FrequencyResponse:
    """A measured frequency response.

    Attributes
    ----------
    f_hz : ndarray
        Frequencies [Hz].
    gain : ndarray
        |H| [output unit per input unit].
    phase_deg : ndarray
        Phase, unwrapped from the lowest frequency [deg].
    coherence : ndarray
        Coherence (H1) or sine-fit R^2 (windowed fit), 0-1.
    """

    f_hz: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray
    coherence: np.ndarray

    @property
    def gain_db(self) -> np.ndarray:
        return 20 * np.log10(self.gain)


def h1_response(time_s, input_pu, output, f_min_hz=0.01, f_max_hz=5.0, resolution_hz=None) -> FrequencyResponse:
    """Cross-spectral H1 estimate ``H = Pxy / Pxx`` with its coherence.

    Welch averaging with Hann windows, segments long enough to resolve ``resolution_hz``
    (default: half of ``f_min_hz``).
    """
    t = np.asarray(time_s, dtype=float)
    fs_hz = 1.0 / float(np.median(np.diff(t)))
    x = np.asarray(input_pu, dtype=float)
    y = np.asarray(output, dtype=float)
    res = resolution_hz or f_min_hz / 2
    nperseg = int(min(x.size, 2 ** np.ceil(np.log2(fs_hz / res))))
    f, pxy = signal.csd(x, y, fs=fs_hz, nperseg=nperseg, detrend="linear")
    _, pxx = signal.welch(x, fs=fs_hz, nperseg=nperseg, detrend="linear")
    _, coh = signal.coherence(x, y, fs=fs_hz, nperseg=nperseg, detrend="linear")
    m = (f >= f_min_hz) & (f <= f_max_hz) & (pxx > 0)
    h = pxy[m] / pxx[m]
    return FrequencyResponse(f[m], np.abs(h), np.degrees(np.unwrap(np.angle(h))), coh[m])


def sweep_response(
    time_s, input_pu, output, start_s, start_hz, end_hz, sweep_duration_s=None,
    points_per_decade=20, half_width_bins=8, half_width_rel=0.02,
) -> FrequencyResponse:
    """Frequency response from a swept-sine test: the H1 estimate over the whole sweep.

    The record from the disturbance to the end (the sweep and the response's tail) is
    Fourier-transformed once; in a narrow band of Fourier bins around each analysis
    frequency the cross- and auto-spectra are summed, ``H1 = sum(X* Y) / sum(|X|^2)``, with the
    coherence ``|sum(X* Y)|^2 / (sum(|X|^2) sum(|Y|^2))``. Unlike a sliding fit, this does
    not assume the response is steady while the sweep's frequency moves, so a lightly damped
    resonance is measured without bias when the response has died out within the record.

    Parameters
    ----------
    time_s, input_pu, output : array_like
        Uniformly sampled record [s] and signals; levels before ``start_s`` are removed.
    start_s : float
        Start of the sweep [s].
    start_hz, end_hz : float
        The swept band [Hz].
    points_per_decade : int
        Analysis frequencies per decade (logarithmically spaced).
    half_width_bins, half_width_rel : int, float
        Half width of each band: the larger of ``half_width_bins`` Fourier bins (the bins are
        1/record-length apart) and ``half_width_rel`` of the frequency. Narrow enough that the
        response does not change much across it (so that the coherence measures noise and
        nonlinearity, not the band), wide enough to average the noise where a log sweep puts
        little energy per bin.
    """
    t = np.asarray(time_s, dtype=float)
    x = np.asarray(input_pu, dtype=float)
    y = np.asarray(output, dtype=float)
    dt = float(np.median(np.diff(t)))
    pre = t < start_s
    x0 = float(np.mean(x[pre])) if pre.any() else 0.0
    y0 = float(np.mean(y[pre])) if pre.any() else float(y[0])
    m = t >= start_s
    xs, ys = x[m] - x0, y[m] - y0
    # the output's drift over the record (bench data) would leak into the lowest bands
    n = xs.size
    X = np.fft.rfft(xs)
    Y = np.fft.rfft(ys)
    fb = np.fft.rfftfreq(n, dt)
    k = int(np.ceil(np.log10(end_hz / start_hz) * points_per_decade)) + 1
    freqs = np.geomspace(start_hz, end_hz, k)
    df = fb[1] - fb[0]
    out_f, gains, phases, coh = [], [], [], []
    first = max(int(np.ceil(start_hz / df)), 1)  # bins the sweep excites
    last = min(int(np.floor(end_hz / df)) + 1, fb.size)
    for f in freqs:
        c = int(round(f / df))
        hw = max(half_width_bins, int(half_width_rel * f / df))
        band = slice(max(c - hw, first), min(c + hw + 1, last))
        if band.start >= band.stop:
            continue
        sxy = np.sum(np.conj(X[band]) * Y[band])
        sxx = np.sum(np.abs(X[band]) ** 2)
        syy = np.sum(np.abs(Y[band]) ** 2)
        if sxx <= 0 or syy <= 0:
            continue
        h = sxy / sxx
        out_f.append(f)
        gains.append(abs(h))
        phases.append(np.angle(h))
        coh.append(float(abs(sxy) ** 2 / (sxx * syy)))
    phases = np.degrees(np.unwrap(phases)) if phases else np.array([])
    return FrequencyResponse(np.array(out_f), np.array(gains), np.asarray(phases), np.array(coh))


def phase_inversions_hz(response: FrequencyResponse, min_coherence=0.9) -> list[float]:
    """Frequencies where the phase crosses an odd multiple of 180 degrees (polarity inversion)."""
    ok = response.coherence >= min_coherence
    f, ph = response.f_hz[ok], response.phase_deg[ok]
    out = []
    for i in range(1, f.size):
        k0 = np.floor((ph[i - 1] + 180.0) / 360.0)
        k1 = np.floor((ph[i] + 180.0) / 360.0)
        if k0 != k1:
            # linear interpolation of the crossing of the nearest odd multiple of 180
            target = 360.0 * max(k0, k1) - 180.0
            w = (target - ph[i - 1]) / (ph[i] - ph[i - 1])
            out.append(float(np.exp(np.log(f[i - 1]) + w * (np.log(f[i]) - np.log(f[i - 1])))))
    return out


def resonance_hz(response: FrequencyResponse, min_coherence=0.9, f_min_hz=0.1) -> float:
    """The frequency of the largest gain peak above ``f_min_hz`` (NaN if no interior peak).

    The power's resonance: its natural frequency of oscillation (Figure 11).
    """
    ok = (response.coherence >= min_coherence) & (response.f_hz >= f_min_hz)
    f, g = response.f_hz[ok], response.gain[ok]
    if f.size < 3:
        return float("nan")
    i = int(np.argmax(g))
    if i == 0 or i == f.size - 1:
        return float("nan")
    # parabolic interpolation of the peak on log-frequency
    x = np.log(f[i - 1 : i + 2])
    yv = g[i - 1 : i + 2]
    den = yv[0] - 2 * yv[1] + yv[2]
    if den == 0:
        return float(f[i])
    dx = 0.5 * (yv[0] - yv[2]) / den
    return float(np.exp(x[1] + dx * (x[2] - x[1])))
