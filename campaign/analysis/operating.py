"""What a plant's operating records identify, without a designed test.

An hour of 1 s samples of a unit in service (a start, a loading ramp, full load on the grid,
a stop) holds no load rejection and no frequency step, but it does hold:

- steady operating points (:func:`steady_windows`, :func:`window_means`), and from them the
  head loss of the waterway, ``H = H0 - k Q^2`` (:func:`head_loss_coefficient`);
- the free mass oscillation of the surge tank after the unit stops, its period and damping
  (:func:`free_oscillation`);
- the quasi-static flow-vs-stroke and power-vs-flow characteristics of a slow ramp
  (:func:`characteristic_from_ramp`);
- the effective permanent droop from the ambient frequency at full load
  (:func:`droop_from_ambient`);
- where a sensor sits at a limit of its range and measures nothing
  (:func:`clipped_stretches`, :func:`clipped_mask`).

Every estimate comes with its one-sigma uncertainty, the number of points it was computed
on and a short ``basis`` string saying what those points were. Operating records are not
white noise: neighbouring samples of a residual are correlated, and an uncertainty computed
as if they were independent is too small. The least-squares uncertainties here are inflated
by the residual's lag-1 autocorrelation :math:`\\rho` (:func:`effective_sample_size`),

.. math:: n_\\mathrm{eff} = n \\frac{1 - \\rho}{1 + \\rho},
   \\qquad \\operatorname{cov}(\\hat\\beta) = s^2 (J^T J)^{-1} \\frac{n}{n_\\mathrm{eff}},

which is exact for an AR(1) residual and a rough guide otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

# ----------------------------------------------------------------- shared helpers


def _as_1d(name: str, values) -> np.ndarray:
    y = np.asarray(values, dtype=float)
    if y.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional (got shape {y.shape})")
    return y


def _check_time(time_s) -> np.ndarray:
    t = _as_1d("time_s", time_s)
    if t.size < 2:
        raise ValueError(f"time_s needs at least 2 samples (got {t.size})")
    if not np.all(np.isfinite(t)):
        raise ValueError("time_s holds NaN or infinite values; expected finite times [s]")
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0))
        raise ValueError(
            f"time_s must increase strictly (sample {i + 1}: {t[i + 1]:g} s after {t[i]:g} s)"
        )
    return t


def _same_length(t: np.ndarray, **signals: np.ndarray) -> None:
    for name, y in signals.items():
        if y.size != t.size:
            raise ValueError(f"{name} has {y.size} samples but time_s has {t.size}")


def lag1_autocorrelation(residuals) -> float:
    """Lag-1 autocorrelation of a sequence (its mean removed) [-].

    .. math:: \\rho = \\frac{\\sum_i r_i r_{i+1}}{\\sum_i r_i^2}

    Zero for fewer than 3 values or a sequence without variance.
    """
    r = np.asarray(residuals, dtype=float)
    r = r[np.isfinite(r)]
    if r.size < 3:
        return 0.0
    r = r - r.mean()
    ss = float(np.dot(r, r))
    if ss <= 0.0:
        return 0.0
    return float(np.dot(r[:-1], r[1:]) / ss)


def effective_sample_size(residuals) -> float:
    """How many independent samples a correlated residual is worth [-].

    .. math:: n_\\mathrm{eff} = n \\frac{1 - \\rho}{1 + \\rho}

    with :math:`\\rho` the lag-1 autocorrelation (:func:`lag1_autocorrelation`); an AR(1)
    process's variance of the mean. A negative :math:`\\rho` (alternating residuals) is taken
    as zero, so the count never exceeds ``n``.
    """
    r = np.asarray(residuals, dtype=float)
    n = int(np.isfinite(r).sum())
    rho = min(max(lag1_autocorrelation(r), 0.0), 1.0 - 1e-12)
    return n * (1.0 - rho) / (1.0 + rho)


def _covariance(jacobian: np.ndarray, residuals: np.ndarray) -> tuple[np.ndarray, float]:
    """Parameter covariance of a least-squares fit, inflated for correlated residuals, and
    the effective sample size it used."""
    n, p = jacobian.shape
    s2 = float(np.dot(residuals, residuals)) / max(n - p, 1)
    n_eff = effective_sample_size(residuals)
    # pseudo-inverse through the SVD: a badly conditioned fit gives large, not NaN, variances
    _, sv, vt = np.linalg.svd(jacobian, full_matrices=False)
    keep = sv > sv[0] * 1e-12
    inv = (vt[keep].T / sv[keep] ** 2) @ vt[keep]
    return inv * s2 * (n / max(n_eff, 1e-12)), n_eff


# ----------------------------------------------------------------- steady operating points


class SteadyWindow(NamedTuple):
    """A stretch of a record where the signals are steady [s]."""

    start_s: float
    end_s: float


def _sliding_range(y: np.ndarray, start: np.ndarray, stop: np.ndarray) -> np.ndarray:
    """``max - min`` of ``y[start[i]:stop[i]]`` for each i (a sparse table: O(n log n)).

    NaN where the slice holds a NaN.
    """
    length = stop - start
    levels = int(np.floor(np.log2(max(int(length.max()), 1)))) + 1
    hi = [y]
    lo = [y]
    for k in range(1, levels):
        h = 1 << (k - 1)
        prev_hi, prev_lo = hi[-1], lo[-1]
        hi.append(np.fmax(prev_hi[:-h], prev_hi[h:]) if prev_hi.size > h else prev_hi[:0])
        lo.append(np.fmin(prev_lo[:-h], prev_lo[h:]) if prev_lo.size > h else prev_lo[:0])
    k = np.floor(np.log2(length)).astype(int)
    out = np.empty(start.size)
    for level in np.unique(k):
        m = k == level
        a, b = start[m], stop[m] - (1 << level)
        out[m] = (np.maximum(hi[level][a], hi[level][b])
                  - np.minimum(lo[level][a], lo[level][b]))
    # fmax/fmin skip NaN: flag the windows that hold one
    bad = np.concatenate([[0], np.cumsum(~np.isfinite(y))])
    out[bad[stop] - bad[start] > 0] = np.nan
    return out


def steady_windows(time_s, *signals, tolerance: float | Sequence[float],
                   window_s: float = 30.0) -> list[SteadyWindow]:
    """Stretches of a record where all the given signals are steady.

    A window of ``window_s`` seconds is steady when each signal's range (max - min) over it
    is at most that signal's tolerance; a stretch is the union of overlapping steady windows.
    Every ``window_s``-long part of a stretch is steady, but a slow drift along a long stretch
    may add up to more than the tolerance: split the stretch, or compare its ends, when that
    matters. A window that holds a NaN is not steady.

    Parameters
    ----------
    time_s : array_like
        Sample times [s], strictly increasing (any spacing).
    *signals : array_like
        The signals that must all be steady, each as long as ``time_s`` [engineering units].
    tolerance : float or sequence of float
        The largest range over a window that counts as steady, one per signal in the order of
        ``signals`` [each signal's unit]; a single number applies to all.
    window_s : float
        Length of the window [s].

    Returns
    -------
    list of SteadyWindow
        ``(start_s, end_s)`` of each stretch [s], in time order; empty when none.

    Raises
    ------
    ValueError
        On no signal, a tolerance count that does not match the signals, a negative
        tolerance, a window that is not positive or signals of another length than the time.

    Examples
    --------
    Steady operating points of an hour of 1 Hz data (flow within 0.5 m3/s, head within 1 m
    over a minute)::

        steady_windows(t, flow_m3s, head_m, tolerance=(0.5, 1.0), window_s=60.0)
    """
    t = _check_time(time_s)
    if not signals:
        raise ValueError("steady_windows needs at least one signal after time_s")
    ys = [_as_1d(f"signal {i + 1}", s) for i, s in enumerate(signals)]
    _same_length(t, **{f"signal {i + 1}": y for i, y in enumerate(ys)})
    tol = np.asarray(tolerance, dtype=float)
    tol = np.full(len(ys), float(tol)) if tol.ndim == 0 else tol.ravel()
    if tol.size != len(ys):
        raise ValueError(f"got {tol.size} tolerances for {len(ys)} signals; expected one per "
                         "signal (or a single number for all)")
    if np.any(~(tol >= 0)):
        raise ValueError(f"tolerances must be zero or positive (got {tol.tolist()})")
    if not window_s > 0:
        raise ValueError(f"window_s must be positive (got {window_s:g} s)")
    # window i runs from t[i] to t[i] + window_s (samples i .. stop[i]-1), when the record
    # reaches that far
    stop = np.searchsorted(t, t + window_s * (1 + 1e-9), side="right")
    complete = t + window_s <= t[-1] + 1e-9 * window_s
    start = np.nonzero(complete)[0]
    if start.size == 0:
        return []
    stop = stop[start]
    steady = np.ones(start.size, dtype=bool)
    for y, limit in zip(ys, tol, strict=True):
        with np.errstate(invalid="ignore"):
            steady &= _sliding_range(y, start, stop) <= limit
    if not steady.any():
        return []
    a, b = t[start[steady]], t[stop[steady] - 1]
    # a new stretch where a window starts after every earlier window has ended
    reach = np.maximum.accumulate(b)
    new = np.concatenate([[True], a[1:] > reach[:-1]])
    first = np.nonzero(new)[0]
    last = np.concatenate([first[1:] - 1, [a.size - 1]])
    return [SteadyWindow(float(a[i]), float(reach[j])) for i, j in zip(first, last, strict=True)]


def window_mask(time_s, windows: Sequence[tuple[float, float]]) -> np.ndarray:
    """True for the samples inside any of the windows ``(start_s, end_s)`` (ends included)."""
    t = _as_1d("time_s", time_s)
    m = np.zeros(t.size, dtype=bool)
    for start, end in windows:
        m |= (t >= start) & (t <= end)
    return m


def window_means(time_s, values, windows: Sequence[tuple[float, float]],
                 split_s: float | None = None) -> np.ndarray:
    """Mean of ``values`` over each window ``(start_s, end_s)`` [signal unit].

    With ``split_s``, each window is first cut into consecutive pieces of about ``split_s``
    seconds (a long steady stretch gives several points), and the means are those of the
    pieces, in time order. NaN samples are ignored.

    Raises
    ------
    ValueError
        If ``split_s`` is given and not positive.
    """
    t = _as_1d("time_s", time_s)
    y = _as_1d("values", values)
    _same_length(t, values=y)
    if split_s is not None and not split_s > 0:
        raise ValueError(f"split_s must be positive (got {split_s:g} s)")
    out = []
    for start, end in windows:
        pieces = 1 if split_s is None else max(1, int(round((end - start) / split_s)))
        edges = np.linspace(start, end, pieces + 1)
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            m = (t >= a) & ((t < b) if b < end else (t <= b))
            out.append(float(np.nanmean(y[m])) if np.isfinite(y[m]).any() else np.nan)
    return np.asarray(out)


# ----------------------------------------------------------------- head loss


@dataclass(frozen=True)
class HeadLossFit:
    """Steady net head against flow, ``H = H0 - k Q^2``, with one-sigma uncertainties.

    Attributes
    ----------
    static_head_m, static_head_std_m : float
        H0, the net head at zero flow, and its standard error [m].
    loss_coefficient, loss_coefficient_std : float
        k and its standard error [m/(m3/s)^2].
    covariance : numpy.ndarray
        Covariance of (H0, k), 2 x 2 [m^2, m^2/(m3/s)^2, m^2/(m3/s)^4].
    rms_residual_m : float
        RMS of the head about the fit [m].
    n_points : int
        Points the fit used.
    n_effective : float
        Their worth as independent points (:func:`effective_sample_size`) [-].
    basis : str
        What the points were.
    """

    static_head_m: float
    static_head_std_m: float
    loss_coefficient: float
    loss_coefficient_std: float
    covariance: np.ndarray
    rms_residual_m: float
    n_points: int
    n_effective: float
    basis: str

    def loss_at(self, flow_m3s):
        """Head loss ``k Q^2`` at a flow [m]."""
        q = np.asarray(flow_m3s, dtype=float)
        return self.loss_coefficient * q**2

    def loss_std_at(self, flow_m3s):
        """One-sigma uncertainty of the head loss at a flow [m]."""
        q = np.asarray(flow_m3s, dtype=float)
        return self.loss_coefficient_std * q**2

    def head_at(self, flow_m3s):
        """Net head ``H0 - k Q^2`` at a flow [m]."""
        return self.static_head_m - self.loss_at(flow_m3s)

    def head_std_at(self, flow_m3s):
        """One-sigma uncertainty of the fitted net head at a flow [m] (both parameters)."""
        q2 = np.asarray(flow_m3s, dtype=float) ** 2
        c = self.covariance
        return np.sqrt(c[0, 0] - 2 * q2 * c[0, 1] + q2**2 * c[1, 1])


def head_loss_coefficient(flow_m3s, head_m, basis: str | None = None) -> HeadLossFit:
    """Fit of the steady net head against the flow: the static head and the loss coefficient.

    .. math:: H = H_0 - k Q^2

    by linear least squares in :math:`(1, Q^2)`. The points are steady means (one per steady
    stretch, :func:`window_means`) or the raw samples of steady stretches in time order; the
    standard errors are inflated by the residual's lag-1 autocorrelation in the order given
    (:func:`effective_sample_size`), which matters for raw 1 Hz samples and little for a
    handful of means. Only steady points belong here: during a ramp or a surge oscillation the
    head also holds the water's inertia, not only its friction.

    Parameters
    ----------
    flow_m3s : array_like
        Turbine flow [m3/s].
    head_m : array_like
        Net head (inlet minus outlet pressure head) at the same points [m].
    basis : str, optional
        What the points are, for the result's ``basis``; by default their count.

    Returns
    -------
    HeadLossFit

    Raises
    ------
    ValueError
        On arrays of different lengths, fewer than 3 finite points (no residual is left
        for an uncertainty) or flows that do not spread.
    """
    q = _as_1d("flow_m3s", flow_m3s)
    h = _as_1d("head_m", head_m)
    if q.size != h.size:
        raise ValueError(f"flow_m3s has {q.size} points but head_m has {h.size}")
    ok = np.isfinite(q) & np.isfinite(h)
    q, h = q[ok], h[ok]
    if q.size < 3:
        raise ValueError(f"a head-loss fit needs at least 3 finite points (got {q.size})")
    q2 = q**2
    if np.ptp(q2) <= 1e-9 * max(float(np.max(q2)), 1.0):
        raise ValueError(f"the flows do not spread (all {float(np.mean(q)):g} m3/s): H0 and k "
                         "cannot be told apart")
    x = np.column_stack([np.ones_like(q2), -q2])
    beta, *_ = np.linalg.lstsq(x, h, rcond=None)
    r = h - x @ beta
    cov, n_eff = _covariance(x, r)
    return HeadLossFit(
        static_head_m=float(beta[0]),
        static_head_std_m=float(np.sqrt(cov[0, 0])),
        loss_coefficient=float(beta[1]),
        loss_coefficient_std=float(np.sqrt(cov[1, 1])),
        covariance=np.array([[cov[0, 0], cov[0, 1]], [cov[1, 0], cov[1, 1]]]),
        rms_residual_m=float(np.sqrt(np.mean(r**2))),
        n_points=int(q.size),
        n_effective=float(n_eff),
        basis=basis if basis is not None else f"{q.size} steady points, flow "
        f"{float(q.min()):.3g}-{float(q.max()):.3g} m3/s",
    )


# ----------------------------------------------------------------- free oscillation


@dataclass(frozen=True)
class OscillationMode:
    """One damped sinusoid ``A exp(-(t - t0)/tau) cos(2 pi (t - t0)/T + phi)``.

    Attributes
    ----------
    period_s, period_std_s : float
        The damped period T and its one-sigma uncertainty [s].
    damping_ratio, damping_ratio_std : float
        :math:`\\zeta = \\alpha / \\sqrt{\\alpha^2 + \\omega^2}` with :math:`\\alpha = 1/\\tau`
        and :math:`\\omega = 2\\pi/T`, and its uncertainty [-]; negative for a growing
        oscillation.
    decay_rate_per_s, decay_rate_std_per_s : float
        :math:`\\alpha = 1/\\tau` and its uncertainty [1/s].
    amplitude, amplitude_std : float
        A, the amplitude at the window's start, and its uncertainty [signal unit].
    phase_rad : float
        :math:`\\varphi` at the window's start [rad].
    """

    period_s: float
    period_std_s: float
    damping_ratio: float
    damping_ratio_std: float
    decay_rate_per_s: float
    decay_rate_std_per_s: float
    amplitude: float
    amplitude_std: float
    phase_rad: float

    @property
    def decay_time_s(self) -> float:
        """Decay time constant :math:`\\tau = 1/\\alpha` [s]; infinite for no decay, negative
        for a growing oscillation."""
        return 1.0 / self.decay_rate_per_s if self.decay_rate_per_s != 0 else float("inf")

    @property
    def decay_time_std_s(self) -> float:
        """One-sigma uncertainty of the decay time constant [s] (first order)."""
        a = self.decay_rate_per_s
        return self.decay_rate_std_per_s / a**2 if a != 0 else float("inf")


@dataclass(frozen=True)
class FreeOscillation:
    """A free oscillation's fit: its modes, strongest first, on a linear drift.

    The period, damping and amplitude attributes are those of the strongest mode (the largest
    RMS over the window); ``modes`` holds them all.

    Attributes
    ----------
    modes : tuple of OscillationMode
        The fitted modes, strongest first.
    offset, drift_per_s : float
        ``c0`` at the window's start [signal unit] and ``c1`` [signal unit/s].
    rms_residual : float
        RMS of the signal about the fit [signal unit].
    residual_lag1 : float
        The residual's lag-1 autocorrelation, which inflated the uncertainties [-].
    n_points : int
        Samples fitted.
    n_effective : float
        Their worth as independent samples [-].
    duration_s : float
        Length of the window [s].
    basis : str
        What was fitted.
    """

    modes: tuple[OscillationMode, ...]
    offset: float
    drift_per_s: float
    rms_residual: float
    residual_lag1: float
    n_points: int
    n_effective: float
    duration_s: float
    basis: str

    @property
    def period_s(self) -> float:
        return self.modes[0].period_s

    @property
    def period_std_s(self) -> float:
        return self.modes[0].period_std_s

    @property
    def damping_ratio(self) -> float:
        return self.modes[0].damping_ratio

    @property
    def damping_ratio_std(self) -> float:
        return self.modes[0].damping_ratio_std

    @property
    def decay_time_s(self) -> float:
        return self.modes[0].decay_time_s

    @property
    def decay_time_std_s(self) -> float:
        return self.modes[0].decay_time_std_s

    @property
    def amplitude(self) -> float:
        return self.modes[0].amplitude

    @property
    def amplitude_std(self) -> float:
        return self.modes[0].amplitude_std


def _oscillation_model(p: np.ndarray, tau: np.ndarray, n_modes: int) -> np.ndarray:
    y = p[0] + p[1] * tau
    for k in range(n_modes):
        a, b, alpha, omega = p[2 + 4 * k: 6 + 4 * k]
        y = y + np.exp(-alpha * tau) * (a * np.cos(omega * tau) + b * np.sin(omega * tau))
    return y


def _oscillation_jacobian(p: np.ndarray, tau: np.ndarray, n_modes: int) -> np.ndarray:
    j = np.empty((tau.size, p.size))
    j[:, 0] = 1.0
    j[:, 1] = tau
    for k in range(n_modes):
        a, b, alpha, omega = p[2 + 4 * k: 6 + 4 * k]
        e = np.exp(-alpha * tau)
        c, s = np.cos(omega * tau), np.sin(omega * tau)
        j[:, 2 + 4 * k] = e * c
        j[:, 3 + 4 * k] = e * s
        j[:, 4 + 4 * k] = -tau * e * (a * c + b * s)
        j[:, 5 + 4 * k] = tau * e * (b * c - a * s)
    return j


def _spectral_peaks_hz(tau: np.ndarray, y: np.ndarray, fs_hz: float) -> tuple[np.ndarray,
                                                                             np.ndarray]:
    """Local maxima of the detrended, Hann-windowed, zero-padded amplitude spectrum,
    highest first: ``(f_hz, amplitude)``."""
    d = y - np.polyval(np.polyfit(tau, y, 1), tau)
    n = d.size
    nfft = 1 << int(np.ceil(np.log2(16 * n)))
    spec = np.abs(np.fft.rfft(d * np.hanning(n), nfft))
    f = np.fft.rfftfreq(nfft, 1.0 / fs_hz)
    i = np.nonzero((spec[1:-1] > spec[:-2]) & (spec[1:-1] >= spec[2:]))[0] + 1
    order = np.argsort(spec[i])[::-1]
    return f[i[order]], spec[i[order]]


def free_oscillation(time_s, values, n_modes: int = 1, min_periods: float = 1.5,
                     min_amplitude_sigma: float = 5.0, period_guess_s=None,
                     basis: str | None = None) -> FreeOscillation:
    """Period and damping of a free oscillation on a slowly drifting mean.

    The surge tank's mass oscillation in the net head after a unit stops, say: a decaying
    sinusoid on a mean that drifts as the reservoir and the tail water settle. Fitted by
    nonlinear least squares (:func:`scipy.optimize.least_squares`),

    .. math:: y = c_0 + c_1 (t - t_0)
              + \\sum_k e^{-\\alpha_k (t - t_0)}
                \\left(a_k \\cos \\omega_k (t - t_0) + b_k \\sin \\omega_k (t - t_0)\\right)

    with :math:`t_0` the window's first sample, :math:`T_k = 2\\pi/\\omega_k`,
    :math:`\\tau_k = 1/\\alpha_k`, :math:`A_k = \\sqrt{a_k^2 + b_k^2}`. The starting
    frequencies are the highest peaks of the detrended signal's spectrum (zero-padded, Hann
    window), the starting decays the ratio of each mode's amplitude over the window's two
    halves. The uncertainties come from the Jacobian at the solution, inflated for the
    residual's lag-1 autocorrelation (:func:`effective_sample_size`): a second oscillation
    left in the residual makes it nearly 1 and the uncertainties large; fit it as a second
    mode (``n_modes=2``) instead.

    Parameters
    ----------
    time_s : array_like
        Sample times [s], strictly increasing and nearly uniform (the spectrum assumes it).
    values : array_like
        The signal, e.g. the net head [m].
    n_modes : int
        How many damped sinusoids to fit.
    min_periods : float
        Fewest periods of each mode the window must hold [-]: with less, period and damping
        are not told apart from the drift.
    min_amplitude_sigma : float
        Each mode's amplitude must exceed this many of its standard errors, or it does not
        stand above the noise [-].
    period_guess_s : float or sequence of float, optional
        Starting periods [s], one per mode, instead of the spectrum's peaks.
    basis : str, optional
        What was fitted, for the result's ``basis``.

    Returns
    -------
    FreeOscillation

    Raises
    ------
    ValueError
        When the window holds fewer than ``min_periods`` periods of a mode, when a mode does
        not stand above the noise, or on bad input (too few samples, lengths that differ).
    """
    from scipy.optimize import least_squares

    t = _check_time(time_s)
    y = _as_1d("values", values)
    _same_length(t, values=y)
    ok = np.isfinite(y)
    t, y = t[ok], y[ok]
    if n_modes < 1:
        raise ValueError(f"n_modes must be at least 1 (got {n_modes})")
    n_par = 2 + 4 * n_modes
    if y.size < 3 * n_par:
        raise ValueError(f"a free-oscillation fit with {n_modes} mode(s) needs at least "
                         f"{3 * n_par} finite samples (got {y.size})")
    tau = t - t[0]
    duration = float(tau[-1])
    dt = float(np.median(np.diff(t)))
    fs_hz = 1.0 / dt
    longest = duration / min_periods

    if period_guess_s is not None:
        guesses = np.atleast_1d(np.asarray(period_guess_s, dtype=float))
        if guesses.size != n_modes:
            raise ValueError(f"got {guesses.size} starting periods for {n_modes} mode(s)")
        f0 = 1.0 / guesses
    else:
        f_pk, _ = _spectral_peaks_hz(tau, y, fs_hz)
        if f_pk.size == 0:
            raise ValueError("no oscillation stands above the noise: the spectrum has no peak")
        if 1.0 / f_pk[0] > longest:
            raise ValueError(
                f"the window of {duration:.3g} s holds fewer periods of its strongest "
                f"oscillation than the {min_periods:g} needed (its spectrum peaks at "
                f"T ~ {1.0 / f_pk[0]:.3g} s)"
            )
        f_pk = f_pk[1.0 / f_pk <= longest]
        if f_pk.size < n_modes:
            raise ValueError(f"the spectrum has {f_pk.size} peak(s) with at least "
                             f"{min_periods:g} periods in the window; {n_modes} mode(s) asked")
        f0 = f_pk[:n_modes]
    omega0 = 2 * np.pi * f0

    # starting amplitudes and decays: the sinusoids at the starting frequencies fitted
    # linearly over each half of the window
    def linear_fit(m):
        cols = [np.ones(m.sum()), tau[m]]
        for w in omega0:
            cols += [np.cos(w * tau[m]), np.sin(w * tau[m])]
        c, *_ = np.linalg.lstsq(np.column_stack(cols), y[m], rcond=None)
        return c

    half = tau <= duration / 2
    whole, first, second = linear_fit(np.ones_like(half)), linear_fit(half), linear_fit(~half)
    p0 = [whole[0], whole[1]]
    for k, w in enumerate(omega0):
        a1 = np.hypot(*first[2 + 2 * k: 4 + 2 * k])
        a2 = np.hypot(*second[2 + 2 * k: 4 + 2 * k])
        alpha0 = np.log(a1 / a2) / (duration / 2) if a1 > 0 and a2 > 0 else 0.0
        alpha0 = float(np.clip(alpha0, -2.0 / duration, 10.0 / duration))
        # amplitude at the start from the whole window's mean amplitude and the decay
        x = alpha0 * duration
        mean_gain = (1 - np.exp(-x)) / x if abs(x) > 1e-9 else 1.0
        a, b = whole[2 + 2 * k: 4 + 2 * k] / mean_gain
        p0 += [a, b, alpha0, w]
    p0 = np.asarray(p0, dtype=float)

    lower = np.full(n_par, -np.inf)
    upper = np.full(n_par, np.inf)
    lower[4::4] = -5.0 / duration  # a growth of e^5 over the window at most
    lower[5::4] = 2 * np.pi / (10 * duration)
    upper[5::4] = np.pi * fs_hz  # Nyquist
    p0 = np.clip(p0, lower + 1e-12, upper - 1e-12)
    sol = least_squares(
        lambda p: _oscillation_model(p, tau, n_modes) - y, p0,
        jac=lambda p: _oscillation_jacobian(p, tau, n_modes),
        bounds=(lower, upper), x_scale="jac", method="trf",
    )
    p = sol.x
    r = y - _oscillation_model(p, tau, n_modes)
    cov, n_eff = _covariance(_oscillation_jacobian(p, tau, n_modes), r)
    rho = lag1_autocorrelation(r)

    modes = []
    for k in range(n_modes):
        i = 2 + 4 * k
        a, b, alpha, omega = p[i: i + 4]
        c = cov[i: i + 4, i: i + 4]
        period = 2 * np.pi / omega
        if duration / period < min_periods:
            raise ValueError(
                f"the window of {duration:.3g} s holds {duration / period:.2g} periods of "
                f"mode {k + 1} (T = {period:.3g} s), fewer than the {min_periods:g} needed"
            )
        amp = float(np.hypot(a, b))
        g_amp = np.array([a / amp, b / amp, 0, 0]) if amp > 0 else np.zeros(4)
        amp_std = float(np.sqrt(g_amp @ c @ g_amp))
        if not amp > min_amplitude_sigma * amp_std:
            hint = (f"; the residual's lag-1 autocorrelation is {rho:.3f}: another oscillation "
                    "left in it? fit more modes" if rho > 0.95 else "")
            raise ValueError(
                f"no oscillation stands above the noise: mode {k + 1}'s amplitude {amp:.3g} "
                f"is under {min_amplitude_sigma:g} standard errors ({amp_std:.3g}) "
                f"(T ~ {period:.3g} s, residual RMS {np.sqrt(np.mean(r**2)):.3g}){hint}"
            )
        wn3 = (alpha**2 + omega**2) ** 1.5
        zeta = alpha / np.sqrt(alpha**2 + omega**2)
        g_zeta = np.array([0, 0, omega**2 / wn3, -alpha * omega / wn3])
        rms = float(np.sqrt(np.mean(
            (np.exp(-alpha * tau) * (a * np.cos(omega * tau) + b * np.sin(omega * tau))) ** 2)))
        modes.append((rms, OscillationMode(
            period_s=float(period),
            period_std_s=float(2 * np.pi * np.sqrt(c[3, 3]) / omega**2),
            damping_ratio=float(zeta),
            damping_ratio_std=float(np.sqrt(g_zeta @ c @ g_zeta)),
            decay_rate_per_s=float(alpha),
            decay_rate_std_per_s=float(np.sqrt(c[2, 2])),
            amplitude=amp,
            amplitude_std=amp_std,
            phase_rad=float(np.arctan2(-b, a)),
        )))
    modes.sort(key=lambda m: -m[0])
    return FreeOscillation(
        modes=tuple(m for _, m in modes),
        offset=float(p[0]),
        drift_per_s=float(p[1]),
        rms_residual=float(np.sqrt(np.mean(r**2))),
        residual_lag1=rho,
        n_points=int(y.size),
        n_effective=float(n_eff),
        duration_s=duration,
        basis=basis if basis is not None else
        f"{y.size} samples over {duration:.4g} s, {n_modes} damped mode(s) on a linear drift",
    )


# ----------------------------------------------------------------- characteristic of a ramp


@dataclass(frozen=True)
class RampCharacteristic:
    """Flow-vs-stroke and power-vs-flow as binned means of a slow ramp (per unit).

    Row ``i`` is one bin of the stroke: ``(stroke_pu[i], flow_pu[i], power_pu[i])``, so the
    rows give Q(G) and, read as ``(flow_pu, power_pu)``, P(Q).

    Attributes
    ----------
    stroke_pu : numpy.ndarray
        Mean stroke of the samples in each bin [pu].
    flow_pu, power_pu : numpy.ndarray
        Mean flow and power in each bin [pu] (the value of a straight line through the bin's
        samples at its mean stroke).
    flow_spread_pu, power_spread_pu : numpy.ndarray
        Standard deviation of the samples about that straight line [pu]: the scatter about the
        characteristic, not its rise across the bin.
    n_samples : numpy.ndarray
        Samples in each bin.
    n_points : int
        Samples used in all.
    basis : str
        What the table was computed on.
    """

    stroke_pu: np.ndarray
    flow_pu: np.ndarray
    flow_spread_pu: np.ndarray
    power_pu: np.ndarray
    power_spread_pu: np.ndarray
    n_samples: np.ndarray
    n_points: int
    basis: str

    @property
    def rising(self) -> bool:
        """Whether flow and power rise strictly from row to row, as a plan's table must."""
        return bool(np.all(np.diff(self.flow_pu) > 0) and np.all(np.diff(self.power_pu) > 0))

    def as_table(self, rated_flow_m3s: float, rated_power_mw: float) -> dict[str, list[float]]:
        """The rows as a plan's table characteristic
        (:class:`campaign.plan.schema.unit.TableCharacteristics`): ``stroke_pct``,
        ``flow_m3s`` and ``power_mw`` from the per-unit bases given [m3/s, MW]."""
        return {
            "stroke_pct": (100.0 * self.stroke_pu).tolist(),
            "flow_m3s": (rated_flow_m3s * self.flow_pu).tolist(),
            "power_mw": (rated_power_mw * self.power_pu).tolist(),
        }


def characteristic_from_ramp(gate_pu, flow_pu, power_pu, n_bins: int = 15,
                             min_samples: int = 3, head_pu=None,
                             basis: str | None = None) -> RampCharacteristic:
    """Flow-vs-stroke and power-vs-flow tables from a slow ramp's samples (per unit).

    The stroke range the samples cover is cut into ``n_bins`` bins of equal width; each bin
    with at least ``min_samples`` finite samples gives one row: the mean stroke, flow and
    power, and the spread of flow and power about a straight line through the bin's samples.

    The table is quasi-static only if the ramp is slow relative to the water's dynamics:
    during a ramp the head, and so the flow and the power, lag the gate by the water's
    inertia (water starting time, surge tank) and a faster ramp bends the table towards the
    ramp's direction. Keep the ramp's time across a bin many water starting times long, or
    compare a ramp up with a ramp down: their difference is the dynamic error (hysteresis in
    the servomotor's linkage adds to it). Bins are over the stroke only; samples of a ramp
    up and down fall in the same bins and are averaged.

    Parameters
    ----------
    gate_pu : array_like
        Servomotor stroke (gate opening) [pu of the stroke calibration, 0 closed, 1 open].
    flow_pu : array_like
        Turbine flow [pu of the caller's base, e.g. the rated flow].
    power_pu : array_like
        Turbine (or generator) power [pu of the caller's base].
    n_bins : int
        Bins over the stroke range covered.
    min_samples : int
        Fewest samples for a bin to give a row.
    head_pu : array_like, optional
        Net head at each sample [pu of the rated head]. When given, the flow is scaled to
        rated head as :math:`q/\\sqrt{h}` and the power as :math:`p/h^{3/2}` (a Francis
        turbine at constant speed, the classical similarity), so that the table is at rated
        head as a plan's is.
    basis : str, optional
        What the samples are, for the result's ``basis``.

    Returns
    -------
    RampCharacteristic

    Raises
    ------
    ValueError
        On arrays of different lengths, fewer than 2 bins, a stroke that does not move, or
        fewer than 3 bins with enough samples.
    """
    g = _as_1d("gate_pu", gate_pu)
    q = _as_1d("flow_pu", flow_pu)
    p = _as_1d("power_pu", power_pu)
    for name, v in (("flow_pu", q), ("power_pu", p)):
        if v.size != g.size:
            raise ValueError(f"{name} has {v.size} samples but gate_pu has {g.size}")
    if head_pu is not None:
        h = _as_1d("head_pu", head_pu)
        if h.size != g.size:
            raise ValueError(f"head_pu has {h.size} samples but gate_pu has {g.size}")
        with np.errstate(invalid="ignore", divide="ignore"):
            h = np.where(h > 0, h, np.nan)
            q, p = q / np.sqrt(h), p / h**1.5
    if n_bins < 2:
        raise ValueError(f"n_bins must be at least 2 (got {n_bins})")
    ok = np.isfinite(g) & np.isfinite(q) & np.isfinite(p)
    g, q, p = g[ok], q[ok], p[ok]
    if g.size == 0 or np.ptp(g) <= 0:
        raise ValueError("the stroke does not move: a ramp's characteristic needs a ramp")
    edges = np.linspace(g.min(), g.max(), n_bins + 1)
    idx = np.clip(np.searchsorted(edges, g, side="right") - 1, 0, n_bins - 1)
    rows = []
    for b in range(n_bins):
        m = idx == b
        if m.sum() < max(min_samples, 1):
            continue
        gb, qb, pb = g[m], q[m], p[m]
        x = gb - gb.mean()
        sxx = float(np.dot(x, x))

        def spread(v, x=x, sxx=sxx):
            r = v - v.mean()
            if sxx > 0:
                r = r - x * (np.dot(x, r) / sxx)
            dof = max(v.size - (2 if sxx > 0 else 1), 1)
            return float(np.sqrt(np.dot(r, r) / dof))

        rows.append((gb.mean(), qb.mean(), spread(qb), pb.mean(), spread(pb), int(m.sum())))
    if len(rows) < 3:
        raise ValueError(f"only {len(rows)} of {n_bins} stroke bins hold {min_samples} samples "
                         "or more; a table needs at least 3 rows")
    a = np.asarray(rows)
    return RampCharacteristic(
        stroke_pu=a[:, 0], flow_pu=a[:, 1], flow_spread_pu=a[:, 2], power_pu=a[:, 3],
        power_spread_pu=a[:, 4], n_samples=a[:, 5].astype(int), n_points=int(a[:, 5].sum()),
        basis=basis if basis is not None else
        f"{int(a[:, 5].sum())} ramp samples in {len(rows)} stroke bins "
        f"{edges[0]:.3g}-{edges[-1]:.3g} pu" + (", scaled to rated head" if head_pu is not None
                                                 else ""),
    )


# ----------------------------------------------------------------- droop on the grid


@dataclass(frozen=True)
class AmbientDroop:
    """The effective permanent droop from the ambient frequency (per unit).

    Attributes
    ----------
    droop_pu, droop_std_pu : float
        :math:`R = -1/b` and its one-sigma uncertainty [pu/pu]; meaningful only for a
        negative slope well away from zero (see ``correlation``).
    slope, slope_std : float
        :math:`b`, the power's change per frequency deviation, and its uncertainty [pu/pu].
    correlation : float
        Pearson's r between the averaged power and frequency [-]: near -1 where the frequency
        drives the power, near 0 where it barely moves.
    frequency_std_pu : float
        Standard deviation of the averaged frequency deviation [pu]: how much it moved.
    averaging_s : float
        The averaging time [s].
    n_points : int
        Averaged points regressed.
    n_effective : float
        Their worth as independent points [-].
    basis : str
        What was regressed.
    """

    droop_pu: float
    droop_std_pu: float
    slope: float
    slope_std: float
    correlation: float
    frequency_std_pu: float
    averaging_s: float
    n_points: int
    n_effective: float
    basis: str


def droop_from_ambient(time_s, freq_dev_pu, power_pu, averaging_s: float = 60.0,
                       detrend: bool = False, basis: str | None = None) -> AmbientDroop:
    """Effective permanent droop of a unit on the grid from its response to the ambient
    frequency.

    Both signals are averaged over consecutive blocks of ``averaging_s`` seconds, longer than
    the governor's and the water's dynamics, and the averaged power regressed on the averaged
    frequency deviation:

    .. math:: \\bar p = p_0 + b\\,\\Delta \\bar f, \\qquad R = -1/b

    with :math:`\\sigma_R = \\sigma_b / b^2`, and the standard error of :math:`b` inflated for
    the residual's lag-1 autocorrelation (:func:`effective_sample_size`).

    What biases it:

    - a set-point change (or a load controller, an AGC signal) during the window moves the
      power without the frequency: keep the window inside one set point, or ``detrend`` a
      slow ramp of the set point;
    - the governor's and the water's lag: the slope is the real part of the response averaged
      over the frequencies that pass the averaging, smaller than the static gain by about
      :math:`(\\omega T)^2` for a first-order lag ``T`` (a few per cent for ``T`` = 5 s and
      60 s blocks on a grid frequency correlated over minutes): averaging longer reduces it;
    - a dead band, a power limit or a gate at its stop: the power does not follow small or
      large deviations; the effective droop then is not the setting;
    - noise in the frequency measurement, which the averaging mostly removes, flattens the
      slope (a larger droop).

    Check ``correlation`` and ``frequency_std_pu`` before trusting the droop: where the
    frequency barely moves, the slope is noise.

    Parameters
    ----------
    time_s : array_like
        Sample times [s], strictly increasing.
    freq_dev_pu : array_like
        Frequency deviation from nominal [pu of the nominal frequency].
    power_pu : array_like
        The unit's power [pu of its rated power].
    averaging_s : float
        Length of the averaging blocks [s].
    detrend : bool
        Also fit a linear trend in time, which absorbs a slow drift of the set point (and
        takes the frequency's own trend with it).
    basis : str, optional
        What was regressed, for the result's ``basis``.

    Returns
    -------
    AmbientDroop

    Raises
    ------
    ValueError
        On bad input, fewer than 4 complete blocks, or a frequency that does not move at all.
    """
    t = _check_time(time_s)
    f = _as_1d("freq_dev_pu", freq_dev_pu)
    p = _as_1d("power_pu", power_pu)
    _same_length(t, freq_dev_pu=f, power_pu=p)
    if not averaging_s > 0:
        raise ValueError(f"averaging_s must be positive (got {averaging_s:g} s)")
    dt = float(np.median(np.diff(t)))
    block = np.floor((t - t[0] + 0.5 * dt) / averaging_s).astype(int)
    ok = np.isfinite(f) & np.isfinite(p)
    nb = int(block.max()) + 1
    counts = np.bincount(block[ok], minlength=nb)
    full = counts >= 0.9 * averaging_s / dt
    fb = np.bincount(block[ok], weights=f[ok], minlength=nb)[full] / counts[full]
    pb = np.bincount(block[ok], weights=p[ok], minlength=nb)[full] / counts[full]
    tb = np.bincount(block[ok], weights=t[ok], minlength=nb)[full] / counts[full]
    n = int(full.sum())
    n_par = 3 if detrend else 2
    if n < n_par + 2:
        raise ValueError(f"got {n} complete {averaging_s:g} s blocks; the droop's regression "
                         f"needs at least {n_par + 2} (a record of {t[-1] - t[0]:.4g} s)")
    if np.ptp(fb) <= 0:
        raise ValueError("the averaged frequency does not move: no droop can be regressed")
    cols = [np.ones(n), fb - fb.mean()]
    if detrend:
        cols.append(tb - tb.mean())
    x = np.column_stack(cols)
    beta, *_ = np.linalg.lstsq(x, pb, rcond=None)
    r = pb - x @ beta
    cov, n_eff = _covariance(x, r)
    slope, slope_std = float(beta[1]), float(np.sqrt(cov[1, 1]))
    if detrend:  # the correlation of what is left once the trend is out of both
        xt = np.column_stack([np.ones(n), tb - tb.mean()])
        fr = fb - xt @ np.linalg.lstsq(xt, fb, rcond=None)[0]
        pr = pb - xt @ np.linalg.lstsq(xt, pb, rcond=None)[0]
    else:
        fr, pr = fb - fb.mean(), pb - pb.mean()
    den = float(np.sqrt(np.dot(fr, fr) * np.dot(pr, pr)))
    corr = float(np.dot(fr, pr) / den) if den > 0 else 0.0
    droop = -1.0 / slope if slope != 0 else float("inf")
    return AmbientDroop(
        droop_pu=float(droop),
        droop_std_pu=float(slope_std / slope**2) if slope != 0 else float("inf"),
        slope=slope,
        slope_std=slope_std,
        correlation=corr,
        frequency_std_pu=float(np.std(fb)),
        averaging_s=float(averaging_s),
        n_points=n,
        n_effective=float(n_eff),
        basis=basis if basis is not None else
        f"{n} blocks of {averaging_s:g} s over {t[-1] - t[0]:.4g} s"
        + (", linear trend removed" if detrend else ""),
    )


# ----------------------------------------------------------------- clipped sensors


class ClippedStretch(NamedTuple):
    """A run of samples where a sensor sits at a limit of its range."""

    first_index: int
    last_index: int
    level: float
    """The run's median reading [signal unit]."""


def clipped_stretches(values, low: float | None = None, high: float | None = None,
                      min_samples: int = 5, tolerance: float | None = None,
                      ) -> list[ClippedStretch]:
    """Runs where a sensor reads a constant limit of its range, and so measures nothing.

    A speed sensor clipped to 370-380 rpm reads 370.00 at standstill and 379.99 at
    overspeed: runs of at least ``min_samples`` consecutive samples within ``tolerance`` of
    the low or the high limit. The limits are ``low`` and ``high`` when given (the sensor's
    range), else the signal's own minimum and maximum. A signal that only passes through its
    extreme (a peak, a noisy plateau whose lowest sample is one of many) gives no run; a flat
    stretch anywhere inside the range is not at a limit. But a physical stop reads as flat
    at the signal's extreme too (a closed gate at its closed position): where the sensor's
    range is known, pass it as ``low``/``high`` so that only those levels count.

    Parameters
    ----------
    values : array_like
        The signal [engineering unit].
    low, high : float, optional
        The sensor's range [signal unit]; by default the signal's minimum and maximum.
    min_samples : int
        Fewest consecutive samples at a limit that make a run.
    tolerance : float, optional
        How close to the limit a reading counts as at it [signal unit]; by default
        2e-4 of the signal's span (max - min).

    Returns
    -------
    list of ClippedStretch
        ``(first_index, last_index, level)``, in index order; empty for a constant signal
        (it has no range to be clipped to).

    Raises
    ------
    ValueError
        If ``min_samples`` is under 2 or ``tolerance`` is negative.
    """
    y = _as_1d("values", values)
    if min_samples < 2:
        raise ValueError(f"min_samples must be at least 2 (got {min_samples})")
    if tolerance is not None and not tolerance >= 0:
        raise ValueError(f"tolerance must be zero or positive (got {tolerance:g})")
    finite = np.isfinite(y)
    if not finite.any():
        return []
    lo_y, hi_y = float(np.min(y[finite])), float(np.max(y[finite]))
    span = hi_y - lo_y
    if span <= 0:
        return []
    tol = 2e-4 * span if tolerance is None else float(tolerance)
    out: list[ClippedStretch] = []
    for level in {lo_y if low is None else float(low), hi_y if high is None else float(high)}:
        with np.errstate(invalid="ignore"):
            at = finite & (np.abs(y - level) <= tol)
        if at.all():
            continue
        edges = np.diff(np.concatenate([[0], at.astype(np.int8), [0]]))
        starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1
        for a, b in zip(starts, ends, strict=True):
            if b - a + 1 >= min_samples:
                out.append(ClippedStretch(int(a), int(b), float(np.median(y[a: b + 1]))))
    out.sort()
    return out


def clipped_mask(values, low: float | None = None, high: float | None = None,
                 min_samples: int = 5, tolerance: float | None = None) -> np.ndarray:
    """True for the samples of :func:`clipped_stretches` (same arguments)."""
    y = _as_1d("values", values)
    m = np.zeros(y.size, dtype=bool)
    for a, b, _ in clipped_stretches(y, low, high, min_samples, tolerance):
        m[a: b + 1] = True
    return m
