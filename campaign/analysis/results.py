"""A test's actual results: every figure the methodology asks for, and the verdict of every
anticipated result of the plan.

Sinus and sweep responses are given against the frequency error, ``-freq_dev`` (the
governor's input: the PID output rises when the frequency falls).

:func:`analyse_test` works on ``time_s`` and per-unit signals, whether they come from the
simulator or from a bench recording, and returns a :class:`~.records.TestResult`;
:data:`METRICS` names what an anticipated result can check.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..procedures.registry import families
from . import frequency as fr
from . import step as st
from .records import Figures, Judgement, TestResult
from .scope import AT_FREQUENCY, POWER_SIGNALS, RESPONSE_SIGNALS, STEP_SIGNALS

# ----------------------------------------------------------------- per-family figures


def _pu(x: float) -> str:
    """A per-unit level in an observation's sentence, to 0.0001 pu, signed; what rounds to
    0 (float noise, an exact 0) reads "0", never "-0.0000" or "+0.0000". The report's tables
    use :func:`campaign.report.formatting.fmt_value`."""
    text = f"{x:+.4f}"
    return "0" if float(text) == 0.0 else text


def _step_family(t, s, test, plan, out, notes):
    start = test.start_s
    figures = {}
    for name in STEP_SIGNALS:
        if name in s:
            figures[name] = st.step_figures(t, s[name], start)
    out["step"] = figures
    if "pid_out" in s:
        jump = st.immediate_jump(t, s["pid_out"], start)
        out["pid_immediate_jump_pu"] = jump
        out["pid_rate_per_s"] = st.rate_of_change_per_s(t, s["pid_out"], start + 0.5, start + 5.0)
    gate_ramp = test.disturbance.kind == "gate_ramp"
    if "gate" in s:
        out["gate_max_rate_pu_per_s"] = st.max_rate_per_s(t, s["gate"], start)
        if "pid_out" in s and not gate_ramp:  # a gate-control ramp drives the gate, not the PID
            d_pid = st.dead_time_s(t, s["pid_out"], start)
            d_gate = st.dead_time_s(t, s["gate"], start)
            # the gate follows the PID output: a delay is never negative (the gate moving
            # first is no delay after the PID, and is not given)
            delay = d_gate - d_pid
            out["gate_delay_after_pid_s"] = delay if delay >= 0 else float("nan")
    hammers = {}
    if "gate" in s:
        for name in POWER_SIGNALS:
            if name in s:
                hammers[name] = st.water_hammer(t, s[name], s["gate"], start)
    out["water_hammer"] = hammers
    wh = hammers.get("TU_pelec") or hammers.get("pmec")
    if wh is not None and wh.depth_pu != 0.0:
        direction = "fell" if wh.depth_pu < 0 else "rose"
        notes.append(
            f"The power first {direction} by {abs(wh.depth_pu) * 100:.1f} % "
            f"({abs(wh.depth_pct_of_change):.0f} % of its final change) for {wh.duration_s:.1f} s "
            f"before following the gate: water hammer."
        )
    if "gate" in s and "TU_pelec" in s and gate_ramp:
        # the delay between the gate movement and the power variation (section 6.3): from
        # the gate's reaching half its change to the power's reaching half its change
        out["power_delay_after_gate_s"] = st.delay_after_s(t, s["gate"], s["TU_pelec"], start)


def _droop_family(t, s, test, plan, out, notes):
    gov = plan.governor
    if test.governor is not None and test.governor.permanent_droop_pu is not None:
        r = test.governor.permanent_droop_pu
    else:
        r = gov.permanent_droop_pu
    feedback = test.feedback or gov.feedback
    fb_signal = {"gate": "gate", "pid_output": "pid_out", "power": "TU_pelec"}[feedback]
    if "freq_dev" not in s or fb_signal not in s or test.disturbance.kind == "gate_ramp":
        return
    lf = st.levels(t, s["freq_dev"], test.start_s)
    lb = st.levels(t, s[fb_signal], test.start_s)
    d = st.droop_check(lf.change, lb.change, r)
    out["droop"] = d
    if math.isfinite(d.measured_droop_pu):
        agree = "coincides with" if abs(d.error_pu) <= 0.1 * r + 1e-4 else "differs from"
        notes.append(
            f"Steady-state frequency deviation {_pu(lf.final)} pu for a {feedback} change of "
            f"{_pu(lb.change)} pu: a droop of {100 * d.measured_droop_pu:.2f} %, which {agree} "
            f"the {100 * r:.1f} % setting."
        )


def _closed_loop_family(t, s, test, plan, out, notes, stop_time_s):
    f = s.get("freq_dev")
    if f is None:
        return
    after = t >= test.start_s
    out["freq_min_pu"] = float(np.min(f[after]))
    out["freq_max_pu"] = float(np.max(f[after]))
    lv = st.levels(t, f, test.start_s)
    out["freq_final_pu"] = lv.final
    tail = t >= t[0] + 0.75 * (t[-1] - t[0])
    excursion = float(np.max(np.abs(f[after] - lv.initial)))
    tail_spread = float(np.ptp(f[tail] - np.polyval(np.polyfit(t[tail], f[tail], 1), t[tail])))
    stable = stop_time_s is None and tail_spread <= max(0.1 * excursion, 6 * lv.noise_std, 1e-5)
    out["stable"] = bool(stable)
    out["stop_time_s"] = stop_time_s
    if stop_time_s is not None:
        notes.append(f"The disturbance was stopped at {stop_time_s:.2f} s: the frequency "
                     f"deviation reached its limit.")
    notes.append(
        f"The island frequency went to {_pu(out['freq_min_pu'])} / {_pu(out['freq_max_pu'])} pu "
        f"and settled at {_pu(lv.final)} pu; the system is {'stable' if stable else 'not settled'}."
    )


def _sweep_family(t, s, test, plan, out, notes):
    d = test.disturbance
    fam = {}
    if "freq_dev" not in s:
        return
    error = -s["freq_dev"]  # responses against the frequency error, as the methodology reads them
    for name in RESPONSE_SIGNALS:
        if name in s:
            fam[name] = fr.sweep_response(t, error, s[name], test.start_s, d.start_hz,
                                          d.end_hz, d.sweep_duration_s)
    out["sweep"] = fam
    out["phase_inversions_hz"] = {k: fr.phase_inversions_hz(v) for k, v in fam.items()}
    if "TU_pelec" in fam and d.end_hz > 0.1:
        # the peak located on a fine frequency grid, from 0.1 Hz
        fine = fr.sweep_response(t, error, s["TU_pelec"], test.start_s, max(d.start_hz, 0.1),
                                 d.end_hz, points_per_decade=400)
        res = fr.resonance_hz(fine)
        out["resonance_hz"] = res
        if math.isfinite(res):
            notes.append(f"The electric power resonates at {res:.2f} Hz (natural frequency "
                         f"of oscillation).")


def _sinus_family(t, s, test, plan, out, notes):
    d = test.disturbance
    if "freq_dev" not in s:
        return
    period = 1.0 / d.frequency_hz
    end = test.start_s + (d.sinus_duration_s or (t[-1] - test.start_s))
    end = min(end, t[-1])
    n_cycles = math.floor((end - test.start_s) / period)
    if n_cycles < 2:
        return
    # whole cycles after the first (the transient)
    t_from = test.start_s + period
    t_to = test.start_s + n_cycles * period
    fam = {}
    error = -s["freq_dev"]  # against the frequency error
    for name in RESPONSE_SIGNALS:
        if name in s:
            fam[name] = fr.sinus_response(t, error, s[name], d.frequency_hz, t_from, t_to)
    out["sinus"] = fam
    if "gate" in fam and "pid_out" in fam:
        notes.append(
            f"At {d.frequency_hz:g} Hz the PID output's gain is {fam['pid_out'].gain:.2f} pu/pu at "
            f"{fam['pid_out'].phase_deg:+.0f} deg; the gate's {fam['gate'].gain:.2f} at "
            f"{fam['gate'].phase_deg:+.0f} deg."
        )


# ----------------------------------------------------------------- metrics


@dataclass(frozen=True)
class Measured:
    """What a metric is computed on: the test's figures, and its signals from the
    disturbance on (by name, per unit)."""

    figures: Figures
    after: dict[str, np.ndarray]


def _of(family, attr):
    def get(m: Measured, signal):
        return m.figures.of(family, signal, attr)
    return get


def _signal_stat(fn):
    def get(m: Measured, signal):
        y = m.after.get(signal)
        if y is None:
            return None
        return float(fn(y))
    return get


def _figure(name, signals=None):
    """A figure of the test whatever the signal named (or only for ``signals``)."""
    def get(m: Measured, signal):
        if signals is not None and signal not in signals:
            return None
        return getattr(m.figures, name)
    return get


def _rate_of_change(m: Measured, signal):
    if signal in (None, "pid_out"):
        return m.figures.pid_rate_per_s
    return m.figures.gate_max_rate_pu_per_s if signal == "gate" else None


def _stable(m: Measured, signal):
    return None if m.figures.stable is None else (1.0 if m.figures.stable else 0.0)


def _droop(m: Measured, signal):
    return m.figures.droop.measured_droop_pu if m.figures.droop is not None else None


def _at_frequency(attr):
    """A sweep's gain or phase at the expectation's ``frequency_hz``, interpolated on
    log-frequency between the two nearest analysis points (None outside the sweep)."""
    def get(m: Measured, signal, frequency_hz=None):
        record = (m.figures.sweep or {}).get(signal)
        if record is None or frequency_hz is None:
            return None
        f = np.array([np.nan if v is None else v for v in record.f_hz], dtype=float)
        y = np.array([np.nan if v is None else v for v in getattr(record, attr)], dtype=float)
        ok = np.isfinite(f) & np.isfinite(y) & (f > 0)
        f, y = f[ok], y[ok]
        if f.size < 2 or not f[0] <= frequency_hz <= f[-1]:
            return None
        value = float(np.interp(np.log(frequency_hz), np.log(f), y))
        if attr == "phase_deg":  # as the sinus' phase: wrapped to (-180, 180]
            value = float(fr._wrap_deg(value))
        return value
    return get


METRICS: dict[str, tuple[Callable, str, str]] = {
    "steady_state_change": (_of("step", "change"), "pu", "final minus initial level"),
    "initial_value": (_of("step", "initial"), "pu", "level before the disturbance"),
    "final_value": (_of("step", "final"), "pu", "mean over the last 5 s"),
    "min_value": (_signal_stat(np.min), "pu", "lowest value after the disturbance"),
    "max_value": (_signal_stat(np.max), "pu", "highest value after the disturbance"),
    "dead_time_s": (_of("step", "dead_time_s"), "s", "first movement beyond the noise"),
    "rise_time_s": (_of("step", "rise_time_s"), "s", "10-90 % rise time"),
    "overshoot_pct": (_of("step", "overshoot_pct"), "%",
                      "peak beyond the final level, in % of the final change"),
    "settling_time_s": (_of("step", "settling_time_s"), "s",
                        "into the 5 % band for good, at least 10 s before the record ends"),
    "peak_deviation": (_of("step", "peak_deviation"), "pu",
                       "largest departure from the initial level (an excursion's nadir)"),
    "peak_deviation_time_s": (_of("step", "peak_deviation_time_s"), "s",
                              "when the largest departure is reached"),
    "immediate_jump": (_figure("pid_immediate_jump_pu", (None, "pid_out")), "pu",
                       "jump of the PID output at the disturbance"),
    "rate_of_change": (_rate_of_change, "pu/s",
                       "PID output's rate of increase (0.5-5 s), or the gate's largest speed"),
    "water_hammer_depth": (_of("water_hammer", "depth_pu"), "pu",
                           "initial power move against the gate"),
    "water_hammer_pct": (_of("water_hammer", "depth_pct_of_change"), "%",
                         "depth in % of the change"),
    "water_hammer_duration_s": (_of("water_hammer", "duration_s"), "s", "time against the gate"),
    "resonance_hz": (_figure("resonance_hz"), "Hz", "power's resonance"),
    "sweep_gain": (_at_frequency("gain"), "pu/pu",
                   "sweep's gain against the frequency error at frequency_hz"),
    "sweep_phase_deg": (_at_frequency("phase_deg"), "deg",
                        "sweep's phase against the frequency error at frequency_hz"),
    "sinus_gain": (_of("sinus", "gain"), "pu/pu", "gain against the frequency error"),
    "sinus_phase_deg": (_of("sinus", "phase_deg"), "deg",
                        "phase against the frequency error (-freq_dev)"),
    "stable": (_stable, "yes/no", "closed loop settles, no stop (1 = yes)"),
    "droop_pu": (_droop, "pu", "measured permanent droop"),
    "stop_time_s": (_figure("stop_time_s"), "s",
                    "when the disturbance was stopped at a frequency limit"),
}
"""Metric name -> (function(measured, signal), unit, definition), the function taking a
:class:`Measured` and returning None where the metric is not computed (the sweep's take the
expectation's ``frequency_hz`` too); where each is computed:
:data:`~campaign.analysis.scope.METRIC_SCOPE`. Every signal is in per unit of its base
(:mod:`campaign.signals`)."""

FREE_TEXT_REASON = ("free text: no metric is named, so nothing is computed to judge it "
                    "(give it a metric to check)")
"""Why an anticipated result without a metric is not judged."""


def _not_computed_reason(expectation, measured: Measured) -> str:
    """Why a metric has no value on a test, in the engineer's words."""
    metric, signal = expectation.metric, expectation.signal
    on = signal or "this test"
    if metric == "settling_time_s" or metric == "rise_time_s" or metric == "overshoot_pct":
        record = (measured.figures.step or {}).get(signal)
        if record is not None:
            if record.response == "none":
                return f"{signal} does not move beyond its noise"
            if metric == "settling_time_s" and record.settled is False:
                return (f"{signal} is not settled within the record (in its band for less "
                        "than 10 s before the end)")
            if record.response == "excursion" and metric != "settling_time_s":
                return (f"{signal} is an excursion that returns near its start, not a change "
                        f"of level: {metric} is not defined (see peak_deviation)")
            if metric == "rise_time_s":
                return f"{signal} never reaches 90 % of its final change"
    if metric in AT_FREQUENCY:
        return (f"{signal} has no sweep response at {expectation.frequency_hz:g} Hz "
                "(outside the swept band, or not recorded)")
    if signal is not None and signal not in measured.after:
        return f"{signal} is not recorded in this test"
    return f"{metric} cannot be computed on {on}"


def judge(expectation, measured: Measured) -> Judgement:
    """Evaluate one anticipated result on a test's figures and signals.

    Returns the expectation's fields with ``actual``, ``unit`` and ``verdict``: ``pass``,
    ``fail``, ``not judged`` (free text, ``reason`` says so) or ``not computed`` (with
    ``reason``).
    """
    row = expectation.model_dump()
    if expectation.metric is None:
        return Judgement(**row, actual=None, verdict="not judged", reason=FREE_TEXT_REASON)
    if expectation.metric not in METRICS:
        return Judgement(**row, actual=None, verdict="not computed",
                         reason=f"unknown metric (known: {', '.join(METRICS)})")
    fn, unit, _ = METRICS[expectation.metric]
    if expectation.metric in AT_FREQUENCY:
        value = fn(measured, expectation.signal, expectation.frequency_hz)
    else:
        value = fn(measured, expectation.signal)
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return Judgement(**row, unit=unit, actual=None, verdict="not computed",
                         reason=_not_computed_reason(expectation, measured))
    value = float(value)
    ok = True
    if expectation.expected is not None:
        # a tolerance met to float noise is met (0.1 +- 0.005 accepts 0.095)
        ok &= abs(value - expectation.expected) <= expectation.tolerance * (1 + 1e-9) + 1e-12
    if expectation.min is not None:
        ok &= value >= expectation.min
    if expectation.max is not None:
        ok &= value <= expectation.max
    return Judgement(**row, unit=unit, actual=value, verdict="pass" if ok else "fail")


def analyse_test(plan, test, time_s, signals: dict, stop_time_s=None) -> TestResult:
    """Compute a test's actual results and judge its anticipated results.

    Parameters
    ----------
    plan, test
        The plan and the test (its kind, start, feedback and anticipated results).
    time_s : ndarray
        Time of the record [s], the disturbance at ``test.start_s``.
    signals : dict of ndarray
        Per-unit signals by bench name; absent ones are skipped.
    stop_time_s : float, optional
        When a closed-loop disturbance was stopped at a frequency limit [s].
    """
    t = np.asarray(time_s, dtype=float)
    s = {k: np.asarray(v, dtype=float) for k, v in signals.items()}
    kind = test.disturbance.kind
    out, notes = {}, []  # the figures by field of Figures, the observations
    out["levels"] = {k: st.levels(t, v, test.start_s) for k, v in s.items()}
    have = families(kind, test.mode)  # the test's procedure's (campaign.procedures)
    if "step" in have:
        _step_family(t, s, test, plan, out, notes)
        _droop_family(t, s, test, plan, out, notes)
    if "closed_loop" in have:
        _closed_loop_family(t, s, test, plan, out, notes, stop_time_s)
    if "sweep" in have:
        _sweep_family(t, s, test, plan, out, notes)
    if "sinus" in have:
        _sinus_family(t, s, test, plan, out, notes)
    figures = Figures.model_validate(out)
    measured = Measured(figures, {k: v[t >= test.start_s] for k, v in s.items()})
    return TestResult(number=test.number, kind=kind, mode=test.mode, start_s=test.start_s,
                      figures=figures, expectations=[judge(e, measured) for e in test.anticipated],
                      observations=notes)
