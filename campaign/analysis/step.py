"""Step-response figures, the water hammer and the droop check (methodology, Tests #1 and #4).

All figures are measured on the unfiltered signals. The level before the disturbance is the
mean over the pre-disturbance window, the final level the mean over the last seconds, and
"movement" means leaving the pre-disturbance level by more than the noise (a multiple of
the pre-disturbance standard deviation, with a floor relative to the step).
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


@dataclass(frozen=True)
class StepFigures:
    """Figures of a step response (signal units, seconds)."""

    initial: float
    final: float
    change: float
    dead_time_s: float
    rise_time_s: float
    overshoot_pct: float
    settling_time_s: float
    peak: float
    peak_time_s: float


def step_figures(time_s, values, start_s, settling_band=0.05, noise_factor=5.0) -> StepFigures:
    """Dead time, 10-90 % rise time, overshoot, settling time and steady-state change.

    Parameters
    ----------
    settling_band : float
        Settling band as a fraction of the change (5 % by default), widened to the noise.

    Notes
    -----
    Rise and settling times are counted from the disturbance; the overshoot is the peak
    beyond the final level in percent of the change; the peak is the extreme in the
    direction of the change.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    lv = levels(t, y, start_s)
    change = lv.change
    after = t >= start_s
    ta, ya = t[after], y[after]
    dt = dead_time_s(t, y, start_s, noise_factor=noise_factor)
    if abs(change) <= movement_threshold(lv, noise_factor, 0.0) or ta.size < 2:
        nan = float("nan")
        return StepFigures(lv.initial, lv.final, change, dt, nan, nan, nan, nan, nan)
    frac = (ya - lv.initial) / change
    i10 = np.argmax(frac >= 0.1)
    i90 = np.argmax(frac >= 0.9)
    rise = float(ta[i90] - ta[i10]) if frac.max() >= 0.9 else float("nan")
    ipk = int(np.argmax(frac))
    # beyond the final level by more than the noise
    overshoot = max(0.0, float(frac[ipk] - 1.0) - 3 * lv.noise_std / abs(change)) * 100.0
    band = max(settling_band * abs(change), 3 * lv.noise_std)
    outside = np.nonzero(np.abs(ya - lv.final) > band)[0]
    if outside.size == 0:
        settle = 0.0
    elif outside[-1] + 1 < ta.size:
        settle = float(ta[outside[-1] + 1] - start_s)
    else:
        settle = float("nan")
    return StepFigures(lv.initial, lv.final, change, dt, rise, overshoot, settle,
                       float(ya[ipk]), float(ta[ipk] - start_s))


def immediate_jump(time_s, values, start_s, window_s=0.1) -> float:
    """The jump of a signal at the disturbance: its extreme departure within ``window_s``.

    The PID output's proportional (and derivative) kick at a frequency step, signed.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    lv = levels(t, y, start_s)
    m = (t >= start_s) & (t <= start_s + window_s)
    if not m.any():
        return float("nan")
    dev = y[m] - lv.initial
    return float(dev[np.argmax(np.abs(dev))])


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


def water_hammer(time_s, power_pu, gate_pu, start_s, window_s=None) -> WaterHammer:
    """Measure the water hammer on a power trace after a gate movement.

    The gate's direction is the sign of its change; the window is the first
    ``window_s`` seconds after the gate starts to move (default: until the power crosses
    back to its initial level, at most 20 s).
    """
    t = np.asarray(time_s, dtype=float)
    p = np.asarray(power_pu, dtype=float)
    g = np.asarray(gate_pu, dtype=float)
    lg = levels(t, g, start_s)
    lp = levels(t, p, start_s)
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
