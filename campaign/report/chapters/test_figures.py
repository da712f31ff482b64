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
Every axis is in engineering units (MW, mHz or Hz, % stroke) with per unit on the right;
each signal has its colour (:data:`campaign.report.style.SIGNAL_COLORS`) in every figure.
Zoom panels show where a verdict is made: the PID's jump and the gate's first opening of a
frequency step, the water hammer of a load step. A closed loop test is drawn against its
models with the residuals (test − model) beneath, the gate as its change from the initial
stroke (an initial-stroke offset of the classical model would hide the dynamics), and a
bench record filtered as the methodology filters it, the raw record light behind.
The model's curves of Figures 18-20 are :mod:`.model_curves`': the validation's replays of
the test where the run folder has them, simulations otherwise.
"""

from __future__ import annotations

import numpy as np

from ...procedures import drive, figure_kinds
from ..comparison_plots import Overlay
from ..figures import Series
from ..style import MODEL_COLORS, MODEL_DASHES, signal_color
from .figure_list import BodeCurve, FigureJob, FigureList, axis_of, signal_series
from .model_curves import estimated_mechanical_power

PID_ZOOM_S = 3.0
"""Length of the zoom on a frequency step's PID jump and first gate opening [s]."""
HAMMER_ZOOM_S = 8.0
"""Length of the zoom on a load step's water hammer [s]."""
STROKE_WORDS = {"pid_out": "PID output", "gate": "gate stroke"}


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


def zoom_of(test, t_end: float, what: str = "") -> tuple[float, float, str] | None:
    """The zoom panel of a test's figures, where its verdicts are made: the first
    seconds of a frequency step (the PID's jump, the gate's fast opening) and of a load step
    (the water hammer); None for the other kinds. (from [s], to [s], title: "First 3 s"
    and ``what`` it shows)."""
    start = test.start_s
    kind = test.disturbance.kind
    span = {"frequency_step": (0.5, PID_ZOOM_S), "load_step": (1.0, HAMMER_ZOOM_S)}.get(kind)
    if span is None:
        return None
    before, after = span
    return (start - before, min(t_end, start + after),
            f"First {after:g} s" + (f": {what}" if what else ""))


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


def _words(name: str) -> str:
    """A signal's label in a legend: "PID output", "Gate stroke", "TU_pelec"."""
    w = STROKE_WORDS.get(name, name)
    return w[0].upper() + w[1:]


def _stroke_series(t, s, names):
    return [signal_series(k, _words(k), t, s[k]) for k in names]


def figures_of_test(figures: FigureList, run, test, res, trace, numbers,
                    curves) -> list[FigureJob]:
    """Add a test's figures to ``figures``; returns them, in order.

    ``res`` is the test's :class:`~campaign.analysis.records.TestResult`; ``curves`` (a
    :class:`~.model_curves.ModelCurves`) gives the simulations the closed loop tests are
    compared with.
    """
    plan = run.plan
    u = plan.unit
    t = trace.time_s
    s = trace.signals
    n = test.number
    start = test.start_s
    t_end = float(t[-1])
    win = figure_window(test, res, t_end)
    out = []
    this = "Test" if run.source != "sim" else "Simulation"

    def have(*names):
        return [x for x in names if x in s]

    stroke_axis = axis_of("gate", u)
    power_axis = axis_of("TU_pelec", u)
    # a bench record: filtered, the raw record light behind and in the zooms
    filt = test_filter(test, trace.fs_hz) if run.source != "sim" else None

    def seen(zoom=None) -> str:
        return filter_words(test, filt, zoom).replace("the test filtered", "the records filtered")

    for name in test_figure_kinds(test):
        job = None
        if name == "injected" and have("freq_dev"):
            what = {"frequency_sweep": "Injected frequency deviation signal (sweep)",
                    "sinus": "Frequency deviation (sinus)"}.get(test.disturbance.kind,
                                                               "Injected frequency deviation")
            job = figures.time_plot(f"fig-t{n}-injected", f"Test #{n}. {what}",
                                    [signal_series("freq_dev", "Frequency deviation", t,
                                                   s["freq_dev"])],
                                    axis_of("freq_dev", u, s["freq_dev"]),
                                    start_s=start, window=win)
        elif name == "pid_gate" and have("pid_out", "gate"):
            zoom = zoom_of(test, t_end, "PID jump, gate opening")
            job = figures.time_plot(f"fig-t{n}-pid-gate",
                                    f"Test #{n}. PID output and gate servomotor stroke"
                                    + seen(zoom),
                                    _stroke_series(t, s, have("pid_out", "gate")),
                                    stroke_axis, start_s=start, window=win, zoom=zoom,
                                    filter_of=filt)
        elif name == "power" and have("TU_pelec", "TU_pmec", "pmec"):
            keys = have("TU_pelec", "TU_pmec") or have("pmec")
            series = [signal_series(k, k, t, s[k]) for k in keys]
            wh = (res.figures.water_hammer or {}).get(keys[0])
            job = figures.power_with_water_hammer(
                f"fig-t{n}-power", f"Test #{n}. Power; the water hammer marked" + seen(True),
                series, start, wh.model_dump() if wh is not None else None, window=win,
                ylabel=power_axis, filter_of=filt)
        elif name == "gate_power" and have("gate") and have("TU_pelec", "TU_pmec", "pmec"):
            pk = have("TU_pelec", "TU_pmec", "pmec")[0]
            marks = []
            gdt = res.figures.of("step", "gate", "dead_time_s")
            if gdt is not None:
                marks.append((start + gdt, f"gate moves ({start + gdt:.2f} s)"))
            delay = res.figures.power_delay_after_gate_s
            if delay is not None:  # the delay is between the two half changes (analysis.step)
                from ...analysis.step import half_change_time_s

                half = half_change_time_s(t, s["gate"], start)
                if half == half:
                    marks.append((start + half, "gate at half its change"))
                    marks.append((start + half + delay,
                                  f"power at half its change (+{delay:.2f} s)"))
            job = figures.stacked_time_plot(
                f"fig-t{n}-gate-power",
                f"Test #{n}. Gate servomotor stroke and power: the delay between them"
                + seen(),
                [(_stroke_series(t, s, have("pid_out", "gate")), stroke_axis),
                 ([signal_series(pk, pk, t, s[pk])], power_axis)],
                start_s=start, window=win, marks=marks, filter_of=filt)
        elif name == "bode" and res.figures.sweep:
            job = _bode(figures, n, res.figures)
        elif name == "power_estimate" and have("gate") and have("TU_pelec"):
            job = _power_estimate(figures, plan, test, trace, win,
                                  zoom_of(test, t_end, "water hammer"), filt)
        elif name == "freq" and have("freq_dev"):
            isl = plan.island
            job = figures.time_plot(
                f"fig-t{n}-freq", f"Test #{n}. Frequency deviation of the island",
                [signal_series("freq_dev", "Frequency deviation", t, s["freq_dev"])],
                axis_of("freq_dev", u, s["freq_dev"]), start_s=start, window=win,
                hlines=[(isl.freq_dev_min_pu, "frequency deviation limits"),
                        (isl.freq_dev_max_pu, "")]
                if near_limits(s["freq_dev"], isl) else ())
        elif name == "gate" and have("gate"):
            job = figures.time_plot(
                f"fig-t{n}-gate", f"Test #{n}. Gate servomotor stroke" + seen(),
                _stroke_series(t, s, have("gate", "pid_out")), stroke_axis, start_s=start,
                window=win, filter_of=filt)
        elif name.startswith("overlay_"):
            # the zoom where a verdict is made: the water hammer, in the power
            job = _overlay(figures, name, run, test, trace, this, curves, win,
                           zoom_of(test, t_end, "water hammer")
                           if name == "overlay_power" else None)
        elif name in ("pss_power", "pss_freq"):
            job = _pss(figures, name, run, test, trace, numbers, win)
        if job is not None:
            out.append(job)
    return out


def _bode(figures, n, figs):
    """Gain and phase of the sweep (Figure 11), the resonance marked (``figs``: the test's
    :class:`~campaign.analysis.records.Figures`)."""
    curves = []
    for k in ("pid_out", "gate", "TU_pelec"):
        r = figs.sweep.get(k)
        if r is not None and r.f_hz:
            curves.append(BodeCurve(_words(k),
                                    np.asarray(r.f_hz, dtype=float),
                                    np.asarray(r.gain, dtype=float),
                                    np.asarray(r.phase_deg, dtype=float),
                                    np.asarray(r.coherence, dtype=float),
                                    signal_color(k), signal=k))
    if not curves:
        return None
    return figures.bode(f"fig-t{n}-bode",
                        f"Test #{n}. Frequency response to the frequency error from the "
                        "sweep, logarithmic scale; the resonance marked",
                        curves, figs.resonance_hz)


def _power_estimate(figures, plan, test, trace, win, zoom, filt=None):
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
                   "power estimated from the polynomial"
                   + filter_words(test, filt, zoom).replace("the test filtered",
                                                            "the records filtered"))
        labels = ("TU_pelec", "P(G) of the gate (Equation 10) + offset")
        if filt is not None:  # the estimate is of the noisy gate: seen filtered too
            est = filt(est)
        return figures.time_plot(f"fig-t{n}-power-estimate", caption,
                                 [signal_series("TU_pelec", labels[0], t, meas),
                                  _estimate_series(labels[1], t, est)],
                                 axis_of("TU_pelec", plan.unit), start_s=start, window=win,
                                 zoom=zoom, filter_of=filt)
    return figures.time_plot(f"fig-t{n}-power-estimate", caption,
                             [signal_series("TU_pelec", labels[0], t, meas),
                              _estimate_series(labels[1], t, est)],
                             axis_of("TU_pelec", plan.unit), start_s=start, window=win,
                             zoom=zoom)


def _estimate_series(label, t, est):
    """The mechanical power estimated from the gate: the mechanical power's colour, dashed
    (it is no signal of the record)."""
    return Series(label, np.asarray(t), np.asarray(est), signal_color("pmec"), "--")


OVERLAY_SIGNALS = {"overlay_freq": ("freq_dev",), "overlay_gate": ("gate",),
                   "overlay_power": ("Sim_pmec", "Sim_pelec")}
OVERLAY_QUANTITY = {"overlay_freq": "Frequency deviation signals",
                    "overlay_gate": "Gate servomotor signals (change from the initial stroke)",
                    "overlay_power": "Mechanical power and load signals"}
MODELS = (("model", "plan", "Plan's model"), ("classical", "classical", "Classical model"))
"""The models a closed loop test is drawn against: (key of ModelCurves, colour key, label)."""


def record_overlay(name, label, t, y, models, filter_of=None, residual=True) -> Overlay:
    """A record against its models: filtered by ``filter_of`` (a function of the values)
    when given, the raw record then light behind."""
    if filter_of is None:
        return Overlay(signal_series(name, label, t, y, width=1.3), models, None, residual)
    raw = signal_series(name, f"{label}, raw", t, y)
    filtered = signal_series(name, f"{label}, filtered", t, filter_of(y), width=1.3)
    return Overlay(raw, models, filtered, residual, filter_of)


def model_series(key: str, label: str, t, y) -> Series:
    """A model's curve in its colour and dash (:data:`campaign.report.style.MODEL_COLORS`)."""
    return Series(label, np.asarray(t), np.asarray(y), MODEL_COLORS[key], MODEL_DASHES[key])


def test_filter(test, fs_hz):
    """The methodology's Butterworth view of a test's record (its plan's filter order and
    cutoff), or None when the record's rate cannot carry the cutoff. Its ``edge_s`` is how
    far the filter's padding reaches into each end of a record [s]."""
    from ...analysis.filters import butterworth_lowpass

    order, cutoff = test.filter_order, test.filter_cutoff_hz
    if not 0 < cutoff < fs_hz / 2:
        return None

    def view(y):
        return butterworth_lowpass(y, fs_hz, cutoff, order)

    view.edge_s = 1.0 / cutoff  # what the forward-backward filter's padding reaches [s]
    return view


def filter_words(test, filt, zoom) -> str:
    """What a caption says of the filter of a record drawn against its models."""
    if filt is None:
        return ""
    return (f"; the test filtered (Butterworth, order {test.filter_order}, "
            f"{test.filter_cutoff_hz:g} Hz), raw behind" + (" and in the zoom" if zoom else ""))


def _overlay(figures, name, run, test, trace, this, curves, win, zoom):
    """A closed loop test and its simulations (Figures 18-20), the residuals beneath."""
    n, t, s = test.number, trace.time_s, trace.signals
    sig = OVERLAY_SIGNALS[name]
    if not any(k in s for k in sig):
        return None
    sims = curves.closed_loop(test)
    filt = test_filter(test, trace.fs_hz) if run.source != "sim" else None
    overlays = []
    for k in sig:
        if k not in s:
            continue
        if k == "Sim_pelec":  # the load: the disturbance, the same in every model
            overlays.append(record_overlay(k, f"{this}, load", t, s[k], (), None, False))
            continue
        what = ", mechanical power" if k == "Sim_pmec" else ""
        models = [model_series(color, f"{label}{what}", sims[key].time_s,
                               sims[key].signals[k])
                  for key, color, label in MODELS if key in sims and k in sims[key].signals]
        overlays.append(record_overlay(k, f"{this}{what}", t, s[k], models, filt))
    if name == "overlay_gate":
        axis = axis_of("gate", run.plan.unit, change=True, quantity="Gate stroke")
    elif name == "overlay_freq":
        axis = axis_of("freq_dev", run.plan.unit, s["freq_dev"])
    else:
        axis = axis_of("Sim_pmec", run.plan.unit)
    caption = (f"Test #{n}. Closed loop test and simulations. {OVERLAY_QUANTITY[name]}"
               + filter_words(test, filt, zoom) + "; the residuals (test − model) beneath")
    return figures.overlay_plot(f"fig-t{n}-{name.replace('_', '-')}", caption, overlays, axis,
                                start_s=test.start_s, window=win, zoom=zoom,
                                deviation=name == "overlay_gate")


def _pss(figures, name, run, test, trace, numbers, win):
    """The impact of the PSS: the test with it and its counterpart without (Figs. 22-23),
    both in the signal's colour, the test without the PSS dashed."""
    n, t, s = test.number, trace.time_s, trace.signals
    k = "Sim_pelec" if name == "pss_power" else "freq_dev"
    if k not in s:
        return None
    other = pss_counterpart(run.plan, test, numbers)
    series = [signal_series(k, f"Test #{n}, with PSS", t, s[k])]
    label = "alone (no test without PSS in the run)"
    values = [s[k]]
    if other is not None:
        tr = run.trace(other.number)
        if k in tr.signals:
            series.append(signal_series(k, f"Test #{other.number}, without PSS", tr.time_s,
                                        tr.signals[k], "--"))
            values.append(tr.signals[k])
            label = f"with and without PSS (Test #{other.number})"
    what = "Simulated electric power" if k == "Sim_pelec" else "Frequency deviation"
    return figures.time_plot(f"fig-t{n}-{name.replace('_', '-')}",
                             f"Test #{n}. Impact of the PSS; {what}, {label}",
                             series, axis_of(k, run.plan.unit, np.concatenate(values)),
                             start_s=test.start_s, window=win)
