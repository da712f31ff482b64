"""The figures of a test, by its kind, as the methodology shows them:

=================================  ==========================================================
kind                               figures
=================================  ==========================================================
frequency step or ramp (open)      injected frequency deviation; PID output and gate stroke
                                   (Fig. 8); power with the water hammer marked (Fig. 9)
gate-control ramp                  gate stroke and power, the delay marked
frequency sweep                    injected signal (Fig. 10); gain and phase (Fig. 11)
sinus                              frequency deviation (Fig. 12); PID output and gate
                                   (Fig. 13); measured electric and estimated mechanical power,
                                   filtered (Fig. 14)
load step (closed loop)            frequency deviation (Fig. 15); gate (Fig. 16); electric and
                                   estimated mechanical power (Fig. 17); test and simulations:
                                   frequency, gate, mechanical power and load (Figs. 18-20)
load step with PSS                 the above, and the simulated electric power and the
                                   frequency deviation with and without the PSS (Figs. 22-23)
=================================  ==========================================================

A figure is left out when the run has none of its signals (a bench run records only some).
The model's curves of Figures 18-20 are :mod:`.model_curves`': the validation's replays of
the test where the run folder has them, simulations otherwise.
"""

from __future__ import annotations

import numpy as np

from ...procedures import drive, figure_kinds
from ..style import COLORS
from .figure_list import BodeCurve, FigureJob, FigureList
from .figure_list import series as _s
from .model_curves import estimated_mechanical_power
from .words import FREQ_LABEL, POWER_LABEL, STROKE_LABEL


def driver(test) -> str:
    """What drives a test: 'frequency', 'gate' or 'load' (its procedure's)."""
    return drive(test.disturbance).name


def test_figure_kinds(test) -> list[str]:
    """The figures a test of this kind gets, by name, before any is left out for a missing
    signal (its procedure's, :func:`campaign.procedures.figure_kinds`)."""
    return figure_kinds(test)


def figure_window(test, res, t_end) -> tuple[float, float]:
    """The time range of a test's figures [s] (``res``: its
    :class:`~campaign.analysis.records.TestResult`)."""
    start = test.start_s
    kind = test.disturbance.kind
    if test.mode == "closed_loop" or kind in ("frequency_sweep", "sinus"):
        return (0.0, t_end)
    if kind == "gate_ramp":
        d = test.disturbance
        return (max(0.0, start - 2.0), min(t_end, start + d.ramp_duration_s + 25.0))
    steps = res.figures.step or {}
    settle = [s.settling_time_s for k, s in steps.items()
              if k in ("gate", "TU_pelec", "pid_out") and s.settling_time_s is not None]
    span = 1.5 * max(settle) if settle else t_end
    if kind == "frequency_ramp":
        span = max(span, test.disturbance.ramp_duration_s * 3)
    span = min(max(span, 30.0), t_end - start)
    return (max(0.0, start - 5.0), start + span)


def near_limits(freq_dev, island) -> bool:
    """Whether the frequency came within half of its limits (then the limits are drawn)."""
    f = np.asarray(freq_dev)
    return bool(f.min() < 0.5 * island.freq_dev_min_pu or f.max() > 0.5 * island.freq_dev_max_pu)


def pss_counterpart(plan, test, numbers):
    """The test without PSS that matches a PSS test (same disturbance and operating point)."""
    for other in plan.tests:
        if (other.number in numbers and other.number != test.number and not other.pss
                and other.mode == test.mode
                and other.disturbance == test.disturbance
                and other.operating_point == test.operating_point):
            return other
    return None


def figures_of_test(figures: FigureList, run, test, res, trace, numbers,
                 curves) -> list[FigureJob]:
    """Add a test's figures to ``figures``; returns them, in order.

    ``res`` is the test's :class:`~campaign.analysis.records.TestResult`; ``curves`` (a
    :class:`~.model_curves.ModelCurves`) gives the simulations the closed loop tests are
    compared with.
    """
    plan = run.plan
    t = trace.time_s
    s = trace.signals
    n = test.number
    start = test.start_s
    win = figure_window(test, res, float(t[-1]))
    out = []
    this = "Test" if run.source != "sim" else "Simulation"

    def have(*names):
        return [x for x in names if x in s]

    for name in test_figure_kinds(test):
        job = None
        if name == "injected" and have("freq_dev"):
            what = {"frequency_sweep": "Injected frequency deviation signal (sweep)",
                    "sinus": "Frequency deviation (sinus)"}.get(test.disturbance.kind,
                                                               "Injected frequency deviation")
            job = figures.time_plot(f"fig-t{n}-injected", f"Test #{n}. {what}",
                                    [_s("freq_dev", t, s["freq_dev"])], FREQ_LABEL,
                                    start_s=start, window=win)
        elif name == "pid_gate" and have("pid_out", "gate"):
            series = [_s(k if k != "pid_out" else "PID output", t, s[k],
                         COLORS["test" if k == "pid_out" else "second"])
                      for k in have("pid_out", "gate")]
            job = figures.time_plot(f"fig-t{n}-pid-gate",
                                    f"Test #{n}. PID output and gate servomotor stroke",
                                    series, STROKE_LABEL, start_s=start, window=win)
        elif name == "power" and have("TU_pelec", "TU_pmec", "pmec"):
            keys = have("TU_pelec", "TU_pmec") or have("pmec")
            series = [_s(k, t, s[k]) for k in keys]
            wh = (res.figures.water_hammer or {}).get(keys[0])
            job = figures.power_with_water_hammer(
                f"fig-t{n}-power", f"Test #{n}. Power; the water hammer marked",
                series, start, wh.model_dump() if wh is not None else None, window=win)
        elif name == "gate_power" and have("gate") and have("TU_pelec", "TU_pmec", "pmec"):
            pk = have("TU_pelec", "TU_pmec", "pmec")[0]
            gate_series = [_s(k if k != "pid_out" else "PID output", t, s[k])
                           for k in have("pid_out", "gate")]
            marks = []
            gdt = res.figures.of("step", "gate", "dead_time_s")
            if gdt is not None:
                marks.append((start + gdt, "gate moves"))
            delay = res.figures.power_delay_after_gate_s
            if delay is not None and gdt is not None:
                marks.append((start + gdt + delay, f"power follows (+{delay:.2f} s)"))
            job = figures.stacked_time_plot(
                f"fig-t{n}-gate-power",
                f"Test #{n}. Gate servomotor stroke and power: the delay between them",
                [(gate_series, STROKE_LABEL), ([_s(pk, t, s[pk])], POWER_LABEL)],
                start_s=start, window=win, marks=marks)
        elif name == "bode" and res.figures.sweep:
            job = _bode(figures, n, res.figures)
        elif name == "power_estimate" and have("gate") and have("TU_pelec"):
            job = _power_estimate(figures, plan, test, trace, win)
        elif name == "freq" and have("freq_dev"):
            isl = plan.island
            job = figures.time_plot(
                f"fig-t{n}-freq", f"Test #{n}. Frequency deviation of the island",
                [_s("freq_dev", t, s["freq_dev"])], FREQ_LABEL, start_s=start, window=win,
                hlines=[(isl.freq_dev_min_pu, "frequency deviation limits"),
                        (isl.freq_dev_max_pu, "")]
                if near_limits(s["freq_dev"], isl) else ())
        elif name == "gate" and have("gate"):
            job = figures.time_plot(
                f"fig-t{n}-gate", f"Test #{n}. Gate servomotor stroke",
                [_s(k if k != "pid_out" else "PID output", t, s[k])
                 for k in have("gate", "pid_out")], STROKE_LABEL, start_s=start, window=win)
        elif name.startswith("overlay_"):
            job = _overlay(figures, name, test, trace, this, curves, win)
        elif name in ("pss_power", "pss_freq"):
            job = _pss(figures, name, run, test, trace, numbers, win)
        if job is not None:
            out.append(job)
    return out


def _bode(figures, n, figs):
    """Gain and phase of the sweep (Figure 11), the resonance marked (``figs``: the test's
    :class:`~campaign.analysis.records.Figures`)."""
    curves = []
    colors = {"pid_out": COLORS["test"], "gate": COLORS["second"],
              "TU_pelec": COLORS["model"], "TU_pmec": COLORS["classical"]}
    for k in ("pid_out", "gate", "TU_pelec"):
        r = figs.sweep.get(k)
        if r is not None and r.f_hz:
            curves.append(BodeCurve(k if k != "pid_out" else "PID output",
                                    np.asarray(r.f_hz, dtype=float),
                                    np.asarray(r.gain, dtype=float),
                                    np.asarray(r.phase_deg, dtype=float),
                                    np.asarray(r.coherence, dtype=float),
                                    colors[k]))
    if not curves:
        return None
    return figures.bode(f"fig-t{n}-bode",
                        f"Test #{n}. Frequency response to the frequency error from the "
                        "sweep, logarithmic scale; the resonance marked",
                        curves, figs.resonance_hz)


def _power_estimate(figures, plan, test, trace, win):
    """Measured electric power and mechanical power estimated from P(G) (Figures 14, 17);
    a sinus' both filtered as the analysis filters them."""
    n, start = test.number, test.start_s
    t, s = trace.time_s, trace.signals
    est = estimated_mechanical_power(plan, t, s["gate"], s["TU_pelec"], start)
    if test.disturbance.kind == "sinus":
        fs = trace.fs_hz
        from ...analysis.filters import butterworth_lowpass

        order, cutoff = test.filter_order, test.filter_cutoff_hz
        meas = butterworth_lowpass(s["TU_pelec"], fs, cutoff, order)
        est = butterworth_lowpass(est, fs, cutoff, order)
        caption = (f"Test #{n}. Measured electric and estimated mechanical power from "
                   f"the polynomial; filtered signals (Butterworth, order {order}, "
                   f"{cutoff:g} Hz)")
        labels = ("TU_pelec, filtered", "P(G) of the gate (Equation 10), filtered")
    else:
        meas = s["TU_pelec"]
        caption = (f"Test #{n}. Electric power transmitted to the grid and mechanical "
                   "power estimated from the polynomial")
        labels = ("TU_pelec", "P(G) of the gate (Equation 10) + offset")
    return figures.time_plot(f"fig-t{n}-power-estimate", caption,
                             [_s(labels[0], t, meas, COLORS["test"]),
                              _s(labels[1], t, est, COLORS["second"], "--")],
                             POWER_LABEL, start_s=start, window=win)


OVERLAY_SIGNALS = {"overlay_freq": ("freq_dev",), "overlay_gate": ("gate",),
                   "overlay_power": ("Sim_pmec", "Sim_pelec")}
OVERLAY_QUANTITY = {"overlay_freq": "Frequency deviation signals",
                    "overlay_gate": "Gate servomotor signals",
                    "overlay_power": "Mechanical power and load signals"}
OVERLAY_LABEL = {"overlay_freq": FREQ_LABEL, "overlay_gate": STROKE_LABEL,
                 "overlay_power": POWER_LABEL}


def _overlay(figures, name, test, trace, this, curves, win):
    """A closed loop test and its simulations (Figures 18-20)."""
    n, t, s = test.number, trace.time_s, trace.signals
    sig = OVERLAY_SIGNALS[name]
    if not any(k in s for k in sig):
        return None
    sims = curves.closed_loop(test)
    series = []
    for k in sig:
        if k not in s:
            continue
        what = {"Sim_pmec": "mechanical power", "Sim_pelec": "load"}.get(k, "")
        suffix = f" {what}" if what else ""
        dash = "-" if k != "Sim_pelec" else "-."
        series.append(_s(f"{this}{suffix}", t, s[k], COLORS["test"], dash, 1.3))
        for key, label in (("model", "Plan's model"), ("classical", "Classical model")):
            if key in sims and k in sims[key].signals:
                r = sims[key]
                series.append(_s(f"{label}{suffix}", r.time_s, r.signals[k],
                                 COLORS[key], "--" if k != "Sim_pelec" else ":"))
    return figures.time_plot(f"fig-t{n}-{name.replace('_', '-')}",
                             f"Test #{n}. Closed loop test and simulations. "
                             f"{OVERLAY_QUANTITY[name]}",
                             series, OVERLAY_LABEL[name], start_s=test.start_s, window=win)


def _pss(figures, name, run, test, trace, numbers, win):
    """The impact of the PSS: the test with it and its counterpart without (Figs. 22-23)."""
    n, t, s = test.number, trace.time_s, trace.signals
    k = "Sim_pelec" if name == "pss_power" else "freq_dev"
    if k not in s:
        return None
    other = pss_counterpart(run.plan, test, numbers)
    series = [_s(f"Test #{n}, with PSS", t, s[k], COLORS["test"])]
    label = "alone (no test without PSS in the run)"
    if other is not None:
        tr = run.trace(other.number)
        if k in tr.signals:
            series.append(_s(f"Test #{other.number}, without PSS", tr.time_s,
                             tr.signals[k], COLORS["second"], "--"))
            label = f"with and without PSS (Test #{other.number})"
    what = "Simulated electric power" if k == "Sim_pelec" else "Frequency deviation"
    return figures.time_plot(f"fig-t{n}-{name.replace('_', '-')}",
                             f"Test #{n}. Impact of the PSS; {what}, {label}",
                             series, POWER_LABEL if k == "Sim_pelec" else FREQ_LABEL,
                             start_s=test.start_s, window=win)
