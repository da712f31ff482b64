"""Finding the disturbance instant in a recording, and resampling onto the plan's grid.

Pure numerics on arrays; the callers name the file in their errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MAD_TO_SIGMA = 1.4826
"""Standard deviation of Gaussian noise per median absolute deviation."""


@dataclass(frozen=True)
class Departure:
    """Where a signal first leaves its initial level.

    Attributes
    ----------
    time_s : float
        Time of the first sample off the initial level [s, file time].
    index : int
        Its index (0-based).
    level : float
        Initial level (median of the baseline window), in the signal's unit.
    noise : float
        Noise of the baseline, ``1.4826 * MAD`` (0 for a clean signal).
    threshold : float
        Departure threshold used (``k * noise``, at least a small share of the range).
    """

    time_s: float
    index: int
    level: float
    noise: float
    threshold: float


def find_departure(
    time_s: np.ndarray,
    values: np.ndarray,
    baseline_s: float,
    k: float = 5.0,
    persist: int = 3,
) -> Departure | None:
    """First sample where a signal departs from its pre-disturbance level.

    The level and the noise are robust statistics of the first ``baseline_s`` seconds (at
    least 10 samples): the median and ``sigma = 1.4826 * MAD``. The departure is the first of
    ``persist`` consecutive samples farther than ``k * sigma`` from the level (the threshold is
    at least 1e-4 of the signal's range, for clean signals); then it is walked back while the
    earlier samples stay more than ``2 sigma`` off on the same side, which moves a ramp's or a
    sinus's detection back towards its true start. When the departure is clear of the noise
    (10 sigma, or a clean signal) and grows like a ramp, the line through the first two
    departed samples gives the start between samples: a ramp, sinus or sweep that starts
    from the level at ``t0`` is found at ``t0``, not one sample later; a step is found at its
    first sample.

    Returns None when the signal never departs.
    """
    t = np.asarray(time_s, dtype=float)
    x = np.asarray(values, dtype=float)
    n_base = max(10, int(np.searchsorted(t, t[0] + baseline_s)))
    n_base = min(n_base, max(2, x.size // 2))
    base = x[:n_base]
    level = float(np.median(base))
    sigma = MAD_TO_SIGMA * float(np.median(np.abs(base - level)))
    span = float(np.max(x) - np.min(x))
    if span == 0.0:
        return None
    threshold = max(k * sigma, 1e-4 * span)
    off = np.abs(x - level) > threshold
    persist = max(1, min(persist, x.size))
    run = np.convolve(off.astype(int), np.ones(persist, dtype=int), "valid") == persist
    hits = np.flatnonzero(run)
    if hits.size == 0:
        return None
    i = int(hits[0])
    if sigma > 0:
        sign = math.copysign(1.0, x[i] - level)
        while i > 0 and sign * (x[i - 1] - level) > 2.0 * sigma:
            i -= 1
    time = float(t[i])
    if 0 < i < x.size - 1:
        d0, d1 = x[i] - level, x[i + 1] - level
        slope = (d1 - d0) / (t[i + 1] - t[i])
        if abs(d0) >= 10.0 * sigma and slope * d0 > 0:
            # a ramp-like start (ramp, sinus, sweep): back to where the line meets the level
            # (not before the last sample on the level; half a step of slack for rounding)
            start = t[i] - d0 / slope
            if start >= t[i - 1] - 0.5 * (t[i] - t[i - 1]):
                time = float(max(start, t[i - 1]))
    return Departure(time_s=time, index=i, level=level, noise=sigma, threshold=threshold)


def plan_grid(duration_s: float, sample_rate_hz: float) -> np.ndarray:
    """The simulator's time grid ``arange(n) / rate``, ``n = floor(duration * rate) + 1`` [s]."""
    n = int(math.floor(duration_s * sample_rate_hz + 1e-9)) + 1
    return np.arange(n) / sample_rate_hz


def resample(time_s: np.ndarray, values: np.ndarray, grid_s: np.ndarray) -> np.ndarray:
    """Linear interpolation of ``values`` (on ``time_s``) onto ``grid_s``, held at the ends."""
    return np.interp(grid_s, time_s, values)
