"""The bench's disturbance signals (pure numerics).

One scalar function, :func:`disturbance_pu`, gives every kind of disturbance at a time from
its start; the simulator's loop calls it at each step (no signal arrays to build), and
:func:`disturbance_signal` evaluates it on any time vector for analysis and figures. Each
procedure (:mod:`campaign.procedures`) names its kind code here and packs its parameters.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..procedures.registry import BY_KIND, PROCEDURES

KIND_CODES = {
    "none": 0,
    **{p.kind: p.code for p in PROCEDURES if p.code is not None},
    "samples": 7,
}
"""The waveform's kind codes: none, each procedure's, and sampled (a recording, a file)."""

if len(set(KIND_CODES.values())) != len(KIND_CODES) or set(KIND_CODES.values()) != set(
        range(len(KIND_CODES))):
    raise ImportError(f"campaign.procedures: kind codes {KIND_CODES} are not 0-7 once each, "
                      "as disturbance_pu takes them")


@njit(cache=True)
def disturbance_pu(kind, d, tau_s, samples):
    """Value of a disturbance ``tau_s`` seconds after its start [pu].

    Parameters
    ----------
    kind : int
        Code of :data:`KIND_CODES`.
    d : ndarray
        The kind's parameters:

        * step (1, 6): ``[amplitude_pu]``
        * ramp (2, 5): ``[rate_pu_per_s, ramp_duration_s]``, held after the ramp
        * sweep (3): ``[crest_pu, sweep_duration_s, start_hz, end_hz, law, ln(end/start)]``,
          law 0 for
          logarithmic, ``f(tau) = f0 (f1/f0)^(tau/T)``, and its phase
          :math:`\\phi = 2\\pi f_0 T / \\ln(f_1/f_0) \\, [(f_1/f_0)^{\\tau/T} - 1]`;
          1 for linear; zero outside the sweep
        * sinus (4): ``[crest_pu, frequency_hz, sinus_duration_s]``
        * samples (7): ``[tau_first_s, sample_interval_s]``, linear interpolation of
          ``samples``, held beyond the ends
    tau_s : float
        Time from the disturbance's start [s].
    samples : ndarray
        Sampled signal for kind 7 (ignored otherwise).
    """
    if kind == 7:
        x = (tau_s - d[0]) / d[1]
        n = samples.shape[0]
        if x <= 0.0:
            return samples[0]
        i = int(x)
        if i >= n - 1:
            return samples[n - 1]
        f = x - i
        return (1.0 - f) * samples[i] + f * samples[i + 1]
    if tau_s < 0.0 or kind == 0:
        return 0.0
    if kind == 1 or kind == 6:
        return d[0]
    if kind == 2 or kind == 5:
        return d[0] * (tau_s if tau_s < d[1] else d[1])
    if kind == 3:
        if tau_s > d[1]:
            return 0.0
        if d[4] == 0.0:
            # d[5] = ln(f1/f0), precomputed
            phase = 2.0 * math.pi * d[2] * d[1] / d[5] * math.expm1(tau_s * d[5] / d[1])
        else:
            phase = 2.0 * math.pi * (d[2] * tau_s + (d[3] - d[2]) * tau_s * tau_s / (2.0 * d[1]))
        return d[0] * math.sin(phase)
    if kind == 4:
        if tau_s > d[2]:
            return 0.0
        return d[0] * math.sin(2.0 * math.pi * d[1] * tau_s)
    return 0.0


@njit(cache=True)
def _fill(kind, d, tau_s, samples, out):
    for i in range(tau_s.shape[0]):
        out[i] = disturbance_pu(kind, d, tau_s[i], samples)


def disturbance_parameters(disturbance) -> tuple[int, np.ndarray]:
    """Kind code and parameter array of a plan's disturbance (see :func:`disturbance_pu`):
    its procedure's."""
    p = BY_KIND[disturbance.kind]
    if p.code is None:  # a file: its samples come with the call
        return KIND_CODES["none"], np.zeros(1)
    return p.code, np.array(p.pack(disturbance), dtype=float)


def disturbance_signal(disturbance, time_s, start_s) -> np.ndarray:
    """A plan's disturbance on a time vector [pu] (zero before ``start_s``)."""
    kind, d = disturbance_parameters(disturbance)
    tau = np.ascontiguousarray(np.asarray(time_s, dtype=float) - start_s)
    out = np.empty_like(tau)
    _fill(kind, d, tau, np.zeros(1), out)
    return out


def sweep_frequency_hz(tau_s, start_hz, end_hz, sweep_duration_s, law="logarithmic"):
    """Instantaneous frequency of a sweep ``tau_s`` after its start [Hz] (NaN outside)."""
    frac = np.asarray(tau_s, dtype=float) / sweep_duration_s
    if law == "logarithmic":
        f = start_hz * (end_hz / start_hz) ** frac
    else:
        f = start_hz + (end_hz - start_hz) * frac
    return np.where((frac >= 0) & (frac <= 1), f, np.nan)


def uniform_samples(sample_time_s, sample_values) -> tuple[np.ndarray, np.ndarray]:
    """Resample a signal (time from the disturbance [s], values [pu]) on a uniform grid.

    Returns the parameter array ``[tau_first_s, interval_s]`` and the samples, for kind 7.
    """
    t = np.asarray(sample_time_s, dtype=float)
    v = np.asarray(sample_values, dtype=float)
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise ValueError("a sampled signal needs at least 2 samples at increasing times")
    interval = float(np.min(np.diff(t)))
    if np.allclose(np.diff(t), interval, rtol=1e-6, atol=1e-9):
        return np.array([t[0], interval]), np.ascontiguousarray(v)
    grid = np.arange(t[0], t[-1] + 0.5 * interval, interval)
    return np.array([t[0], interval]), np.ascontiguousarray(np.interp(grid, t, v))
