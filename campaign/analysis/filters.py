"""The methodology's filter: a zero-phase Butterworth low-pass (fifth order, 0.5 Hz).

It serves the figures and the comparison of slow responses, as in the methodology (Figure
14). Dead times, slopes and resonances are measured on the unfiltered signals: run
forward-backward, this filter rings ahead of a step, and at 0.6 Hz (a penstock resonance)
it passes a third of the amplitude one way (|H| = 0.37) and a seventh both ways (|H|^2).
The design is the usual ``butter(5, 0.5 Hz)`` run forward-backward, as ``filtfilt`` does:
-3 dB one way, -6 dB in all at the cutoff.
"""

from __future__ import annotations

import numpy as np
from scipy import signal

DEFAULT_ORDER = 5
DEFAULT_CUTOFF_HZ = 0.5


def butterworth_sos(fs_hz: float, cutoff_hz: float = DEFAULT_CUTOFF_HZ, order: int = DEFAULT_ORDER):
    """Second-order sections of a Butterworth low-pass.

    Raises
    ------
    ValueError
        If the cutoff is not within ``0 < cutoff_hz < fs_hz / 2``.
    """
    if not 0 < cutoff_hz < fs_hz / 2:
        raise ValueError(
            f"the filter's cutoff must satisfy 0 < cutoff_hz < fs_hz/2 "
            f"(cutoff_hz={cutoff_hz:g}, fs_hz={fs_hz:g} -> fs/2={fs_hz / 2:g})"
        )
    if order < 1:
        raise ValueError(f"the filter's order must be at least 1 (got {order})")
    return signal.butter(order, cutoff_hz, btype="low", output="sos", fs=fs_hz)


def butterworth_lowpass(
    values, fs_hz: float, cutoff_hz: float = DEFAULT_CUTOFF_HZ, order: int = DEFAULT_ORDER
) -> np.ndarray:
    """Zero-phase (forward-backward) Butterworth low-pass of a uniformly sampled signal.

    Parameters
    ----------
    values : array_like
        The signal.
    fs_hz : float
        Sample rate [Hz].
    cutoff_hz : float
        -3 dB frequency of the one-way filter [Hz] (0.5 Hz in the methodology).
    order : int
        Order of the one-way filter (5 in the methodology); forward-backward doubles the
        attenuation and gives zero phase.
    """
    x = np.asarray(values, dtype=float)
    sos = butterworth_sos(fs_hz, cutoff_hz, order)
    # odd extension over a few of the filter's time constants, so the ends do not ring
    padlen = min(x.size - 1, int(3 * fs_hz / cutoff_hz))
    return signal.sosfiltfilt(sos, x, padtype="odd", padlen=padlen)


def trailing_mean(values, dt_s: float, window_s: float) -> np.ndarray:
    """Each sample replaced by the signal's mean over the ``window_s`` before it: what a
    recorder that writes window means (a 1 s mean every second) records of a signal.

    .. math:: \\bar y(t) = \\frac{1}{W} \\int_{t-W}^{t} y(\\tau)\\,d\\tau

    The signal is taken as linear between its samples ``dt_s`` apart [s] and at its first
    value before them (the steady state a record starts from).

    Raises
    ------
    ValueError
        If ``dt_s`` or ``window_s`` is not positive.
    """
    if not (dt_s > 0 and window_s > 0):
        raise ValueError(f"trailing_mean needs dt_s > 0 and window_s > 0 (got dt_s={dt_s:g}, "
                         f"window_s={window_s:g})")
    y = np.asarray(values, dtype=float)
    if y.size < 2:
        return y.copy()
    t = np.arange(y.size) * dt_s
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * dt_s)])
    back = t - window_s
    # before the first sample the signal is its first value: the integral goes on linearly
    earlier = np.where(back >= 0, np.interp(np.maximum(back, 0.0), t, integral), y[0] * back)
    return (integral - earlier) / window_s
