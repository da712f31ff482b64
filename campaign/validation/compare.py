"""How far a simulated trace is from a measured one (pure functions on arrays).

Errors are computed on the unfiltered signals. Normalisations are stated with each figure:

* NRMSE: the root-mean-square error after the disturbance divided by the measured signal's
  peak-to-peak range over the same window (its "step size"), so that a perfect model gives
  0 and a model that stays at the initial value gives about 0.5 or more; computed on the
  traces as they are, offsets included, it is ``trace_nrmse`` in ``validation.json``
  (the diagnosis' ``change_nrmse`` removes the initial levels first: see
  :mod:`campaign.validation.records`);
* the windowed errors of IEC 61400-27-2: mean error (ME), mean absolute error (MAE) and
  maximum error (MXE) in the pre-disturbance, transient and steady-state windows, each
  divided by the measured step (final minus initial level).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.step import levels


def response_range(time_s, measured, start_s) -> float:
    """Peak-to-peak range of the measured signal from the disturbance on [signal unit]."""
    t = np.asarray(time_s)
    m = np.asarray(measured)[t >= start_s]
    return float(np.ptp(m)) if m.size else 0.0


def nrmse(time_s, measured, simulated, start_s, scale=None) -> float:
    """Root-mean-square error after the disturbance over the measured response's range.

    Parameters
    ----------
    scale : float, optional
        Normaliser [signal unit]; the measured peak-to-peak range after ``start_s`` if absent.
    """
    t = np.asarray(time_s)
    after = t >= start_s
    e = np.asarray(simulated)[after] - np.asarray(measured)[after]
    s = scale if scale is not None else response_range(t, measured, start_s)
    if s <= 0:
        return float("nan")
    return float(np.sqrt(np.mean(e**2)) / s)


@dataclass(frozen=True)
class WindowErrors:
    """IEC 61400-27-2 errors of one window, in units of the measured step."""

    mean_error: float
    mean_absolute_error: float
    max_error: float


def iec_window_errors(time_s, measured, simulated, start_s, transient_s) -> dict[str, WindowErrors]:
    """Mean, mean absolute and maximum error in the three windows of IEC 61400-27-2.

    Parameters
    ----------
    transient_s : float
        Length of the transient window after the disturbance [s]; the steady-state window is
        the rest of the record.

    Returns
    -------
    dict
        ``pre``, ``transient`` and ``steady`` windows (missing if the record has none), errors
        divided by the measured step ``|final - initial|`` (by the measured range if the step
        is zero).
    """
    t = np.asarray(time_s, dtype=float)
    ym = np.asarray(measured, dtype=float)
    ys = np.asarray(simulated, dtype=float)
    lv = levels(t, ym, start_s)
    step = abs(lv.change) or response_range(t, ym, start_s) or 1.0
    windows = {
        "pre": t < start_s,
        "transient": (t >= start_s) & (t < start_s + transient_s),
        "steady": t >= start_s + transient_s,
    }
    out = {}
    for name, m in windows.items():
        if m.sum() < 2:
            continue
        e = (ys[m] - ym[m]) / step
        out[name] = WindowErrors(float(np.mean(e)), float(np.mean(np.abs(e))), float(np.max(np.abs(e))))
    return out


def lag_s(time_s, measured, simulated, start_s, max_lag_s=2.0, window_s=None) -> float:
    """Delay of the measured response behind the simulated one [s]: the shift of the model's
    change that fits the measured change best (least squares, refined between samples).

    Positive when the measurement lags the model. Both signals are taken as their changes
    from their levels over the 5 s before the disturbance, after it (over ``window_s`` after
    it if given); NaN when either does not move.
    """
    t = np.asarray(time_s, dtype=float)
    dt = float(np.median(np.diff(t)))
    pre = (t < start_s) & (t >= start_s - 5.0)
    a = np.asarray(measured, dtype=float)
    b = np.asarray(simulated, dtype=float)
    a = a - (np.mean(a[pre]) if pre.any() else a[0])
    b = b - (np.mean(b[pre]) if pre.any() else b[0])
    end = t[-1] if window_s is None else start_s + window_s
    after = np.nonzero((t >= start_s) & (t <= end))[0]
    n = int(max_lag_s / dt)
    if after.size < 2 * n + 4 or not np.any(a[after]) or not np.any(b[after]):
        return float("nan")
    # the model's change shifted by k samples, b[i - k] (its first and last values held
    # beyond its ends), against the measured one: sum (a - b_k)^2 for every k at once
    # (the cross term by FFT, the shifted b's energy by a cumulative sum)
    from scipy.signal import correlate

    aw = a[after]
    padded = np.concatenate([np.full(n, b[0]), b, np.full(n, b[-1])])
    seg = padded[after[0]:after[0] + aw.size + 2 * n]  # seg[j + m] = b[after[0] + j - (n - m)]
    cross = correlate(seg, aw, mode="valid", method="fft")  # m = n - k, 0..2n
    energy = np.concatenate([[0.0], np.cumsum(seg * seg)])
    m = np.arange(2 * n + 1)
    sse = float(aw @ aw) + (energy[m + aw.size] - energy[m]) - 2.0 * cross
    lags = n - m
    order = np.argsort(lags)
    lags, scores = lags[order], sse[order]
    j = int(np.argmin(scores))
    # parabolic refinement between samples
    if 0 < j < lags.size - 1:
        y0, y1, y2 = scores[j - 1], scores[j], scores[j + 1]
        den = y0 - 2 * y1 + y2
        frac = 0.5 * (y0 - y2) / den if den != 0 else 0.0
    else:
        frac = 0.0
    return float((lags[j] + frac) * dt)


@dataclass(frozen=True)
class SignalComparison:
    """Measured against simulated, one signal of one test (``trace_nrmse``: :func:`nrmse`
    of the traces)."""

    trace_nrmse: float
    iec: dict
    largest_error: float
    largest_error_time_s: float
    lag_s: float
    steady_state_error: float


def compare_signal(time_s, measured, simulated, start_s, transient_s=None) -> SignalComparison:
    """All the comparison figures of one signal.

    ``transient_s`` defaults to a third of the record after the disturbance.
    """
    t = np.asarray(time_s, dtype=float)
    ym = np.asarray(measured, dtype=float)
    ys = np.asarray(simulated, dtype=float)
    if transient_s is None:
        transient_s = (t[-1] - start_s) / 3.0
    e = ys - ym
    k = int(np.argmax(np.abs(e)))
    lm, ls = levels(t, ym, start_s), levels(t, ys, start_s)
    return SignalComparison(
        trace_nrmse=nrmse(t, ym, ys, start_s),
        iec=iec_window_errors(t, ym, ys, start_s, transient_s),
        largest_error=float(e[k]),
        largest_error_time_s=float(t[k]),
        lag_s=lag_s(t, ym, ys, start_s),
        steady_state_error=ls.final - lm.final,
    )
