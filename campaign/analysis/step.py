"""Step-response figures, the water hammer and the droop check (methodology, Tests #1 and #4).

The figures are measured on the unfiltered signals, but for two on a noisy trace (a bench
recording): the settling time and the end of the water hammer look for the last sample
outside a band or the first beyond a level, which noise meets by chance, and are found on
the trace averaged over 0.2 s (:func:`smoothed`). The level before the disturbance is the
mean over the pre-disturbance window, the final level the mean over the last seconds, and
"movement" means leaving the pre-disturbance level by more than the noise (a multiple of
the pre-disturbance standard deviation, with a floor relative to the step).

The figures mean what a test engineer means by them: the overshoot is relative to the final
change, for a response that goes to a new level, and an excursion (a dip that recovers) is
given by its peak deviation instead (:func:`step_figures`); a response settles only when it
stays in its band :data:`SETTLING_HOLD_S` before the record ends; a delay is never negative
(:func:`delay_after_s`); a jump within the resolution is none (:func:`immediate_jump`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Levels:
    """Pre-disturbance and final levels of a signal."""

    initial: float
    final: float
    noise_std: float

    @property
    def change(self) -> float:
        return self.final - self.initial


def levels(time_s, values, start_s, pre_window_s=5.0, final_window_s=5.0) -> Levels:
    """Mean level before ``start_s`` and over the last ``final_window_s`` seconds.

    Parameters
    ----------
    time_s, values : array_like
        The trace.
    start_s : float
        Disturbance instant [s].
    pre_window_s, final_window_s : float
        Averaging windows [s]; the pre-disturbance one is cut to what the record has.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    pre = (t < start_s) & (t >= start_s - pre_window_s)
    if not pre.any():
        pre = t <= t[0]
    end = t >= t[-1] - final_window_s
    noise = float(np.std(y[pre])) if pre.sum() > 2 else 0.0
    return Levels(float(np.mean(y[pre])), float(np.mean(y[end])), noise)


def movement_threshold(lv: Levels, noise_factor=5.0, relative_floor=0.02) -> float:
    """Smallest departure from the initial level that counts as movement [signal unit]."""
    return max(noise_factor * lv.noise_std, relative_floor * abs(lv.change), 1e-9)


def dead_time_s(time_s, values, start_s, reference_s=None, noise_factor=5.0, relative_floor=0.02):
    """Time from ``reference_s`` (default: the disturbance) to the first movement [s].

    NaN if the signal never leaves its initial level.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    lv = levels(t, y, start_s)
    thr = movement_threshold(lv, noise_factor, relative_floor)
    after = t >= start_s
    moved = after & (np.abs(y - lv.initial) > thr)
    if not moved.any():
        return float("nan")
    ref = start_s if reference_s is None else reference_s
    return float(t[np.argmax(moved)] - ref)


EXCURSION_RATIO = 2.0
"""A response whose largest departure from its initial level exceeds this many times its final
change is a transient excursion (the island frequency's dip after a load step, which the
droop leaves a small final deviation), not a response going to a new level: its overshoot,
relative to the final change, would read hundreds of per cent and mean nothing."""

SETTLING_HOLD_S = 10.0
"""A response has settled when it stays in its settling band for at least this long [s]
before the record ends; otherwise it is "not settled within the record"."""


@dataclass(frozen=True)
class StepFigures:
    """Figures of a step response (signal units, seconds).

    Attributes
    ----------
    initial, final, change : float
        Levels before the disturbance and at the end, and their difference.
    dead_time_s : float
        From the disturbance to the first movement beyond the noise [s].
    rise_time_s : float
        10-90 % of the change [s]; NaN for an excursion or when 90 % is never reached.
    overshoot_pct : float
        The peak beyond the final level in per cent of the change, for a response that goes
        to a new level; NaN for an excursion (see ``peak_deviation``).
    settling_time_s : float
        From the disturbance into the settling band for good [s]; NaN when not settled
        (``settled`` False) or not computed.
    peak, peak_time_s : float
        The extreme in the direction of the change, and when [s from the disturbance].
    response : str
        ``"level"`` (goes to a new level), ``"excursion"`` (departs and comes back near its
        start: its figure is the peak deviation) or ``"none"`` (no movement beyond the
        noise).
    peak_deviation, peak_deviation_time_s : float
        The largest departure from the initial level, signed (the nadir of a dip), and when
        [s from the disturbance].
    settled : bool or None
        Whether the response stayed in its band for :data:`SETTLING_HOLD_S` before the
        record's end (None: not computed).
    """

    initial: float
    final: float
    change: float
    dead_time_s: float
    rise_time_s: float
    overshoot_pct: float
    settling_time_s: float
    peak: float
    peak_time_s: float
    response: str = "level"
    peak_deviation: float = float("nan")
    peak_deviation_time_s: float = float("nan")
    settled: bool | None = None


def smoothed(time_s, values, start_s, smooth_s=0.2):
    """A noisy signal averaged over ``smooth_s`` seconds (a centred moving average) with its
    levels, or the signal as it is when it has no noise before ``start_s`` (a simulation).

    Sample-by-sample tests against a band of a few noise deviations are met by chance by a
    noisy trace: the figures that look for the last sample outside a band (settling) or the
    first beyond a level (the end of a water hammer) look at the averaged trace.
    """
    from scipy.ndimage import uniform_filter1d

    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    lv = levels(t, y, start_s)
    if lv.noise_std > 1e-9 * max(1.0, abs(lv.initial)) and t.size > 2:
        n = int(round(smooth_s / float(np.median(np.diff(t)))))
        if n > 1:
            y = uniform_filter1d(y, size=n, mode="nearest")
            lv = levels(t, y, start_s)
    return y, lv


def settling_time_s(time_s, values, final, band, start_s, hold_s=SETTLING_HOLD_S) -> float:
    """From ``start_s`` until the signal enters ``final +- band`` for good [s].

    NaN ("not settled within the record") when the signal has not stayed in the band for at
    least ``hold_s`` seconds before the record's end.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    m = t >= start_s
    ta, ya = t[m], y[m]
    if ta.size == 0:
        return float("nan")
    outside = np.nonzero(np.abs(ya - final) > band)[0]
    if outside.size == 0:
        return 0.0
    if outside[-1] + 1 >= ta.size:
        return float("nan")
    enter = ta[outside[-1] + 1]
    if ta[-1] - enter < hold_s:
        return float("nan")
    return float(enter - start_s)


def step_figures(time_s, values, start_s, settling_band=0.05, noise_factor=5.0,
                 hold_s=SETTLING_HOLD_S) -> StepFigures:
    """Dead time, 10-90 % rise time, overshoot, settling time and steady-state change.

    Parameters
    ----------
    settling_band : float
        Settling band as a fraction of the change (5 % by default), widened to the noise; of
        the peak deviation for an excursion.
    hold_s : float
        How long the signal must stay in the band before the record ends to count as
        settled [s].

    Notes
    -----
    Rise and settling times are counted from the disturbance. For a response that goes to a
    new level the overshoot is the peak beyond the final level in per cent of the change
    (the peak is the extreme in the direction of the change). A response whose largest
    departure from its initial level is more than :data:`EXCURSION_RATIO` times its change
    is an excursion: its figures are the peak deviation (nadir) and its time; overshoot and
    rise time are not defined (NaN), and it settles into a band of ``settling_band`` of the
    peak deviation around its final level.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    lv = levels(t, y, start_s)
    change = lv.change
    after = t >= start_s
    ta, ya = t[after], y[after]
    nan = float("nan")
    dt = dead_time_s(t, y, start_s, noise_factor=noise_factor)
    if ta.size < 2:
        return StepFigures(lv.initial, lv.final, change, dt, nan, nan, nan, nan, nan, "none")
    dev = ya - lv.initial
    ipd = int(np.argmax(np.abs(dev)))
    peak_dev, peak_dev_t = float(dev[ipd]), float(ta[ipd] - start_s)
    moves = movement_threshold(lv, noise_factor, 0.0)
    if abs(peak_dev) <= moves:  # nothing beyond the noise
        return StepFigures(lv.initial, lv.final, change, dt, nan, nan, nan, nan, nan, "none")
    ys, ls = smoothed(t, y, start_s)  # settling is judged on the averaged trace
    if abs(change) <= moves or abs(peak_dev) > EXCURSION_RATIO * abs(change):
        band = max(settling_band * abs(peak_dev), 3 * ls.noise_std)
        settle = settling_time_s(t, ys, ls.final, band, start_s, hold_s)
        return StepFigures(lv.initial, lv.final, change, dt, nan, nan, settle, nan, nan,
                           "excursion", peak_dev, peak_dev_t, bool(np.isfinite(settle)))
    frac = dev / change
    i10 = np.argmax(frac >= 0.1)
    i90 = np.argmax(frac >= 0.9)
    rise = float(ta[i90] - ta[i10]) if frac.max() >= 0.9 else nan
    ipk = int(np.argmax(frac))
    # beyond the final level by more than the noise; float noise is no overshoot
    overshoot = max(0.0, float(frac[ipk] - 1.0) - 3 * lv.noise_std / abs(change)) * 100.0
    if overshoot < 1e-6:
        overshoot = 0.0
    band = max(settling_band * abs(change), 3 * ls.noise_std)
    settle = settling_time_s(t, ys, ls.final, band, start_s, hold_s)
    return StepFigures(lv.initial, lv.final, change, dt, rise, overshoot, settle,
                       float(ya[ipk]), float(ta[ipk] - start_s), "level", peak_dev, peak_dev_t,
                       bool(np.isfinite(settle)))


JUMP_RESOLUTION_PU = 2e-4
"""The smallest PID output jump reported [pu] (0.02 % of its range), above the noise too:
a smaller departure within the jump's window is drift or noise, and reads "none"."""


def immediate_jump(time_s, values, start_s, window_s=0.1, resolution_pu=JUMP_RESOLUTION_PU,
                   noise_factor=5.0) -> float:
    """The jump of a signal at the disturbance: its extreme departure within ``window_s``.

    The PID output's proportional (and derivative) kick at a frequency step, signed [pu];
    0.0 when the departure is within the resolution (``resolution_pu``, or
    ``noise_factor`` times the noise before the disturbance): no jump.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    lv = levels(t, y, start_s)
    m = (t >= start_s) & (t <= start_s + window_s)
    if not m.any():
        return float("nan")
    dev = y[m] - lv.initial
    jump = float(dev[np.argmax(np.abs(dev))])
    if abs(jump) <= max(resolution_pu, noise_factor * lv.noise_std):
        return 0.0
    return jump


def half_change_time_s(time_s, values, start_s) -> float:
    """When a signal first reaches half its final change [s from ``start_s``] (NaN if it
    does not change beyond the noise)."""
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    lv = levels(t, y, start_s)
    if abs(lv.change) <= movement_threshold(lv, 5.0, 0.0):
        return float("nan")
    m = t >= start_s
    frac = (y[m] - lv.initial) / lv.change
    reached = np.nonzero(frac >= 0.5)[0]
    return float(t[m][reached[0]] - start_s) if reached.size else float("nan")


def delay_after_s(time_s, leader, follower, start_s) -> float:
    """The delay of ``follower`` after ``leader``: the time between their reaching half
    their final changes [s]. NaN if either does not change, or if the follower gets there
    first (a delay is never negative).

    A gate-control ramp's delay between the gate and the power (methodology, section 6.3).
    """
    a = half_change_time_s(time_s, leader, start_s)
    b = half_change_time_s(time_s, follower, start_s)
    d = b - a
    return float(d) if np.isfinite(d) and d >= 0 else float("nan")


def rate_of_change_per_s(time_s, values, t_from_s, t_to_s) -> float:
    """Mean slope between two instants, by a least-squares line [unit/s]."""
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    m = (t >= t_from_s) & (t <= t_to_s)
    if m.sum() < 2:
        return float("nan")
    return float(np.polyfit(t[m], y[m], 1)[0])


def max_rate_per_s(time_s, values, start_s, smooth_s=0.2) -> float:
    """Largest slope after the disturbance, over ``smooth_s`` windows [unit/s] (signed).

    The gate's opening (or closing) speed.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    dt = float(np.median(np.diff(t)))
    n = max(1, int(round(smooth_s / dt)))
    after = np.nonzero(t >= start_s)[0]
    if after.size <= n:
        return float("nan")
    ya = y[max(after[0] - 1, 0):]
    slopes = (ya[n:] - ya[:-n]) / (n * dt)
    return float(slopes[np.argmax(np.abs(slopes))])


@dataclass(frozen=True)
class WaterHammer:
    """The initial power move against the gate.

    Attributes
    ----------
    depth_pu : float
        Largest power move against the gate's direction before the power follows it [pu]
        (negative when the gate opens); 0 if there is none.
    depth_pct_of_change : float
        The depth in percent of the power's final change.
    time_to_extreme_s : float
        From the disturbance to the extreme of the move [s].
    duration_s : float
        How long the power stays on the wrong side of its initial level [s].
    """

    depth_pu: float
    depth_pct_of_change: float
    time_to_extreme_s: float
    duration_s: float


def water_hammer(time_s, power_pu, gate_pu, start_s, window_s=None,
                 smooth_s=0.2) -> WaterHammer:
    """Measure the water hammer on a power trace after a gate movement.

    The gate's direction is the sign of its change; the window is the first
    ``window_s`` seconds after the gate starts to move (default: until the power crosses
    back to its initial level, at most 20 s).

    A noisy power (a bench recording, in open or closed loop) is first averaged over
    ``smooth_s`` seconds (a centred moving average): one noisy sample above the initial
    level must not end the move against the gate before it has begun. A clean trace (no
    noise before the disturbance) is measured as it is.
    """
    t = np.asarray(time_s, dtype=float)
    g = np.asarray(gate_pu, dtype=float)
    lg = levels(t, g, start_s)
    p, lp = smoothed(t, power_pu, start_s, smooth_s)
    direction = np.sign(lg.change) or np.sign(lp.change)
    if direction == 0:
        return WaterHammer(0.0, 0.0, float("nan"), 0.0)
    after = t >= start_s
    ta, pa = t[after], p[after]
    horizon = ta <= start_s + (window_s if window_s is not None else 20.0)
    against = -direction * (pa - lp.initial)  # positive when against the gate
    thr = 3 * lp.noise_std
    # the move against the gate ends when the power crosses back to its initial level
    i_back = np.nonzero((direction * (pa - lp.initial) > thr) & horizon)[0]
    end = i_back[0] if i_back.size else int(horizon.sum())
    if end == 0:
        return WaterHammer(0.0, 0.0, float("nan"), 0.0)
    seg = against[:end]
    k = int(np.argmax(seg))
    depth = float(seg[k])
    if depth <= thr:
        return WaterHammer(0.0, 0.0, float("nan"), 0.0)
    wrong = np.nonzero(seg > thr)[0]
    duration = float(ta[min(end, ta.size - 1)] - ta[wrong[0]])
    signed = -direction * depth
    pct = 100.0 * depth / abs(lp.change) if lp.change else float("nan")
    return WaterHammer(float(signed), float(pct), float(ta[k] - start_s), duration)


@dataclass(frozen=True)
class DroopCheck:
    """Steady-state frequency deviation against the feedback's change.

    ``measured_droop_pu = -delta_freq_pu / delta_feedback_pu``, to compare with the
    permanent droop setting.
    """

    delta_freq_pu: float
    delta_feedback_pu: float
    measured_droop_pu: float
    setting_pu: float

    @property
    def error_pu(self) -> float:
        return self.measured_droop_pu - self.setting_pu


def droop_check(delta_freq_pu: float, delta_feedback_pu: float, setting_pu: float) -> DroopCheck:
    """Compare a steady-state frequency-deviation change with the permanent droop."""
    measured = -delta_freq_pu / delta_feedback_pu if delta_feedback_pu else float("nan")
    return DroopCheck(delta_freq_pu, delta_feedback_pu, measured, setting_pu)
