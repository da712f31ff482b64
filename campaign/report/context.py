"""The report's context: everything the templates show, built from a run folder.

:func:`build_context` reads the run (plan, results, traces) and returns the context dict and
the list of figures to make (:class:`FigureJob`: an id, a caption and a function of the
data that returns the figure). The figures of a test follow its kind, as the methodology
shows them:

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
The model chapters add Figures 1-7: the turbine's block diagram, the three characteristics,
the governor's and the servomotor's block diagrams and the servomotor characteristic.
"""

from __future__ import annotations

import datetime as _dt
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..model.hydraulics import head_loss_coefficient_pu
from ..model.steady_state import state_at_stroke
from ..model.turbine import characteristics_from_plan
from . import diagrams
from . import figures as F
from . import preparation as prep
from .discussion import Discussion, render_markdown
from .formatting import fmt_expected, fmt_fixed, fmt_value
from .style import COLORS

FREQ_LABEL = "Frequency deviation [pu]"
STROKE_LABEL = "Stroke [pu]"
POWER_LABEL = "Power [pu]"
SIGNAL_TEXT = {
    "freq_dev": "frequency deviation", "pid_out": "PID output", "gate": "gate stroke",
    "TU_pelec": "TU_pelec (electric)", "TU_pmec": "TU_pmec (mechanical)",
    "Sim_pmec": "Sim_pmec (mechanical, island)", "Sim_pelec": "Sim_pelec (load)",
    "head": "net head", "flow": "flow", "pss_dv": "PSS voltage", "pmec": "mechanical power",
}
KIND_TEXT = {
    "frequency_step": "frequency step", "frequency_ramp": "frequency ramp",
    "frequency_sweep": "frequency sweep", "sinus": "frequency sinus",
    "gate_ramp": "gate-control ramp", "load_step": "load step", "file": "signal from a file",
}


@dataclass
class FigureJob:
    """One figure of the report: made by ``make()``, saved as ``file``, laid out by id."""

    id: str
    caption: str
    make: Callable
    file: str = ""
    size: str = "wide"  # 'wide' (text width) or 'narrow' (characteristics)

    @property
    def src(self) -> str:
        return self.file

    @property
    def short(self) -> str:
        """The caption without its "Test #N. " prefix, to run in a sentence."""
        text = self.caption.split(". ", 1)[-1] if self.caption.startswith("Test #") else self.caption
        if len(text) > 1 and text[1].islower():
            text = text[0].lower() + text[1:]
        return text


@dataclass
class _Builder:
    run: object
    plan: object
    jobs: list = field(default_factory=list)

    def add(self, fid: str, caption: str, fn, *args, size="wide", **kwargs) -> FigureJob:
        job = FigureJob(fid, caption, functools.partial(fn, *args, **kwargs), size=size)
        self.jobs.append(job)
        return job


# ----------------------------------------------------------------------- helpers


def _s(label, t, y, color=None, style="-", width=None):
    return F.Series(label, np.asarray(t), np.asarray(y), color, style, width)


def disturbance_text(test, plan) -> str:
    """The disturbance in words, with its amplitude and unit."""
    d = test.disturbance
    u = plan.unit
    if d.kind == "frequency_step":
        sign = "Negative" if d.amplitude_pu < 0 else "Positive"
        return (f"{sign} frequency step of {d.amplitude_pu:+g} pu "
                f"({d.amplitude_pu * u.rated_frequency_hz * 1000:+.0f} mHz)")
    if d.kind == "frequency_ramp":
        return (f"Frequency ramp of {d.rate_pu_per_s:+g} pu/s for {d.ramp_duration_s:g} s "
                f"(to {d.rate_pu_per_s * d.ramp_duration_s:+g} pu), then held")
    if d.kind == "frequency_sweep":
        return (f"Frequency sweep ({d.law}) from {d.start_hz:g} Hz to {d.end_hz:g} Hz over "
                f"{d.sweep_duration_s:g} s, crest amplitude {d.crest_pu:g} pu")
    if d.kind == "sinus":
        tail = f" for {d.sinus_duration_s:g} s" if d.sinus_duration_s else ""
        return f"{d.frequency_hz:g} Hz frequency sinus, crest amplitude {d.crest_pu:g} pu{tail}"
    if d.kind == "gate_ramp":
        return (f"Gate-control ramp of {d.rate_pu_per_s:+g} pu/s for {d.ramp_duration_s:g} s "
                f"({d.rate_pu_per_s * d.ramp_duration_s:+g} pu), without the feedback's "
                "correction")
    if d.kind == "load_step":
        return (f"Load step of {d.amplitude_pu:+g} pu "
                f"({d.amplitude_pu * u.rated_turbine_power_mw:+.2f} MW)")
    return f"Signal {d.value_column!r} of {d.path} driving the {d.target}"


def _driver(test) -> str:
    """What drives a test: 'frequency', 'gate' or 'load'."""
    d = test.disturbance
    if d.kind == "file":
        return d.target
    if d.kind == "gate_ramp":
        return "gate"
    if d.kind == "load_step":
        return "load"
    return "frequency"


def test_figure_kinds(test) -> list[str]:
    """The figures a test of this kind gets, by name, before any is left out for a missing
    signal (see the module's table)."""
    kind, driver = test.disturbance.kind, _driver(test)
    if kind == "frequency_sweep":
        return ["injected", "bode"]
    if kind == "sinus":
        return ["injected", "pid_gate", "power_estimate"]
    if driver == "gate":
        return ["gate_power"]
    if driver == "load":
        names = ["freq", "gate", "power_estimate", "overlay_freq", "overlay_gate",
                 "overlay_power"]
        if test.pss:
            names += ["pss_power", "pss_freq"]
        return names
    return ["injected", "pid_gate", "power"]


def _window(test, res, t_end):
    """The time range of a test's figures [s]."""
    start = test.start_s
    kind = test.disturbance.kind
    if test.mode == "closed_loop" or kind in ("frequency_sweep", "sinus"):
        return (0.0, t_end)
    if kind == "gate_ramp":
        d = test.disturbance
        return (max(0.0, start - 2.0), min(t_end, start + d.ramp_duration_s + 25.0))
    steps = (res.get("figures") or {}).get("step") or {}
    settle = [s.get("settling_time_s") for k, s in steps.items()
              if k in ("gate", "TU_pelec", "pid_out") and s.get("settling_time_s") is not None]
    span = 1.5 * max(settle) if settle else t_end
    if kind == "frequency_ramp":
        span = max(span, test.disturbance.ramp_duration_s * 3)
    span = min(max(span, 30.0), t_end - start)
    return (max(0.0, start - 5.0), start + span)


def estimated_mechanical_power(plan, time_s, gate_pu, power_pu, start_s):
    """Mechanical power from the polynomial P(G) of the gate (Equation 10), with the offset
    that matches the measured power before the disturbance (Figures 14 and 17) [pu]."""
    ch = characteristics_from_plan(plan.unit)
    est = np.asarray(ch.power_at_rated_head_pu(np.asarray(gate_pu)), dtype=float)
    pre = np.asarray(time_s) < start_s
    if not pre.any():
        pre = np.zeros_like(est, dtype=bool)
        pre[0] = True
    offset = float(np.mean(np.asarray(power_pu)[pre]) - np.mean(est[pre]))
    return est + offset


def _simulations(run, plan, test) -> dict[str, object]:
    """Off-line simulations of a closed-loop test: the plan's model (for a bench run) and
    the classical model."""
    from ..errors import CampaignError
    from ..simulator import simulate

    out = {}
    wanted = [("classical", "ieee")]
    if run.source != "sim":
        wanted.insert(0, ("model", None))
    for key, model in wanted:
        try:
            out[key] = simulate(plan, test, turbine_model=model)
        except (CampaignError, ValueError):
            continue
    return out


def _near_limits(freq_dev, island) -> bool:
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


# ----------------------------------------------------------------------- test figures


def _test_figures(b: _Builder, test, res, trace, numbers) -> list[FigureJob]:
    plan, run = b.plan, b.run
    t = trace.time_s
    s = trace.signals
    n = test.number
    start = test.start_s
    win = _window(test, res, float(t[-1]))
    figs = res.get("figures") or {}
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
            job = b.add(f"fig-t{n}-injected", f"Test #{n}. {what}", F.time_plot,
                        [_s("freq_dev", t, s["freq_dev"])], FREQ_LABEL, start_s=start,
                        window=win)
        elif name == "pid_gate" and have("pid_out", "gate"):
            series = [_s(k if k != "pid_out" else "PID output", t, s[k],
                         COLORS["test" if k == "pid_out" else "second"])
                      for k in have("pid_out", "gate")]
            job = b.add(f"fig-t{n}-pid-gate", f"Test #{n}. PID output and gate servomotor stroke",
                        F.time_plot, series, STROKE_LABEL, start_s=start, window=win)
        elif name == "power" and have("TU_pelec", "TU_pmec", "pmec"):
            keys = have("TU_pelec", "TU_pmec") or have("pmec")
            series = [_s(k, t, s[k]) for k in keys]
            wh = (figs.get("water_hammer") or {}).get(keys[0])
            job = b.add(f"fig-t{n}-power", f"Test #{n}. Power; the water hammer marked",
                        F.power_with_water_hammer, series, start, wh, window=win)
        elif name == "gate_power" and have("gate") and have("TU_pelec", "TU_pmec", "pmec"):
            pk = have("TU_pelec", "TU_pmec", "pmec")[0]
            gate_series = [_s(k if k != "pid_out" else "PID output", t, s[k])
                           for k in have("pid_out", "gate")]
            steps = figs.get("step") or {}
            marks = []
            gdt = (steps.get("gate") or {}).get("dead_time_s")
            if gdt is not None:
                marks.append((start + gdt, "gate moves"))
            delay = figs.get("power_delay_after_gate_s")
            if delay is not None and gdt is not None:
                marks.append((start + gdt + delay, f"power follows (+{delay:.2f} s)"))
            job = b.add(f"fig-t{n}-gate-power",
                        f"Test #{n}. Gate servomotor stroke and power: the delay between them",
                        F.stacked_time_plot,
                        [(gate_series, STROKE_LABEL), ([_s(pk, t, s[pk])], POWER_LABEL)],
                        start_s=start, window=win, marks=marks)
        elif name == "bode" and figs.get("sweep"):
            curves = []
            colors = {"pid_out": COLORS["test"], "gate": COLORS["second"],
                      "TU_pelec": COLORS["model"], "TU_pmec": COLORS["classical"]}
            for k in ("pid_out", "gate", "TU_pelec"):
                r = figs["sweep"].get(k)
                if r and r.get("f_hz"):
                    curves.append(F.BodeCurve(k if k != "pid_out" else "PID output",
                                              np.asarray(r["f_hz"], dtype=float),
                                              np.asarray(r["gain"], dtype=float),
                                              np.asarray(r["phase_deg"], dtype=float),
                                              np.asarray(r["coherence"], dtype=float),
                                              colors[k]))
            if curves:
                job = b.add(f"fig-t{n}-bode",
                            f"Test #{n}. Frequency response to the frequency error from the "
                            "sweep, logarithmic scale; the resonance marked",
                            F.bode, curves, figs.get("resonance_hz"))
        elif name == "power_estimate" and have("gate") and have("TU_pelec"):
            est = estimated_mechanical_power(plan, t, s["gate"], s["TU_pelec"], start)
            if test.disturbance.kind == "sinus":
                fs = trace.fs_hz
                from ..analysis.filters import butterworth_lowpass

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
            job = b.add(f"fig-t{n}-power-estimate", caption, F.time_plot,
                        [_s(labels[0], t, meas, COLORS["test"]),
                         _s(labels[1], t, est, COLORS["second"], "--")],
                        POWER_LABEL, start_s=start, window=win)
        elif name == "freq" and have("freq_dev"):
            isl = plan.island
            job = b.add(f"fig-t{n}-freq", f"Test #{n}. Frequency deviation of the island",
                        F.time_plot, [_s("freq_dev", t, s["freq_dev"])], FREQ_LABEL,
                        start_s=start, window=win,
                        hlines=[(isl.freq_dev_min_pu, "frequency deviation limits"),
                                (isl.freq_dev_max_pu, "")]
                        if _near_limits(s["freq_dev"], isl) else ())
        elif name == "gate" and have("gate"):
            job = b.add(f"fig-t{n}-gate", f"Test #{n}. Gate servomotor stroke", F.time_plot,
                        [_s(k if k != "pid_out" else "PID output", t, s[k])
                         for k in have("gate", "pid_out")], STROKE_LABEL, start_s=start,
                        window=win)
        elif name.startswith("overlay_"):
            sims = b.sims.setdefault(n, _simulations(run, plan, test))
            sig = {"overlay_freq": ("freq_dev",), "overlay_gate": ("gate",),
                   "overlay_power": ("Sim_pmec", "Sim_pelec")}[name]
            if not have(*sig):
                continue
            series = []
            for k in sig:
                if k not in s:
                    continue
                what = {"Sim_pmec": "mechanical power", "Sim_pelec": "load"}.get(k, "")
                suffix = f" {what}" if what else ""
                dash = "-" if k != "Sim_pelec" else "-."
                series.append(_s(f"{this}{suffix}", t, s[k], COLORS["test"], dash, 1.3))
                if "model" in sims:
                    r = sims["model"]
                    series.append(_s(f"Plan's model{suffix}", r.time_s, r.signals[k],
                                     COLORS["model"], "--" if k != "Sim_pelec" else ":"))
                if "classical" in sims:
                    r = sims["classical"]
                    series.append(_s(f"Classical model{suffix}", r.time_s, r.signals[k],
                                     COLORS["classical"], "--" if k != "Sim_pelec" else ":"))
            quantity = {"overlay_freq": "Frequency deviation signals",
                        "overlay_gate": "Gate servomotor signals",
                        "overlay_power": "Mechanical power and load signals"}[name]
            ylabel = {"overlay_freq": FREQ_LABEL, "overlay_gate": STROKE_LABEL,
                      "overlay_power": POWER_LABEL}[name]
            job = b.add(f"fig-t{n}-{name.replace('_', '-')}",
                        f"Test #{n}. Closed loop test and simulations. {quantity}",
                        F.time_plot, series, ylabel, start_s=start, window=win)
        elif name in ("pss_power", "pss_freq"):
            k = "Sim_pelec" if name == "pss_power" else "freq_dev"
            if k not in s:
                continue
            other = pss_counterpart(plan, test, numbers)
            series = [_s(f"Test #{n}, with PSS", t, s[k], COLORS["test"])]
            label = "alone (no test without PSS in the run)"
            if other is not None:
                tr = run.trace(other.number)
                if k in tr.signals:
                    series.append(_s(f"Test #{other.number}, without PSS", tr.time_s,
                                     tr.signals[k], COLORS["second"], "--"))
                    label = f"with and without PSS (Test #{other.number})"
            what = "Simulated electric power" if k == "Sim_pelec" else "Frequency deviation"
            job = b.add(f"fig-t{n}-{name.replace('_', '-')}",
                        f"Test #{n}. Impact of the PSS; {what}, {label}",
                        F.time_plot, series, POWER_LABEL if k == "Sim_pelec" else FREQ_LABEL,
                        start_s=start, window=win)
        if job is not None:
            out.append(job)
    return out


# ----------------------------------------------------------------------- test tables


def _initial_rows(plan, test, entry, res) -> list[tuple[str, str, str, str]]:
    """Initial conditions: (quantity, planned, model, record)."""
    u = plan.unit
    op = test.operating_point
    ic = entry.get("initial_conditions") or {}
    ic = ic.get("model", ic)  # the manifest gives the model's steady state under 'model'
    if not ic:  # no steady state recorded: compute the model's for the operating point
        from dataclasses import asdict

        from ..errors import CampaignError
        from ..simulator import initial_conditions

        try:
            ic = asdict(initial_conditions(plan, test)[0])
        except CampaignError:
            ic = {}
    lv = (res.get("figures") or {}).get("levels") or {}

    def rec(sig, scale, decimals=1):
        v = (lv.get(sig) or {}).get("initial")
        return fmt_fixed(v * scale, decimals) if v is not None else "–"

    gross = op.gross_head_m or u.gross_head_m
    return [
        ("Power P0 [MW]", fmt_fixed(op.power_mw), fmt_fixed(ic.get("power_mw")),
         rec("TU_pelec", u.rated_turbine_power_mw)),
        ("Power [% of rated MVA]",
         fmt_fixed(100 * op.power_mw / u.rated_mva) if op.power_mw else "–",
         fmt_fixed(100 * ic["power_mw"] / u.rated_mva) if ic.get("power_mw") else "–",
         rec("TU_pelec", 100 * u.rated_turbine_power_mw / u.rated_mva)),
        ("Servomotor stroke [%]", fmt_fixed(op.stroke_pct),
         fmt_fixed(100 * ic["stroke_pu"]) if ic.get("stroke_pu") is not None else "–",
         rec("gate", 100.0)),
        ("Gross head [m]", fmt_fixed(gross), fmt_fixed(ic.get("gross_head_m")), "–"),
        ("Net head [m]", "–", fmt_fixed(ic.get("net_head_m"), 2),
         rec("head", u.rated_net_head_m, 2)),
        ("Water flow [m³/s]", "–", fmt_fixed(ic.get("flow_m3s")), rec("flow", u.rated_flow_m3s)),
    ]


def _expectation_rows(res) -> list[dict]:
    rows = []
    for e in res.get("expectations") or []:
        metric = e.get("metric")
        check = ""
        if metric:
            check = f"{metric} ({e.get('signal') or 'test'})"
        rows.append({
            "text": e.get("text") or "",
            "check": check,
            "expected": fmt_expected(e) if metric else "–",
            "actual": fmt_value(e.get("actual")),
            "unit": e.get("unit") or "",
            "verdict": e.get("verdict") or "",
            "reason": e.get("reason") or "",
        })
    return rows


STEP_COLUMNS = [("initial", "initial", ""), ("final", "final", ""), ("change", "change", ""),
                ("dead_time_s", "dead time", "s"), ("rise_time_s", "rise 10-90 %", "s"),
                ("overshoot_pct", "overshoot", "%"), ("settling_time_s", "settling", "s")]


def _computed_rows(test, res, plan) -> tuple[list, list]:
    """The computed figures: (step table rows, other figures as (label, value, unit))."""
    figs = res.get("figures") or {}
    step_rows = []
    shown = ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec")
    if test.mode == "closed_loop":
        shown += ("Sim_pelec",)
    for sig, f in (figs.get("step") or {}).items():
        if sig not in shown:
            continue
        step_rows.append([SIGNAL_TEXT.get(sig, sig)] + [fmt_value(f.get(k)) for k, _, _ in
                                                         STEP_COLUMNS])
    rows = []

    def add(label, key, unit, value=None):
        v = figs.get(key) if value is None else value
        if v is not None:
            rows.append((label, fmt_value(v), unit))

    if test.disturbance.kind != "load_step":
        add("PID output immediate jump", "pid_immediate_jump_pu", "pu")
        add("Rate of PID output change (0.5-5 s)", "pid_rate_per_s", "pu/s")
    add("Largest gate speed", "gate_max_rate_pu_per_s", "pu/s")
    add("Gate delay after the PID output", "gate_delay_after_pid_s", "s")
    add("Power delay after the gate", "power_delay_after_gate_s", "s")
    hammers = figs.get("water_hammer") or {}
    for sig in [k for k in ("TU_pelec", "pmec", "TU_pmec") if k in hammers][:1]:
        wh = hammers[sig]
        if wh and wh.get("depth_pu"):
            rows.append((f"Water hammer on {sig}: depth", fmt_value(wh["depth_pu"]), "pu"))
            rows.append((f"Water hammer on {sig}: share of the final change",
                         fmt_value(wh.get("depth_pct_of_change")), "%"))
            rows.append((f"Water hammer on {sig}: duration", fmt_value(wh.get("duration_s")),
                         "s"))
    droop = figs.get("droop")
    if droop and droop.get("measured_droop_pu") is not None:
        rows.append(("Measured permanent droop", fmt_value(droop["measured_droop_pu"]), "pu"))
        rows.append(("Permanent droop setting", fmt_value(droop.get("setting_pu")), "pu"))
    add("Lowest frequency deviation", "freq_min_pu", "pu")
    add("Highest frequency deviation", "freq_max_pu", "pu")
    add("Final frequency deviation", "freq_final_pu", "pu")
    if "stable" in figs:
        rows.append(("Stable", fmt_value(bool(figs["stable"])), ""))
    add("Disturbance stopped at a limit", "stop_time_s", "s")
    add("Resonance of the electric power", "resonance_hz", "Hz")
    for sig, inv in (figs.get("phase_inversions_hz") or {}).items():
        if inv:
            rows.append((f"Phase inversions of {sig}", ", ".join(fmt_value(x) for x in inv),
                         "Hz"))
    for sig, r in (figs.get("sinus") or {}).items():
        rows.append((f"{SIGNAL_TEXT.get(sig, sig)}: gain at {fmt_value(r.get('frequency_hz'))} Hz",
                     fmt_value(r.get("gain")), "pu/pu"))
        rows.append((f"{SIGNAL_TEXT.get(sig, sig)}: phase", fmt_value(r.get("phase_deg")), "deg"))
    return step_rows, rows


def _description(plan, test) -> list[tuple[str, str]]:
    u = plan.unit
    op = test.operating_point
    feedback = test.feedback or plan.governor.feedback
    fb_text = {"gate": "Gate feedback", "pid_output": "PID output feedback",
               "power": "Power feedback (permanent droop to power)"}[feedback]
    rows = [("Mode", "Open loop" if test.mode == "open_loop" else
             "Closed loop (island emulated by the bench)")]
    if op.power_mw is not None:
        rows.append(("Operating point", f"Power at {100 * op.power_mw / u.rated_mva:.0f} % of "
                                        f"rated MVA ({op.power_mw:g} MW)"))
    else:
        rows.append(("Operating point", f"Servomotor stroke {op.stroke_pct:g} %"))
    rows += [("Feedback", fb_text), ("Disturbance", disturbance_text(test, plan)),
             ("Record", f"{test.duration_s:g} s, the disturbance at {test.start_s:g} s")]
    if test.mode == "closed_loop":
        rows.append(("PSS emulation", "on" if test.pss else "off"))
    if test.governor is not None:
        changes = {k: v for k, v in test.governor.model_dump().items() if v is not None}
        if changes:
            rows.append(("Governor settings changed",
                         ", ".join(f"{k} = {v:g}" for k, v in changes.items())))
    if test.panel.delta_p0_mw or test.panel.delta_f0_pu:
        rows.append(("Controller panel", f"Delta P0 = {test.panel.delta_p0_mw:g} MW, "
                                         f"Delta F0 = {test.panel.delta_f0_pu:g} pu"))
    return rows


def _anticipated(test) -> list[dict]:
    out = []
    for e in test.anticipated:
        d = e.model_dump()
        out.append({"text": e.text or f"{e.metric} of {e.signal or 'the test'}",
                    "check": f"{e.metric} ({e.signal or 'test'}) {fmt_expected(d)}"
                    if e.metric else ""})
    return out


# ----------------------------------------------------------------------- model chapters


def _model_figures(b: _Builder) -> dict:
    plan = b.plan
    u, gov, servo, ext = plan.unit, plan.governor, plan.servo, plan.extensions
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    ch = characteristics_from_plan(u)
    kind = "polynomial" if u.characteristics.polynomial is not None else "table"
    figs = {}
    figs["turbine"] = b.add("fig-turbine-diagram",
                            "Block diagram of the hydraulic turbine non-linear model",
                            diagrams.turbine_diagram, u.tw_s, phi, u.a12, u.ab22, kind)
    # Figures 2-4: points, the polynomial, classical theory
    g = np.linspace(0.0, 1.0, 101)
    qnl = ch.no_load_flow_pu()
    from ..analysis import characteristics as ca

    table_pts = []
    if kind == "table":
        rows = prep.characteristics_table(plan)
        tg = np.array([r["stroke_pct"] for r in rows]) / 100
        tq = np.array([r["flow_pu"] for r in rows])
        tp = np.array([r["power_pu"] for r in rows])
        fits = ca.fit_characteristics(tg, tq, tp)
        poly_q, poly_pq, poly_pg = (fits.flow_vs_stroke, fits.power_vs_flow,
                                    fits.power_vs_stroke)
        table_pts = [("Table 1", tg, tq, tp)]
        poly_label = "third-order polynomial fit"
    else:
        p = u.characteristics.polynomial
        poly_q = functools.partial(np.polyval, p.flow_vs_stroke)
        poly_pq = functools.partial(np.polyval, p.power_vs_flow)
        poly_pg = (functools.partial(np.polyval, p.power_vs_stroke) if p.power_vs_stroke
                   else (lambda x: np.polyval(p.power_vs_flow, np.polyval(p.flow_vs_stroke, x))))
        poly_label = "polynomial"
    run_pts = _run_points(b.run, plan)
    pts_q = [(lab, x, y) for lab, x, y, _ in table_pts]
    pts_pq = [(lab, y, z) for lab, x, y, z in table_pts]
    pts_pg = [(lab, x, z) for lab, x, y, z in table_pts]
    if run_pts is not None:
        label = "run: initial steady states, referred to rated head"
        gg, qq, pq, pg = run_pts
        pts_q.append((label, gg, qq))
        pts_pq.append((label, qq, pq))
        pts_pg.append((label, gg, pg))
    q_axis = np.linspace(0.0, 1.0, 101)
    figs["flow"] = b.add(
        "fig-flow-stroke", "Water flow versus servomotor stroke", F.characteristic, g,
        [(f"{poly_label} (Equation 8)", poly_q(g), COLORS["test"], "-"),
         ("classical theory: q = G", ca.classical_flow_pu(g), COLORS["classical"], "--")],
        pts_q, "Servomotor stroke G [pu]", "Water flow Q [pu]", size="narrow")
    figs["power_flow"] = b.add(
        "fig-power-flow", "Power versus water flow", F.characteristic, q_axis,
        [(f"{poly_label} (Equation 9)", poly_pq(q_axis), COLORS["test"], "-"),
         (f"classical theory: At (q − q_nl), q_nl = {qnl:.3f}",
          ca.classical_power_of_flow_pu(q_axis, qnl), COLORS["classical"], "--")],
        pts_pq, "Water flow Q [pu]", "Power P [pu]", size="narrow")
    figs["power_stroke"] = b.add(
        "fig-power-stroke", "Power versus servomotor stroke", F.characteristic, g,
        [(f"{poly_label} (Equation 10)", poly_pg(g), COLORS["test"], "-"),
         ("classical theory: At (G − q_nl)", ca.classical_power_of_stroke_pu(g, qnl),
          COLORS["classical"], "--")],
        pts_pg, "Servomotor stroke G [pu]", "Power P [pu]", size="narrow")
    figs["governor"] = b.add(
        "fig-governor-diagram", "PID speed governor model block diagram",
        diagrams.governor_diagram, gov.kp, gov.ki_per_s, gov.kd_s, gov.derivative_filter_s,
        gov.permanent_droop_pu, gov.feedback, gov.frequency_transducer_s, gov.dead_band_pu,
        gov.output_min_pu, gov.output_max_pu, gov.power_transducer_s)
    vc = servo.valve_characteristic
    figs["servo"] = b.add(
        "fig-servo-diagram", "Gate servomotor model", diagrams.servo_diagram,
        servo.valve_gain_per_s, servo.valve_time_constant_s, servo.opening_rate_pu_per_s,
        servo.closing_rate_pu_per_s, servo.position_min_pu, servo.position_max_pu,
        vc is not None, ext.servo_dead_time_s, ext.backlash_pu)
    if vc is not None:
        opening, speed = np.asarray(vc.opening_pu), np.asarray(vc.speed_pu_per_s)
    else:
        lim = max(servo.opening_rate_pu_per_s, servo.closing_rate_pu_per_s) * 1.5
        opening = np.linspace(-lim, lim, 41)
        speed = opening
    figs["servo_curve"] = b.add(
        "fig-servo-curve", "Gate servomotor characteristic curve", F.servo_characteristic,
        opening, speed, servo.opening_rate_pu_per_s, servo.closing_rate_pu_per_s, vc is not None,
        size="narrow")
    return figs


def _run_points(run, plan):
    """The run's initial steady states referred to rated head: (G, q, P(q), P(G)) [pu]."""
    pts = set()
    for n in run.test_numbers:
        lv = (run.result(n).get("figures") or {}).get("levels") or {}
        ic = run.entry(n).get("initial_conditions") or {}
        g = (lv.get("gate") or {}).get("initial")
        p = (lv.get("TU_pelec") or {}).get("initial")
        h = (lv.get("head") or {}).get("initial") or ic.get("head_pu")
        q = (lv.get("flow") or {}).get("initial") or ic.get("flow_pu")
        if None in (g, p, h, q) or h <= 0:
            continue
        pts.add((round(g, 4), round(q / math.sqrt(h), 4), round(p / h, 4),
                 round(p / h ** 1.5, 4)))
    if not pts:
        return None
    a = np.array(sorted(pts))
    return a[:, 0], a[:, 1], a[:, 2], a[:, 3]


def _initial_states(run, plan) -> list[dict]:
    """Each test's initial steady state against the characteristics at its gross head."""
    u = plan.unit
    ch = characteristics_from_plan(u)
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    rows = []
    for n in run.test_numbers:
        test = plan.test(n)
        lv = (run.result(n).get("figures") or {}).get("levels") or {}
        g = (lv.get("gate") or {}).get("initial")
        p = (lv.get("TU_pelec") or {}).get("initial")
        if g is None or p is None:
            continue
        gross = test.operating_point.gross_head_m or u.gross_head_m
        st = state_at_stroke(ch, g, gross / u.rated_net_head_m, phi)
        p_mw = p * u.rated_turbine_power_mw
        model_mw = st.power_pu * u.rated_turbine_power_mw
        rows.append({
            "number": n, "stroke_pct": fmt_fixed(100 * g), "gross_head_m": fmt_fixed(gross),
            "power_mw": fmt_fixed(p_mw, 2), "model_mw": fmt_fixed(model_mw, 2),
            "difference_pct": fmt_fixed(100 * (p_mw - model_mw) / u.rated_turbine_power_mw, 2),
        })
    return rows


def _settings(plan) -> dict:
    gov, servo = plan.governor, plan.servo
    g = [
        ("Proportional gain Kp", f"{gov.kp:g}", "pu stroke / pu frequency"),
        ("Integral gain Ki", f"{gov.ki_per_s:g}", "pu stroke / pu frequency / s"),
        ("Derivative gain Kd", f"{gov.kd_s:g}", "pu stroke · s / pu frequency"),
        ("Derivative filter Td", f"{gov.derivative_filter_s:g}", "s"),
        ("Permanent droop R", f"{gov.permanent_droop_pu:g}", "pu"),
        ("Droop feedback", gov.feedback, ""),
        ("Power transducer time constant", f"{gov.power_transducer_s:g}", "s"),
        ("Frequency transducer time constant Tf", f"{gov.frequency_transducer_s:g}", "s"),
        ("Frequency dead band (half width)", f"{gov.dead_band_pu:g}", "pu"),
        ("PID output limits", f"{gov.output_min_pu:g} … {gov.output_max_pu:g}", "pu stroke"),
    ]
    s = [
        ("Position loop gain Kv", f"{servo.valve_gain_per_s:g}", "1/s"),
        ("Distributing valve time constant Tv", f"{servo.valve_time_constant_s:g}", "s"),
        ("Valve characteristic", "table" if servo.valve_characteristic else "linear", ""),
        ("Maximum opening speed", f"{servo.opening_rate_pu_per_s:g}", "pu/s"),
        ("Maximum closing speed", f"{servo.closing_rate_pu_per_s:g}", "pu/s"),
        ("Position limits", f"{servo.position_min_pu:g} … {servo.position_max_pu:g}", "pu"),
    ]
    ext = plan.extensions
    if ext.servo_dead_time_s:
        s.append(("Dead time", f"{ext.servo_dead_time_s:g}", "s"))
    if ext.backlash_pu:
        s.append(("Linkage backlash", f"{ext.backlash_pu:g}", "pu"))
    pss = None
    if plan.pss is not None:
        pss = {
            "bands": [{"name": b.name, "washout_s": f"{b.washout_s:g}", "gain": f"{b.gain_pu:g}",
                       "lead_lags": ", ".join(f"({ll.lead_s:g} s / {ll.lag_s:g} s)"
                                              for ll in b.lead_lags) or "–"}
                      for b in plan.pss.bands],
            "rows": [("Output limit", f"{plan.pss.output_limit_pu:g}", "pu"),
                     ("Exciter gain KA", f"{plan.pss.exciter_gain_pu:g}", "pu/pu"),
                     ("Voltage transducer TR", f"{plan.pss.voltage_transducer_s:g}", "s"),
                     ("Load voltage coefficient Np", f"{plan.pss.load_voltage_coefficient_np:g}",
                      "pu/pu")],
        }
    return {"governor": g, "servo": s, "pss": pss}


def _equations(plan) -> dict:
    u = plan.unit
    p = u.characteristics.polynomial

    def poly(coefs, var):
        """The polynomial as HTML: ``0.0069 G<sup>3</sup> − 0.5890 G<sup>2</sup> ...``."""
        from markupsafe import Markup, escape

        deg = len(coefs) - 1
        parts = []
        for i, c in enumerate(coefs):
            k = deg - i
            x = "" if k == 0 else (f" {var}" if k == 1 else f" {var}<sup>{k}</sup>")
            sign = "−" if c < 0 else "+"
            term = f"{escape(f'{abs(c):.4f}')}{x}"
            parts.append(("−" if c < 0 else "") + term if not parts else f" {sign} {term}")
        return Markup("".join(parts))

    out = {"kind": "polynomial" if p is not None else "table"}
    if p is not None:
        out["q_of_g"] = poly(p.flow_vs_stroke, "G")
        out["p_of_q"] = poly(p.power_vs_flow, "Q")
        out["p_of_g"] = poly(p.power_vs_stroke, "G") if p.power_vs_stroke else None
    else:
        from ..analysis import characteristics as ca

        rows = prep.characteristics_table(plan)
        g = np.array([r["stroke_pct"] for r in rows]) / 100
        q = np.array([r["flow_pu"] for r in rows])
        pw = np.array([r["power_pu"] for r in rows])
        fits = ca.fit_characteristics(g, q, pw)
        out["q_of_g"] = poly(list(fits.flow_vs_stroke.coefficients), "G")
        out["p_of_q"] = poly(list(fits.power_vs_flow.coefficients), "Q")
        out["p_of_g"] = poly(list(fits.power_vs_stroke.coefficients), "G")
    return out


# ----------------------------------------------------------------------- the context


VALIDATION_SIGNALS = (("freq_dev", "frequency deviation", FREQ_LABEL),
                      ("gate", "gate servomotor stroke", STROKE_LABEL),
                      ("TU_pelec", "electric power TU_pelec", POWER_LABEL))


def _validation(b: _Builder, run) -> dict | None:
    """The validation chapter: validation.json's tables and the overlays of each test
    (measured, plan's model, extended model, classical model) like Figures 18-20."""
    v = run.validation
    if v is None:
        return None
    import pandas as pd

    fmt = fmt_value
    causes = []
    for c in v.get("causes", []):
        params = [(k, fmt(val), fmt((c.get("uncertainty") or {}).get(k)))
                  for k, val in (c.get("parameters") or {}).items()]
        causes.append({"name": c["name"], "params": params, "evidence": c.get("evidence", "")})
    nrmse = []
    for n, sigs in (v.get("nrmse") or {}).items():
        for sig, e in sigs.items():
            nrmse.append((f"#{n}", SIGNAL_TEXT.get(sig, sig), fmt_fixed(100 * e["baseline"], 2),
                          fmt_fixed(100 * e["extended"], 2),
                          fmt_fixed(100 * (e["baseline"] - e["extended"]), 2)))
    ranking = [(str(r["round"]), r["name"], fmt_fixed(r["delta_bic"], 0),
                fmt_fixed(100 * r["residual_share_removed"], 0), r["cross_validation"],
                "yes" if r["kept"] else "",
                ", ".join(f"{k} = {fmt(x)}" for k, x in (r.get("parameters") or {}).items()))
               for r in v.get("ranking", [])]
    side = []
    picks = (
        ("gate dead time [s]", lambda f: (f.get("step") or {}).get("gate", {}).get("dead_time_s")),
        ("gate delay after the PID output [s]", lambda f: f.get("gate_delay_after_pid_s")),
        ("TU_pelec steady change [pu]", lambda f: (f.get("step") or {}).get("TU_pelec", {}).get("change")),
        ("water hammer depth [pu]", lambda f: (f.get("water_hammer") or {}).get("TU_pelec", {}).get("depth_pu")),
        ("largest gate speed [pu/s]", lambda f: f.get("gate_max_rate_pu_per_s")),
        ("measured droop [pu]", lambda f: (f.get("droop") or {}).get("measured_droop_pu")),
        ("lowest frequency deviation [pu]", lambda f: f.get("freq_min_pu")),
        ("power resonance [Hz]", lambda f: f.get("resonance_hz")),
        ("sinus gain of the gate [pu/pu]", lambda f: (f.get("sinus") or {}).get("gate", {}).get("gain")),
        ("sinus phase of TU_pelec [deg]", lambda f: (f.get("sinus") or {}).get("TU_pelec", {}).get("phase_deg")),
    )
    for n, figs in (v.get("figures") or {}).items():
        meas, base = figs.get("measured") or {}, figs.get("baseline") or {}
        for label, get in picks:
            a, b_ = get(meas), get(base)
            if a is None and b_ is None:
                continue
            side.append((f"#{n}", label, fmt(a), fmt(b_)))
    cal = v.get("calibration") or {}
    calibration = [(k, fmt((cal.get("plan") or {}).get(k)), fmt(val),
                    fmt((cal.get("uncertainty") or {}).get(k)))
                   for k, val in (cal.get("fitted") or {}).items()]
    figures = []
    for n in v.get("tests", []):
        path = run.path(f"validation/{n}.csv", "validation overlays")
        if not path.is_file():
            continue
        table = pd.read_csv(path)
        t = table["time_s"].to_numpy()
        test = run.plan.test(int(n))
        for sig, what, ylabel in VALIDATION_SIGNALS:
            if f"{sig}_measured_pu" not in table or (sig == "freq_dev" and test.mode != "closed_loop"):
                continue
            series = []
            for label, key, color, dash, width in (
                    ("Test", "measured", COLORS["test"], "-", 1.3),
                    ("Plan's model", "plan", COLORS["model"], "--", None),
                    ("Extended model", "extended", COLORS["second"], "-.", None),
                    ("Classical model", "classical", COLORS["classical"], ":", None)):
                col = f"{sig}_{key}_pu"
                if col in table and not (key == "extended" and not v.get("causes")):
                    series.append(_s(label, t, table[col].to_numpy(), color, dash, width))
            figures.append(b.add(
                f"fig-val-t{n}-{sig.lower()}",
                f"Test #{n}. Test and simulations: {what}",
                F.time_plot, series, ylabel, start_s=test.start_s,
                window=_window(test, run.result(int(n)), float(t[-1]))))
    return {
        "verdict": v.get("verdict"),
        "findings": v.get("findings", []),
        "warnings": v.get("warnings", []),
        "tests": v.get("tests", []),
        "causes": causes,
        "nrmse": nrmse,
        "nrmse_definition": v.get("nrmse_definition", ""),
        "ranking": ranking,
        "calibration": calibration,
        "side_by_side": side,
        "figures": figures,
    }


def build_context(run, discussion: Discussion) -> tuple[dict, list[FigureJob]]:
    """The templates' context and the figures to make, from a run folder."""
    plan = run.plan
    b = _Builder(run, plan)
    b.sims = {}
    c = plan.campaign
    end_date = c.start_date + _dt.timedelta(days=c.days - 1)
    numbers = run.test_numbers
    model_figs = _model_figures(b)
    tests = []
    for n in numbers:
        test = plan.test(n)
        res = run.result(n)
        trace = run.trace(n)
        step_rows, rows = _computed_rows(test, res, plan)
        figs = _test_figures(b, test, res, trace, set(numbers))
        md = discussion.tests.get(n)
        tests.append({
            "number": n,
            "id": f"test-{n}",
            "title": test.title,
            "kind": test.disturbance.kind,
            "kind_text": KIND_TEXT.get(test.disturbance.kind, test.disturbance.kind),
            "mode": test.mode,
            "pss": test.pss,
            "description": _description(plan, test),
            "initial": _initial_rows(plan, test, run.entry(n), res),
            "anticipated": _anticipated(test),
            "expectations": _expectation_rows(res),
            "step_columns": [(label, unit) for _, label, unit in STEP_COLUMNS],
            "step_rows": step_rows,
            "computed": rows,
            "observations": list(res.get("observations") or []),
            "discussion": render_markdown(md) if md and md.strip() else None,
            "figures": figs,
            "day": test.day,
        })
    created = run.manifest.get("created") or ""
    checklist = prep.checklist(plan)
    context = {
        "campaign": c,
        "plan": plan,
        "unit": plan.unit,
        "run": {
            "folder": run.folder.name,
            "source": run.source,
            "source_text": "bench recordings" if run.source != "sim" else "simulation",
            "created": created[:10],
            "tests": len(numbers),
            "all_tests": len(plan.tests),
            # files changed after the run (checksums against the manifest's), by their names
            "integrity": [w.replace(f"{run.folder}/", "") for w in run.warnings],
        },
        "dates": {"start": c.start_date.isoformat(), "end": end_date.isoformat(),
                  "report": _dt.date.today().isoformat()},
        "prep": {
            "rated": prep.rated_values(plan),
            "conduits": prep.conduits(plan),
            "checklist": checklist,
            "flagged": [i for i in checklist if i.flagged],
            "steady_points": prep.steady_state_points(plan),
            "initial_states": _initial_states(run, plan),
        },
        "turbine": {
            "table": prep.characteristics_table(plan),
            "equations": _equations(plan),
            "phi": head_loss_coefficient_pu(plan.unit.head_loss_at_rated_flow_m,
                                            plan.unit.rated_net_head_m),
            "no_load_flow_pu": characteristics_from_plan(plan.unit).no_load_flow_pu(),
        },
        "settings": _settings(plan),
        "model_figures": model_figs,
        "tests": tests,
        "discussion": {
            "recommendations": render_markdown(discussion.recommendations)
            if discussion.recommendations.strip() else None,
            "conclusion": render_markdown(discussion.conclusion)
            if discussion.conclusion.strip() else None,
            "file": discussion.path.name,
        },
        "validation": _validation(b, run),
        "figures": b.jobs,
    }
    return context, b.jobs
